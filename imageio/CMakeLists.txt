# nprt_image_io — image files at the edge: PNG by libpng and zlib, every other format and text by
# OpenImageIO in a plugin opened on demand (oiio_plugin.hpp), PDF by cairo in another
# (pdf_plugin.hpp), so that no command pays for a library unless it uses it; every output file
# written atomically (image_io.hpp); and the opening of nprt's plugins (plugins.hpp).
find_package(PNG REQUIRED)
add_library(nprt_image_io STATIC src/image_io.cpp src/png.cpp src/plugins.cpp)
target_include_directories(nprt_image_io PUBLIC include)
target_link_libraries(nprt_image_io PUBLIC nprt::raster nprt::preprocess PRIVATE nprt_options PNG::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(nprt_image_io PRIVATE NPRT_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib")

add_library(nprt_oiio MODULE src/oiio_plugin.cpp)
target_link_libraries(nprt_oiio PRIVATE nprt_options PkgConfig::OIIO)
target_include_directories(nprt_oiio PRIVATE include)
set_target_properties(nprt_oiio PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
                                           CXX_VISIBILITY_PRESET hidden)

# cairo (libcairo2-dev): nprt lines' PDF output.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf)
add_library(nprt_pdf MODULE src/pdf_plugin.cpp)
target_link_libraries(nprt_pdf PRIVATE nprt_options PkgConfig::CAIRO)
target_include_directories(nprt_pdf PRIVATE include)
set_target_properties(nprt_pdf PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
                                          CXX_VISIBILITY_PRESET hidden)
