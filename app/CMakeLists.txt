add_executable(nprt main.cpp commands.cpp info.cpp render.cpp compare.cpp curvature.cpp curvature_bench.cpp debug_pixel.cpp plot.cpp image_io.cpp)
target_link_libraries(nprt PRIVATE nprt_options nprt::preprocess nprt::shading nprt::reference CLI11::CLI11
                                   nlohmann_json::nlohmann_json TBB::tbb PkgConfig::OIIO)
target_compile_definitions(nprt PRIVATE NPRT_VERSION="${PROJECT_VERSION}")
