add_executable(nprt_bench_raster bench_raster.cpp)
target_link_libraries(nprt_bench_raster PRIVATE nprt_options nprt::shading nprt::reference CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
add_executable(nprt_bench_curvature bench_curvature_speed.cpp)
target_link_libraries(nprt_bench_curvature PRIVATE nprt_options nprt::preprocess TBB::tbb)
