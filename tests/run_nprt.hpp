#pragma once
// Runs the built nprt executable from a test, as a user would from a shell.

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace nprt::test {

struct Run {
  int status;
  std::string out;
};

/// nprt with `args`; stderr goes to the output too when `mergeErr`. Otherwise it is kept aside and,
/// when nprt exits non-zero, attached to the test's next assertion (UNSCOPED_INFO), so that a
/// failed `REQUIRE(runNprt(...).status == 0)` says why.
inline Run runNprt(const std::string& args, bool mergeErr = false) {
  char errPath[] = "/tmp/nprt-test-stderr-XXXXXX";
  const int fd = mergeErr ? -1 : mkstemp(errPath);
  if (fd >= 0) close(fd);
  const std::string cmd = std::string(NPRT_BINARY_DIR) + "/bin/nprt " + args +
                          (mergeErr  ? " 2>&1"
                           : fd >= 0 ? std::string(" 2>") + errPath
                                     : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  const Run run{WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
  if (fd >= 0) {
    if (run.status != 0) {
      std::string err;
      if (FILE* e = std::fopen(errPath, "r")) {
        while ((n = fread(buf.data(), 1, buf.size(), e)) > 0 && err.size() < 20000) err.append(buf.data(), n);
        std::fclose(e);
      }
      UNSCOPED_INFO("nprt " << args << "\nexited " << run.status << ", its stderr:\n" << err);
    }
    std::remove(errPath);
  }
  return run;
}

} // namespace nprt::test
