# nprt::preprocess — meshes in, plain arrays out: I/O, connectivity, normals (ARCHITECTURE.md).
add_library(nprt_preprocess
  src/mesh.cpp
  src/mesh_builder.cpp
  src/mesh_io.cpp
  src/read_off.cpp
  src/read_obj.cpp
  src/read_ply.cpp
  src/read_stl.cpp
  src/connectivity.cpp
  src/normals.cpp
  src/mesh_info.cpp
  src/curvature.cpp
  src/curvature_taubin.cpp
  src/curvature_rusinkiewicz.cpp
  src/curvature_quadric.cpp
  src/curvature_meyer.cpp
  src/curvature_cgal_jet.cpp
  src/curvature_normal_cycle.cpp
  src/surfaces.cpp
  src/triangulate.cpp
  src/hatch.cpp
  src/feature_edges.cpp
)
add_library(nprt::preprocess ALIAS nprt_preprocess)
target_include_directories(nprt_preprocess PUBLIC include)
target_link_libraries(nprt_preprocess PUBLIC glm::glm PRIVATE nprt_options TBB::tbb)
target_compile_definitions(nprt_preprocess PRIVATE NPRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# CGAL (libcgal-dev, header-only) with Eigen (libeigen3-dev) for its jet fitting: the curvature
# benchmark's peer, linked privately into the one file that calls it.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.1 REQUIRED)
include(CGAL_Eigen3_support)
target_link_libraries(nprt_preprocess PRIVATE CGAL::CGAL CGAL::Eigen3_support)
