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
  src/curvature_taubin.cpp
  src/curvature_rusinkiewicz.cpp
  src/curvature_quadric.cpp
  src/curvature_meyer.cpp
  src/surfaces.cpp
  src/hatch.cpp
  src/feature_edges.cpp
)
add_library(nprt::preprocess ALIAS nprt_preprocess)
target_include_directories(nprt_preprocess PUBLIC include)
target_link_libraries(nprt_preprocess PUBLIC glm::glm PRIVATE nprt_options TBB::tbb)
target_compile_definitions(nprt_preprocess PRIVATE NPRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
