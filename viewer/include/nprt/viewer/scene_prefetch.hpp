#pragma once
// Scenes made ahead, on one background thread, in the order given: after the first frame the
// viewer asks for the scenes that R (the style cycle) reaches next, so that a switch to a style not
// seen before finds its preprocessing (curvature, the hatching's solves, feature edges) done
// instead of waiting up to a few hundred milliseconds for it. A scene asked for while it is being
// made is waited for; one not yet begun is left to the caller (taken off the queue), as is one
// whose making failed, so that its error comes where it always did.

#include "nprt/shading/scene.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace nprt::viewer {

template <class Key> class ScenePrefetch {
public:
  using Make = std::function<shading::Scene(const Key&)>;
  struct Made {
    std::unique_ptr<shading::Scene> scene;
    double seconds = 0; ///< how long it took to make
  };

  explicit ScenePrefetch(Make make) : make_(std::move(make)) {}
  ~ScenePrefetch() {
    stop_ = true;
    if (worker_.joinable()) worker_.join(); // after the scene being made, if any
  }
  ScenePrefetch(const ScenePrefetch&) = delete;
  ScenePrefetch& operator=(const ScenePrefetch&) = delete;

  /// Starts making `keys`' scenes, once; later calls do nothing.
  void start(std::vector<Key> keys) {
    if (worker_.joinable()) return;
    queue_ = std::move(keys);
    worker_ = std::thread([this] { run(); });
  }

  /// The scene of `key` if it was made ahead (waiting for it while it is being made); none when
  /// it is not queued, not begun (then no longer queued) or failed.
  Made take(const Key& key) {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return current_ != key; });
    if (auto it = made_.find(key); it != made_.end()) {
      Made m = std::move(it->second);
      made_.erase(it);
      return m;
    }
    for (std::size_t i = next_; i < queue_.size(); ++i)
      if (queue_[i] == key) queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(i));
    return {};
  }

private:
  void run() {
    for (;;) {
      Key key;
      {
        const std::lock_guard lock(mutex_);
        if (stop_ || next_ >= queue_.size()) return;
        key = queue_[next_++];
        current_ = key;
      }
      Made m;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        m.scene = std::make_unique<shading::Scene>(make_(key));
      } catch (...) { // left to the caller, who makes it again and reports the error
      }
      m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      {
        const std::lock_guard lock(mutex_);
        if (m.scene) made_[key] = std::move(m);
        current_.reset();
      }
      done_.notify_all();
    }
  }

  Make make_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::vector<Key> queue_;
  std::size_t next_ = 0;
  std::optional<Key> current_;
  std::map<Key, Made> made_;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

} // namespace nprt::viewer
