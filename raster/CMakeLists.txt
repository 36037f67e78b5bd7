# nprt::raster — the OpenGL pipeline on the CPU; knows nothing of meshes or styles.
# The file split is the pipeline: clip, setup, rasterize, draw (the stages), framebuffer, texture.
add_library(nprt_raster src/framebuffer.cpp src/texture.cpp src/simd.cpp)
add_library(nprt::raster ALIAS nprt_raster)
target_include_directories(nprt_raster PUBLIC include)
target_link_libraries(nprt_raster PUBLIC nprt::core glm::glm PRIVATE nprt_options)
