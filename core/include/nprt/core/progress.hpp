#pragma once
// Progress of long work on stderr: a bar redrawn in place when stderr is a terminal, one line a
// step when it is not (a log, a pipe, a batch job's output), where carriage returns would pile up
// into one unreadable line. Every step is reported, the last one included, with the time so far.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

namespace nprt {

class Progress {
public:
  /// `task` prefixes every line ("nprt: curvature-bench"); `total` steps are expected.
  Progress(std::string task, std::size_t total, std::ostream& out = std::cerr, bool bar = isatty(STDERR_FILENO) != 0)
      : task_(std::move(task)), total_(total), out_(out), bar_(bar) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() {
    if (bar_ && drawn_) out_ << '\n' << std::flush; // the bar's line ends once
  }

  /// One more step done; `what` names it.
  void step(const std::string& what) {
    ++done_;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char time[32];
    std::snprintf(time, sizeof time, "%.1f s", s);
    const std::string count = std::to_string(done_) + "/" + std::to_string(total_);
    if (!bar_) {
      out_ << task_ << ": " << count << " " << what << ", " << time << '\n' << std::flush;
      return;
    }
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = total_ ? std::min(kWidth, kWidth * done_ / total_) : kWidth;
    std::string line = "\r" + task_ + " [" + std::string(filled, '#') + std::string(kWidth - filled, ' ') + "] " +
                       count + " " + time + " " + what;
    // Pad over a longer previous line, so that none of it is left behind.
    const std::size_t length = line.size();
    if (length < lastLength_) line.append(lastLength_ - length, ' ');
    lastLength_ = length;
    out_ << line << std::flush;
    drawn_ = true;
  }

  std::size_t done() const { return done_; }

private:
  std::string task_;
  std::size_t total_, done_ = 0, lastLength_ = 0;
  std::ostream& out_;
  bool bar_, drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

} // namespace nprt
