cmake_minimum_required(VERSION 3.25)
project(nprt VERSION 0.1.0 LANGUAGES CXX)

# Modules link one way only (ARCHITECTURE.md): core (errors, randomness, the scheduler) is below
# everything; raster and preprocess know nothing of each other;
# shading sits on both; reference on shading; app, tests and bench may link anything. Each module
# exposes only its own include/ folder, so a wrong include fails to compile.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(NPRT_WERROR "Treat warnings as errors (CI)" OFF)
set(NPRT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (or thread)")
option(NPRT_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; see scripts/fuzz)" OFF)
# Sanitizer and fuzz builds check NPRT_ASSERT's hot-loop invariants (core/assert.hpp; compiled out
# of the others) and build no Python module (python3 cannot load their libraries without
# preloading the runtime).
if(NPRT_SANITIZE OR NPRT_FUZZ)
  set(nprt_assertions_default ON)
  set(nprt_python_default OFF)
else()
  set(nprt_assertions_default OFF)
  set(nprt_python_default ON)
endif()
option(NPRT_ASSERTIONS "Check the hot loops' invariants (NPRT_ASSERT)" ${nprt_assertions_default})
option(NPRT_PYTHON "Build the Python module (pybind11-dev, for /usr/bin/python3)" ${nprt_python_default})
# The static libraries are linked into modules too (the Python module, the OpenGL plugin).
# -fno-semantic-interposition keeps calls between them direct, as in the executables (PIC alone
# would route them through the PLT).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)

# CTest first: CGAL's config declares option(BUILD_TESTING ... OFF), which would otherwise win on
# a fresh configure and silently drop every test.
include(CTest)

include(cmake/nprt_options.cmake)
include(cmake/nprt_dependencies.cmake)

add_subdirectory(core)
add_subdirectory(preprocess)
add_subdirectory(surfaces)
add_subdirectory(raster)
add_subdirectory(shading)
add_subdirectory(reference)
add_subdirectory(imageio)
add_subdirectory(study)
add_subdirectory(app)
add_subdirectory(viewer)
add_subdirectory(bench)
if(NPRT_PYTHON)
  add_subdirectory(python)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(NPRT_FUZZ)
  enable_testing() # its short runs are tests even where BUILD_TESTING is off
  add_subdirectory(tests/fuzz)
endif()
