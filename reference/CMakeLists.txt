# nprt::reference — the independent implementations the CPU backend is checked against:
# gl (real OpenGL through EGL), embree (ray-cast visibility), compare (metrics and reports).
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(embree 3 REQUIRED)
add_library(nprt_reference src/gl_context.cpp src/gl_renderer.cpp src/compare.cpp src/embree_visibility.cpp src/explain.cpp src/line_visibility.cpp src/line_drawing.cpp)
add_library(nprt::reference ALIAS nprt_reference)
target_include_directories(nprt_reference PUBLIC include)
target_link_libraries(nprt_reference PUBLIC nprt::shading PRIVATE nprt_options PkgConfig::EPOXY PkgConfig::EGL embree TBB::tbb)
