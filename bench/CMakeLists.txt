# Benchmarks, and what they and the tests measure against: the analytic test surfaces and the
# curvature study. Neither library is part of the renderer (preprocess, raster, shading): only the
# tests, the benches and `nprt curvature-bench` link them.

# The analytic test surfaces with their exact curvature (the ground truth), and CGAL's Delaunay
# triangulations for the irregular family.
find_package(CGAL REQUIRED)
add_library(nprt_surfaces STATIC surfaces/src/surfaces.cpp surfaces/src/triangulate.cpp)
target_include_directories(nprt_surfaces PUBLIC surfaces/include)
target_link_libraries(nprt_surfaces PUBLIC nprt::preprocess PRIVATE nprt_options CGAL::CGAL)

# The curvature study: its rows, files, tables and the estimators' montage (app/'s image files).
add_library(nprt_curvature_study STATIC study/src/curvature_study.cpp study/src/montage.cpp)
target_include_directories(nprt_curvature_study PUBLIC study/include)
target_link_libraries(nprt_curvature_study PUBLIC nprt_surfaces nprt::raster
                                           PRIVATE nprt_options nlohmann_json::nlohmann_json nprt_image_io)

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
