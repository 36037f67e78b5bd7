# nprt::core — below every module: errors (error.hpp), seeded randomness (random.hpp) and the one
# scheduler interface (parallel.hpp), header-only; and the on-disk cache (cache.hpp), compiled.
add_library(nprt_core INTERFACE)
add_library(nprt::core ALIAS nprt_core)
target_include_directories(nprt_core INTERFACE include)
if(NPRT_SANITIZE MATCHES "thread")
  # TSan builds schedule on std::thread, which TSan sees (parallel.hpp says why).
  find_package(Threads REQUIRED)
  target_compile_definitions(nprt_core INTERFACE NPRT_PARALLEL_STD=1)
  target_link_libraries(nprt_core INTERFACE Threads::Threads)
else()
  target_link_libraries(nprt_core INTERFACE TBB::tbb)
endif()

# The on-disk cache of preprocessing products (cache.hpp): compiled, with xxHash (XXH3-128).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
add_library(nprt_cache STATIC src/cache.cpp)
add_library(nprt::cache ALIAS nprt_cache)
target_link_libraries(nprt_cache PUBLIC nprt_core PRIVATE nprt_options PkgConfig::XXHASH ${CMAKE_DL_LIBS})
