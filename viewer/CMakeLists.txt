# nprt::viewer — `nprt view`, an edge like the command line: a GLFW window over shading and
# reference, with no rendering logic of its own. The controls and the replay format need no
# window (nprt_viewer_input, unit-tested); the window part needs GLFW 3 and X.
add_library(nprt_viewer_input src/controls.cpp src/replay.cpp)
target_include_directories(nprt_viewer_input PUBLIC include)
target_link_libraries(nprt_viewer_input PUBLIC nprt::shading PRIVATE nprt_options)

pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
add_library(nprt_viewer src/viewer.cpp)
add_library(nprt::viewer ALIAS nprt_viewer)
target_include_directories(nprt_viewer PUBLIC include)
target_link_libraries(nprt_viewer PUBLIC nprt_viewer_input nprt::gl nprt::embree
                                  PRIVATE nprt_options nprt_image_io PkgConfig::GLFW3 PkgConfig::EPOXY TBB::tbb)
