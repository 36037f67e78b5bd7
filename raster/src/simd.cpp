#include "nprt/raster/simd.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace nprt::raster {

namespace {
bool cpuHasAvx2() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

std::atomic<bool>& enabled() {
  static std::atomic<bool> e{[] {
    const char* env = std::getenv("NPRT_SIMD");
    return !(env && (!std::strcmp(env, "off") || !std::strcmp(env, "0")));
  }()};
  return e;
}
} // namespace

bool simdActive() {
  static const bool cpu = cpuHasAvx2();
  return cpu && enabled().load(std::memory_order_relaxed);
}

void setSimdEnabled(bool on) { enabled().store(on, std::memory_order_relaxed); }
bool simdEnabled() { return enabled().load(std::memory_order_relaxed); }

std::string_view simdName() { return simdActive() ? "avx2" : "scalar"; }

} // namespace nprt::raster
