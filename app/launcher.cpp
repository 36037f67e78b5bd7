// The `nprt` command: a few C calls, linked statically, that start the program (../libexec/nprt,
// main.cpp) with glibc's malloc tunables for transparent huge pages.
//
// Why huge pages: a render touches its framebuffers and draw buffers once each, fresh from the
// kernel, and on the VMs this runs on each 4 KiB page fault costs a hypervisor exit; a 1080p
// three-tone render of the horse took 3x as long with 4 KiB pages (bench/latency.py's command
// with GLIBC_TUNABLES=glibc.malloc.hugetlb=0). `glibc.malloc.hugetlb=1` has malloc
// madvise(MADV_HUGEPAGE) its mmapped blocks and each growth of its heap; `glibc.malloc.top_pad` =
// 64 MiB makes each growth of the heap that large, so the many mid-sized blocks (tile bins,
// per-vertex arrays) lie in whole huge pages too (resident memory the same: the padding is only
// address space until touched).
//
// Why here: glibc reads its tunables only when a program starts. The program executing itself
// again with them mapped and relocated its eleven shared libraries twice, about 3 ms of a 45 ms
// render; this executable has none and starts in about a millisecond. A user's own GLIBC_TUNABLES
// is kept, and left alone when it already names hugetlb; nothing is added when the kernel's THP
// mode is `never`. The sanitizers' builds get the tunables too, which their allocators ignore.

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace {
/// Whether the kernel's THP mode (the file's bracketed choice) is other than `never`.
bool transparentHugePages() {
  const int fd = ::open("/sys/kernel/mm/transparent_hugepage/enabled", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char mode[128] = {};
  const ssize_t n = ::read(fd, mode, sizeof mode - 1);
  ::close(fd);
  return n > 0 && std::strstr(mode, "[never]") == nullptr;
}

constexpr char kProgram[] = "/../libexec/nprt";
constexpr char kTunables[] = "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864";
} // namespace

int main(int /*argc*/, char** argv) {
  char program[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", program, sizeof program - sizeof kProgram);
  if (n <= 0) {
    std::fputs("nprt: error: cannot find the nprt program: /proc/self/exe is unreadable\n", stderr);
    return 127;
  }
  program[n] = '\0'; // an absolute path: the kernel's
  std::strcpy(std::strrchr(program, '/'), kProgram);

  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (!(tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) && transparentHugePages()) {
    static char value[4096];
    if (std::snprintf(value, sizeof value, "%s%s%s", tunables ? tunables : "", tunables ? ":" : "", kTunables) <
        static_cast<int>(sizeof value))
      ::setenv("GLIBC_TUNABLES", value, 1);
  }
  ::execv(program, argv);
  std::fprintf(stderr, "nprt: error: cannot start %s: %s\n", program, std::strerror(errno));
  return 127;
}
