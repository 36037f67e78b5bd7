# Benchmarks: each reports ratios against a peer measured in the same run (llvmpipe for the
# rasterizer, Embree for ray-cast visibility, CGAL for curvature).

add_executable(nprt_bench_raster bench_raster.cpp)
target_link_libraries(nprt_bench_raster PRIVATE nprt_options nprt::shading nprt::gl nprt::embree CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
add_executable(nprt_bench_lines bench_lines.cpp)
target_link_libraries(nprt_bench_lines PRIVATE nprt_options nprt::shading nprt::gl nprt::embree CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
add_executable(nprt_bench_curvature bench_curvature_speed.cpp)
target_link_libraries(nprt_bench_curvature PRIVATE nprt_options nprt_curvature_study TBB::tbb)

# The benchmark runs, prints its tables and writes its JSON (a smoke test: no timing is asserted).
add_test(NAME "nprt_bench_raster runs (one frame, no llvmpipe)"
         COMMAND nprt_bench_raster --frames 1 --no-gl --passes flat,pencil+lines --size 320x240
                 --json ${CMAKE_BINARY_DIR}/bench_smoke.json)
set_tests_properties("nprt_bench_raster runs (one frame, no llvmpipe)" PROPERTIES LABELS "raster;bench")
add_test(NAME "nprt_bench_lines runs (one view, two meshes, no GL: llvmpipe leaks under LeakSanitizer, see .ci/run)"
         COMMAND nprt_bench_lines --frames 1 --no-gl --meshes eight,fandisk --json ${CMAKE_BINARY_DIR}/bench_lines_smoke.json)
set_tests_properties("nprt_bench_lines runs (one view, two meshes, no GL: llvmpipe leaks under LeakSanitizer, see .ci/run)" PROPERTIES LABELS "lines;bench")
add_executable(nprt_bench_field bench_field.cpp)
target_link_libraries(nprt_bench_field PRIVATE nprt_options nprt::preprocess CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
add_test(NAME "nprt_bench_field runs (one repeat, two meshes)"
         COMMAND nprt_bench_field --repeats 1 --meshes eight,fandisk --json ${CMAKE_BINARY_DIR}/bench_field_smoke.json)
set_tests_properties("nprt_bench_field runs (one repeat, two meshes)" PROPERTIES LABELS "preprocess;bench")
