# The scene's options and their parser, apart from the commands (the option fuzzer links it alone).
add_library(nprt_scene_args STATIC scene_args.cpp)
target_include_directories(nprt_scene_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nprt_scene_args PUBLIC nprt::shading CLI11::CLI11 PRIVATE nprt_options)

# The batch manifest's parser, apart from the runner (its fuzzer links it alone).
add_library(nprt_manifest STATIC manifest.cpp)
target_include_directories(nprt_manifest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nprt_manifest PUBLIC nprt::core PRIVATE nprt_options nlohmann_json::nlohmann_json)

# The subcommands, as a library: the `nprt` executable is main.cpp over it, and the Python module
# (python/) calls the same functions, so that both give the same bits.
add_library(nprt_app STATIC commands.cpp info.cpp render.cpp render_sweep.cpp compare.cpp compare_report.cpp curvature.cpp
                            curvature_bench.cpp debug_pixel.cpp legend.cpp view.cpp batch.cpp lines.cpp tam.cpp gl_backend.cpp
                            embree_backend.cpp)
target_include_directories(nprt_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nprt_app PRIVATE NPRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}") # python/nprt/plots.py
target_link_libraries(nprt_app PUBLIC nprt_scene_args nprt_manifest nprt::preprocess nprt::shading nprt::reference nlohmann_json::nlohmann_json
                               PRIVATE nprt_options nprt_viewer_input nprt_image_io nprt_curvature_study nprt::cache CLI11::CLI11
                                       TBB::tbb)
# The plugins are built with every program that may open them (imageio/: OpenImageIO's, cairo's).
add_dependencies(nprt_app nprt_oiio nprt_pdf)

# OpenGL and the viewer (libepoxy, GLFW, X11), in a plugin opened on demand (gl_plugin.hpp).
add_library(nprt_glplugin MODULE gl_plugin.cpp)
target_link_libraries(nprt_glplugin PRIVATE nprt_options nprt::viewer nprt::gl nprt_tam_builtin)
set_target_properties(nprt_glplugin PROPERTIES OUTPUT_NAME nprt_gl PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
                                               CXX_VISIBILITY_PRESET hidden)
add_dependencies(nprt_app nprt_glplugin)

# Embree's ray casting, in a plugin opened on demand (embree_plugin.hpp).
add_library(nprt_embreeplugin MODULE embree_plugin.cpp)
target_link_libraries(nprt_embreeplugin PRIVATE nprt_options nprt::embree)
set_target_properties(nprt_embreeplugin PROPERTIES OUTPUT_NAME nprt_embree PREFIX "lib"
                                                   LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib CXX_VISIBILITY_PRESET hidden)
add_dependencies(nprt_app nprt_embreeplugin)

# The program, in libexec/, and the `nprt` command in bin/ that starts it with huge pages
# (launcher.cpp: static, no library to load).
add_executable(nprt_program main.cpp)
target_link_libraries(nprt_program PRIVATE nprt_options nprt_app nprt_tam_builtin CLI11::CLI11 TBB::tbb)
target_compile_definitions(nprt_program PRIVATE NPRT_VERSION="${PROJECT_VERSION}")
set_target_properties(nprt_program PROPERTIES OUTPUT_NAME nprt RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/libexec)
add_executable(nprt launcher.cpp)
target_compile_options(nprt PRIVATE -Wall -Wextra $<$<BOOL:${NPRT_WERROR}>:-Werror>)
target_link_options(nprt PRIVATE -static)
set_target_properties(nprt PROPERTIES POSITION_INDEPENDENT_CODE OFF)
add_dependencies(nprt nprt_program)
