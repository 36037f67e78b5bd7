#pragma once
// Where a command's time goes (bench/latency.py's stage breakdown): with NPRT_STAGES set, each
// Stage scope adds its wall time to its name's total, and the process prints the totals on
// stderr at exit as one line, `nprt: stages {"read": 41.2, ...}` (milliseconds). Unset, a scope
// costs one relaxed load.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

namespace nprt {

namespace detail {
struct StageTotals {
  std::mutex mutex;
  std::map<std::string, double> ms;
  std::atomic<bool> enabled{std::getenv("NPRT_STAGES") != nullptr};
  ~StageTotals() {
    if (!enabled || ms.empty()) return;
    std::string line = "nprt: stages {";
    for (const auto& [name, t] : ms) {
      char b[64];
      std::snprintf(b, sizeof b, "%.3f", t);
      line.append(line.back() == '{' ? "\"" : ", \"").append(name).append("\": ").append(b);
    }
    std::fprintf(stderr, "%s}\n", line.c_str());
  }
};
inline StageTotals& stageTotals() {
  static StageTotals t;
  return t;
}
} // namespace detail

class Stage {
public:
  explicit Stage(const char* name) { next(name); }
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;
  ~Stage() { stop(); }
  /// Ends this stage and starts `name`.
  void next(const char* name) {
    stop();
    if (!detail::stageTotals().enabled) return;
    name_ = name;
    start_ = std::chrono::steady_clock::now();
  }
  void stop() {
    if (!name_) return;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    auto& t = detail::stageTotals();
    const std::lock_guard lock(t.mutex);
    t.ms[name_] += ms;
    name_ = nullptr;
  }

private:
  const char* name_ = nullptr;
  std::chrono::steady_clock::time_point start_{};
};

} // namespace nprt
