#pragma once
// The heap kept instead of handed back: on the VMs this runs on a fresh page costs a hypervisor
// page fault, more than the work done on it (the raster's DrawBuffers keep their memory between
// calls for the same reason). glibc returns the top of the heap to the system as soon as more
// than its trim threshold lies free there; a process that estimates curvature or renders again
// and again (the viewer, the curvature study's timings) then faults in the same pages on every
// call: Rusinkiewicz's estimator on the horse ran at 28 ms once warm, 82 ms when each call's
// arrays came back fresh. keepFreedHeap() pads each growth of the heap by 64 MiB and trims only
// above 256 MiB: untouched padding costs no resident memory.

#include <malloc.h>

namespace nprt {

inline void keepFreedHeap() {
  // Setting any of these turns glibc's dynamic mmap threshold off, so it is set here to what that
  // scheme reaches once warm (32 MiB, DEFAULT_MMAP_THRESHOLD_MAX): blocks below it come from the
  // heap and are reused, larger ones are mapped and returned as before.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

} // namespace nprt
