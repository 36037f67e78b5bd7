#pragma once
// What every report names: the machine.

#include <fstream>
#include <string>

namespace nprt::app {

inline std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

} // namespace nprt::app
