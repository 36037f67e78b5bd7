#pragma once
// The project's one scheduler interface: parallel loops, per-thread scratch and thread limits.
//
// Ordinary builds run it on oneTBB. ThreadSanitizer builds (NPRT_PARALLEL_STD, set by CMake when
// NPRT_SANITIZE names `thread`) run it on std::thread instead: Debian's TBB is not built with
// TSan, so TSan cannot see its synchronisation and would report every hand-over between a TBB
// worker and the caller as a race, or miss real ones. With std::thread (instrumented by TSan's
// own interceptors) the same call sites, with the same work split, are checked.
//
// Nothing here decides a result: every caller writes disjoint outputs per index or per range,
// or reduces in a fixed order afterwards (ARCHITECTURE.md, "Threads and determinism"), so the
// two schedulers, and every thread count, give the same bits.

#include <algorithm>
#include <cstddef>
#include <utility>

#ifdef NPRT_PARALLEL_STD
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace nprt::parallel {

/// A half-open run of indices handed to one call of a forRange body.
template <class Index> struct Range {
  Index first, last;
  Index begin() const { return first; }
  Index end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
};

#ifdef NPRT_PARALLEL_STD

namespace detail {
/// The most threads a loop may use: the innermost withThreads, else the ThreadLimit, else all.
inline std::atomic<int>& limit() {
  static std::atomic<int> value{0};
  return value;
}
inline int threads() {
  const int l = limit().load();
  return l > 0 ? l : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Runs body(c) for c in [0, count) on up to threads() threads (the caller among them); the
/// first exception thrown stops the hand-out of further work and is rethrown here.
template <class Body> void run(std::size_t count, const Body& body) {
  const auto workers = static_cast<std::size_t>(std::min<std::size_t>(threads(), count));
  if (workers <= 1) {
    for (std::size_t c = 0; c < count; ++c) body(c);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex failure;
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t c; (c = next.fetch_add(1)) < count;) {
      try {
        body(c);
      } catch (...) {
        const std::lock_guard lock(failure);
        if (!error) error = std::current_exception();
        next.store(count);
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    pool.reserve(workers - 1);
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
  } // joined
  if (error) std::rethrow_exception(error);
}
} // namespace detail

/// body(Range{lo, hi}) over [begin, end) in pieces of at most `grain` indices.
template <class Index, class Body> void forRange(Index begin, Index end, Index grain, const Body& body) {
  if (!(begin < end)) return;
  const auto n = static_cast<std::size_t>(end - begin);
  const std::size_t g = std::max<std::size_t>(1, static_cast<std::size_t>(grain));
  detail::run((n + g - 1) / g, [&](std::size_t c) {
    const auto lo = static_cast<Index>(begin + static_cast<Index>(c * g));
    const auto hi = static_cast<Index>(begin + static_cast<Index>(std::min(n, (c + 1) * g)));
    body(Range<Index>{lo, hi});
  });
}

/// body(i) for every i in [begin, end).
template <class Index, class Body> void forEach(Index begin, Index end, const Body& body) {
  if (!(begin < end)) return;
  detail::run(static_cast<std::size_t>(end - begin), [&](std::size_t c) { body(static_cast<Index>(begin + c)); });
}

/// One T per thread that asks for it (tbb::enumerable_thread_specific's role): scratch memory.
template <class T> class PerThread {
public:
  T& local() {
    const std::lock_guard lock(mutex_);
    auto& slot = slots_[std::this_thread::get_id()];
    if (!slot) slot = std::make_unique<T>();
    return *slot;
  }

private:
  std::mutex mutex_;
  std::map<std::thread::id, std::unique_ptr<T>> slots_;
};

/// While alive, loops use at most `threads` threads (the command line's --threads).
class ThreadLimit {
public:
  explicit ThreadLimit(int threads) : previous_(detail::limit().exchange(threads)) {}
  ~ThreadLimit() { detail::limit().store(previous_); }
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

private:
  int previous_;
};

/// f() with its loops on at most `threads` threads (benches and tests that compare thread counts).
template <class F> decltype(auto) withThreads(int threads, F&& f) {
  const ThreadLimit limit(threads);
  return std::forward<F>(f)();
}

#else // oneTBB

template <class Index, class Body> void forRange(Index begin, Index end, Index grain, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<Index>(begin, end, std::max<Index>(grain, 1)),
                    [&](const tbb::blocked_range<Index>& r) {
                      body(Range<Index>{r.begin(), r.end()});
                    });
}

template <class Index, class Body> void forEach(Index begin, Index end, const Body& body) {
  tbb::parallel_for(begin, end, body);
}

template <class T> class PerThread {
public:
  T& local() { return slots_.local(); }

private:
  tbb::enumerable_thread_specific<T> slots_;
};

class ThreadLimit {
public:
  explicit ThreadLimit(int threads)
      : control_(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(std::max(threads, 1))) {}

private:
  tbb::global_control control_;
};

template <class F> decltype(auto) withThreads(int threads, F&& f) {
  tbb::task_arena arena(std::max(threads, 1));
  return arena.execute(std::forward<F>(f));
}

#endif

} // namespace nprt::parallel
