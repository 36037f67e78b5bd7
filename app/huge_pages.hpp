#pragma once
// Transparent huge pages for the process's large blocks. A render touches its framebuffers and
// draw buffers once each, fresh from the kernel: with 4 KiB pages the page faults were a third of
// a 1080p three-tone render's wall time (perf), and glibc's `glibc.malloc.hugetlb=1` tunable
// (madvise(MADV_HUGEPAGE) on malloc's mmapped blocks) takes `nprt render` of the horse at 1080p
// from 259 to 162 ms, the default pencil from 1061 to 734 ms, `nprt info` from 77 to 60 ms
// (bench/latency.py, this machine). glibc reads its tunables only at exec, so nprt executes
// itself once more with the tunable added to GLIBC_TUNABLES (about 8 ms), unless the variable
// already names it (a user's own choice, or the second exec), the kernel's THP mode is `never`,
// the command only prints help or the version, or the build is a sanitizer's (its own allocator).

namespace nprt::app {

/// Returns (nothing to do) or never returns (the process is replaced); a failed exec returns too.
void reexecWithHugePages(int argc, char** argv);

} // namespace nprt::app
