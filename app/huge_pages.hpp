#pragma once
// Transparent huge pages for the process's blocks. A render touches its framebuffers and draw
// buffers once each, fresh from the kernel, and on the VMs this runs on each 4 KiB page fault
// costs a hypervisor exit: page faults were a third of a 1080p three-tone render's wall time
// (perf). glibc's `glibc.malloc.hugetlb=1` tunable has malloc madvise(MADV_HUGEPAGE) its mmapped
// blocks and each growth of its heap; `glibc.malloc.top_pad` = 64 MiB makes each growth of the
// heap that large, so the many mid-sized blocks (tile bins, per-vertex arrays) lie in whole
// huge pages too (with the default 128 KiB growths a render still took some 5,000 faults, and
// 700 with this: its render stage about a third as long; resident memory the same, since the
// padding is only address space until touched). glibc reads its tunables only at exec, so nprt
// executes itself once more with them added to GLIBC_TUNABLES (from main.cpp's pre-initialisation
// function, before the libraries start: C calls only, no allocation of note), unless the variable
// already names hugetlb (a user's own choice, or the second exec), the kernel's THP mode is
// `never`, the command only prints help or the version, or the build is a sanitizer's (its own
// allocator).

namespace nprt::app {

/// Returns (nothing to do) or never returns (the process is replaced); a failed exec returns too.
void reexecWithHugePages(int argc, char** argv);

} // namespace nprt::app
