#pragma once
// Runs the built nprt executable from a test, as a user would from a shell.

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace nprt::test {

struct Run {
  int status;
  std::string out;
};

/// nprt with `args`; stderr goes to the output too when `mergeErr`, else to /dev/null.
inline Run runNprt(const std::string& args, bool mergeErr = false) {
  const std::string cmd = std::string(NPRT_BINARY_DIR) + "/bin/nprt " + args + (mergeErr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

} // namespace nprt::test
