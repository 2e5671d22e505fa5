#pragma once
// A progress bar with an estimate of the time left, drawn on standard error when it is a terminal
// (shared by `e2coop bench` and `e2coop campaign`).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>

namespace e2coop::cli {

/// "m:ss".
inline std::string clockText(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

class Progress {
 public:
  /// `total` items of which `done` are already done (resuming); `unit` names them ("points").
  Progress(std::size_t total, std::size_t done, std::string unit)
      : total_(total), start_done_(done), done_(done), unit_(std::move(unit)) {
    tty_ = ::isatty(STDERR_FILENO) != 0;
    draw();
  }
  void advance() {
    ++done_;
    draw();
  }
  void finish() {
    if (tty_) std::cerr << "\n";
  }

 private:
  void draw() const {
    if (!tty_ || total_ == 0) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const std::size_t fresh = done_ - start_done_;
    const double left = fresh ? elapsed / double(fresh) * double(total_ - done_) : 0.0;
    const int width = 30;
    const int filled = int(width * double(done_) / double(total_));
    std::cerr << "\r[" << std::string(std::size_t(filled), '#')
              << std::string(std::size_t(width - filled), '.') << "] " << done_ << "/" << total_
              << " " << unit_ << ", " << clockText(elapsed) << " elapsed"
              << (fresh ? ", ~" + clockText(left) + " left" : std::string()) << "   "
              << std::flush;
  }
  std::size_t total_, start_done_, done_;
  std::string unit_;
  bool tty_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace e2coop::cli
