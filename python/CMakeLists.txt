# The Python module: `import nprt` (python/nprt/, docs/guides/python.md). Built with Debian's pybind11 for
# Debian's own python3 (/usr/bin/python3, whose numpy, pytest and distributed are Debian's), into
# build/python/nprt beside the package's .py files; scripts/setup puts build/python on that
# interpreter's path.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the python3 the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED) # pybind11-dev

set(nprt_python_dir ${CMAKE_BINARY_DIR}/python/nprt)
pybind11_add_module(nprt_python MODULE NO_EXTRAS module.cpp) # NO_EXTRAS: no LTO, no strip (as the other targets)
set_target_properties(nprt_python PROPERTIES OUTPUT_NAME _nprt LIBRARY_OUTPUT_DIRECTORY ${nprt_python_dir}
                                             CXX_VISIBILITY_PRESET hidden)
target_link_libraries(nprt_python PRIVATE nprt_options nprt_app nprt::embree nprt_tam_builtin nprt_surfaces CLI11::CLI11)
# The jobs of run_job (and so of python3 -m nprt.dask) run this build's executable.
target_compile_definitions(nprt_python PRIVATE NPRT_EXECUTABLE="$<TARGET_FILE:nprt>")
add_dependencies(nprt_python nprt)

# The package's Python files, copied (configure_file reruns CMake when one changes).
foreach(f __init__.py dask.py jobs.py plots.py)
  configure_file(nprt/${f} ${nprt_python_dir}/${f} COPYONLY)
endforeach()
