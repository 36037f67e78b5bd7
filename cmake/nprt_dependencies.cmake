# Debian 12 packages (scripts/setup installs them).
find_package(glm REQUIRED)          # libglm-dev
find_package(TBB REQUIRED)          # libtbb-dev
find_package(CLI11 REQUIRED)        # libcli11-dev
find_package(nlohmann_json 3 REQUIRED) # nlohmann-json3-dev
find_package(PkgConfig REQUIRED)
# OpenImageIO 2.4's CMake config pulls in OpenCV headers Debian does not install; pkg-config works.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(Catch2 2 REQUIRED)     # catch2 (v2, single header)
