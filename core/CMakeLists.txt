# nprt::core — below every module: errors (error.hpp), seeded randomness (random.hpp) and the one
# scheduler interface (parallel.hpp). Header-only.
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
