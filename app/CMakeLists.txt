# Image files at the edge (OpenImageIO): the command line's and the viewer's.
add_library(nprt_image_io STATIC image_io.cpp)
target_include_directories(nprt_image_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nprt_image_io PUBLIC nprt::raster nprt::preprocess PRIVATE nprt_options PkgConfig::OIIO)

# The scene's options and their parser, apart from the commands (the option fuzzer links it alone).
add_library(nprt_scene_args STATIC scene_args.cpp)
target_include_directories(nprt_scene_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nprt_scene_args PUBLIC nprt::shading CLI11::CLI11 PRIVATE nprt_options)

add_executable(nprt main.cpp commands.cpp info.cpp render.cpp compare.cpp compare_report.cpp curvature.cpp curvature_bench.cpp debug_pixel.cpp
                    legend.cpp view.cpp)
target_link_libraries(nprt PRIVATE nprt_options nprt_scene_args nprt::preprocess nprt::shading nprt::reference nprt::viewer nprt_image_io nprt_curvature_study
                                   CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb PkgConfig::OIIO)
target_compile_definitions(nprt PRIVATE NPRT_VERSION="${PROJECT_VERSION}")
