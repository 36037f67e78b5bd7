# nprt::preprocess — meshes in, plain arrays out: I/O, connectivity, normals (ARCHITECTURE.md).

# The mesh readers alone (mesh_io.hpp): what the reader fuzzers (tests/fuzz) link.
add_library(nprt_mesh_io STATIC src/mesh.cpp src/mesh_builder.cpp src/mesh_io.cpp src/read_off.cpp src/read_obj.cpp
                                src/read_ply.cpp src/read_stl.cpp)
target_include_directories(nprt_mesh_io PUBLIC include)
target_link_libraries(nprt_mesh_io PUBLIC nprt::core glm::glm PRIVATE nprt_options)
target_compile_definitions(nprt_mesh_io PRIVATE NPRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(nprt_preprocess
  src/connectivity.cpp
  src/geometry.cpp
  src/normals.cpp
  src/mesh_info.cpp
  src/curvature.cpp
  src/curvature_taubin.cpp
  src/curvature_rusinkiewicz.cpp
  src/curvature_quadric.cpp
  src/curvature_meyer.cpp
  src/curvature_cgal_jet.cpp
  src/curvature_normal_cycle.cpp
  src/icosphere.cpp
  src/hatch.cpp
  src/feature_edges.cpp
  src/curvature_derivatives.cpp
  src/lines.cpp
  src/chains.cpp
  src/direction_field.cpp
  src/mesh_cache.cpp
)
add_library(nprt::preprocess ALIAS nprt_preprocess)
target_include_directories(nprt_preprocess PUBLIC include)
target_link_libraries(nprt_preprocess PUBLIC nprt_mesh_io nprt::core glm::glm PRIVATE nprt_options nprt::cache)
target_compile_definitions(nprt_preprocess PRIVATE NPRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# CGAL (libcgal-dev, header-only) with Eigen (libeigen3-dev) for its jet fitting: the curvature
# benchmark's peer (surfaces uses CGAL's Delaunay triangulations as well); Eigen's sparse
# Cholesky also solves the global direction field (direction_field.cpp).
find_package(CGAL REQUIRED)
find_package(Eigen3 3.1 REQUIRED)
include(CGAL_Eigen3_support)
target_link_libraries(nprt_preprocess PRIVATE CGAL::CGAL CGAL::Eigen3_support)
