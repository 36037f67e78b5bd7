#include "huge_pages.hpp"

#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace nprt::app {

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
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
} // namespace
#endif

void reexecWithHugePages(int argc, char** argv) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  (void)argc;
  (void)argv;
  return;
#else
  if (argc < 2) return;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--version")) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  if (!transparentHugePages()) return;
  static const char ours[] = "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864";
  const std::size_t size = (tunables ? std::strlen(tunables) + 1 : 0) + sizeof ours;
  char* value = static_cast<char*>(std::malloc(size));
  if (!value) return;
  value[0] = '\0';
  if (tunables) std::strcat(std::strcat(value, tunables), ":");
  std::strcat(value, ours);
  const char* previous = tunables ? tunables : nullptr;
  char* saved = previous ? ::strdup(previous) : nullptr;
  if (::setenv("GLIBC_TUNABLES", value, 1) == 0) ::execv("/proc/self/exe", argv);
  // The exec failed (no /proc, say): go on without, as before.
  if (saved)
    ::setenv("GLIBC_TUNABLES", saved, 1);
  else
    ::unsetenv("GLIBC_TUNABLES");
  std::free(saved);
  std::free(value);
#endif
}

} // namespace nprt::app
