// Draws the default tonal art map (TamParams{}) and writes it in the disk cache's level format
// (tonalArtMapBytes): the build links it into nprt and the Python module as the built-in map
// (shading/tam_builtin.cpp), so that a first pencil render does not draw it.
//   nprt_make_tam OUT.bin

#include "nprt/shading/tonal_art_map.hpp"

#include <cstdio>
#include <fstream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: nprt_make_tam OUT.bin\n");
    return 2;
  }
  const std::string bytes = nprt::shading::tonalArtMapBytes(nprt::shading::makeTonalArtMap().texture());
  std::ofstream out(argv[1], std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return out ? 0 : 1;
}
