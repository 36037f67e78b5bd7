add_executable(nprt_bench_raster bench_raster.cpp)
target_link_libraries(nprt_bench_raster PRIVATE nprt_options nprt::shading nprt::reference CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
add_executable(nprt_bench_curvature bench_curvature_speed.cpp)
target_link_libraries(nprt_bench_curvature PRIVATE nprt_options nprt::preprocess TBB::tbb)

# The benchmark runs, prints its tables and writes its JSON (a smoke test: no timing is asserted).
add_test(NAME "nprt_bench_raster runs (one frame, no llvmpipe)"
         COMMAND nprt_bench_raster --frames 1 --no-gl --passes flat,pencil+lines --size 320x240
                 --json ${CMAKE_BINARY_DIR}/bench_smoke.json)
set_tests_properties("nprt_bench_raster runs (one frame, no llvmpipe)" PROPERTIES LABELS "raster;bench")
