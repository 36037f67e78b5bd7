# nprt_surfaces — the analytic test surfaces with their exact curvature (the ground truth that the
# tests, the benches, `nprt curvature-bench` and Python's nprt.test_surface measure against), and
# CGAL's Delaunay triangulations for the irregular family. Not part of the renderer.
find_package(CGAL REQUIRED)
add_library(nprt_surfaces STATIC src/surfaces.cpp src/triangulate.cpp)
target_include_directories(nprt_surfaces PUBLIC include)
target_link_libraries(nprt_surfaces PUBLIC nprt::preprocess PRIVATE nprt_options CGAL::CGAL)
