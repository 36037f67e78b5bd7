# nprt::shading — the styles (written once for both backends: glsl/*.glsl), the Scene, the camera.
add_library(nprt_shading src/camera.cpp src/styles.cpp src/scene.cpp src/render_cpu.cpp src/hatch_texture.cpp src/tonal_art_map.cpp src/memory.cpp src/supersample.cpp)
add_library(nprt::shading ALIAS nprt_shading)
# The CPU backend's second build for AVX2 + FMA (x86-64 only), chosen at run time (raster/simd.hpp).
# It switches the target with GCC's `#pragma GCC target`; a clang build (the fuzzers) keeps the
# baseline path alone, which gives the same bits.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_sources(nprt_shading PRIVATE src/render_cpu_avx2.cpp)
  target_compile_definitions(nprt_shading PRIVATE NPRT_HAVE_AVX2_BUILD=1)
  # Copies and fills of a constant size (the 8-lane varyings that pass 2 hands the shader, 192 to
  # 768 bytes) as vector loops: GCC 12's generic tuning made them `rep movsq`, whose start-up of
  # some 30 cycles came once per eight pixels (8% of the flat style's tile function in a profile;
  # flat's shading 0.80 -> 0.68 ms, pencil's 4.75 -> 4.55, horse 1080p, one thread). Past 4 KiB, the
  # library call.
  set_source_files_properties(src/render_cpu_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mmemcpy-strategy=vector_loop:4096:noalign,libcall:-1:noalign;-mmemset-strategy=vector_loop:4096:noalign,libcall:-1:noalign")
endif()
# Same float operations in both builds: never contract a * b + c into an FMA behind our back.
target_compile_options(nprt_shading PRIVATE -ffp-contract=off)
target_include_directories(nprt_shading PUBLIC include)
target_link_libraries(nprt_shading PUBLIC nprt::raster nprt::preprocess PRIVATE nprt_options nprt::cache)

# The GLSL sources as C++ string constants, for the GL backend.
set(NPRT_GLSL_STYLES_FILE ${CMAKE_CURRENT_SOURCE_DIR}/glsl/styles.glsl)
file(READ ${NPRT_GLSL_STYLES_FILE} NPRT_GLSL_STYLES)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${NPRT_GLSL_STYLES_FILE})
configure_file(glsl_sources.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/nprt/shading/glsl_sources.hpp @ONLY)
target_include_directories(nprt_shading PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The default tonal art map, drawn once at build time and linked into the programs that render
# (tonal_art_map.cpp finds it through weak symbols; without it, as in the tests, the map is drawn).
add_executable(nprt_make_tam tools/make_tam.cpp)
target_link_libraries(nprt_make_tam PRIVATE nprt_options nprt_shading)
set(NPRT_TAM_BLOB ${CMAKE_CURRENT_BINARY_DIR}/tam_default.bin)
add_custom_command(OUTPUT ${NPRT_TAM_BLOB} COMMAND nprt_make_tam ${NPRT_TAM_BLOB} DEPENDS nprt_make_tam
                   COMMENT "Drawing the default tonal art map")
add_library(nprt_tam_builtin OBJECT tam_builtin.cpp)
target_compile_definitions(nprt_tam_builtin PRIVATE NPRT_TAM_BLOB="${NPRT_TAM_BLOB}")
set_source_files_properties(tam_builtin.cpp PROPERTIES OBJECT_DEPENDS ${NPRT_TAM_BLOB})
