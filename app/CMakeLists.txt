# Image files at the edge: PNG by libpng, every other format and text by OpenImageIO in a plugin
# opened on demand (oiio_plugin.hpp), so that no command pays OpenImageIO's start-up unless it uses it.
find_package(PNG REQUIRED)
add_library(nprt_image_io STATIC image_io.cpp png.cpp plugins.cpp)
target_include_directories(nprt_image_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nprt_image_io PUBLIC nprt::raster nprt::preprocess PRIVATE nprt_options PNG::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(nprt_image_io PRIVATE NPRT_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib")

add_library(nprt_oiio MODULE oiio_plugin.cpp)
target_link_libraries(nprt_oiio PRIVATE nprt_options PkgConfig::OIIO)
set_target_properties(nprt_oiio PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
                                           CXX_VISIBILITY_PRESET hidden)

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
# The plugin is built with every program that may open it.
add_dependencies(nprt_app nprt_oiio)

# cairo (libcairo2-dev): nprt lines' PDF output, in a plugin opened on demand (pdf_plugin.hpp).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf)
add_library(nprt_pdf MODULE pdf_plugin.cpp)
target_link_libraries(nprt_pdf PRIVATE nprt_options PkgConfig::CAIRO)
set_target_properties(nprt_pdf PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
                                          CXX_VISIBILITY_PRESET hidden)
add_dependencies(nprt_app nprt_pdf)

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

add_executable(nprt main.cpp huge_pages.cpp)
target_link_libraries(nprt PRIVATE nprt_options nprt_app nprt_tam_builtin CLI11::CLI11 TBB::tbb)
target_compile_definitions(nprt PRIVATE NPRT_VERSION="${PROJECT_VERSION}")
