add_executable(nprt main.cpp commands.cpp info.cpp)
target_link_libraries(nprt PRIVATE nprt_options nprt::preprocess CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(nprt PRIVATE NPRT_VERSION="${PROJECT_VERSION}")
