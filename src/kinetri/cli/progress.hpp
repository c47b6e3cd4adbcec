// A one-line progress bar on stderr (only when stderr is a terminal): simulated time,
// events per second and the estimated time left. Updates at most five times a second.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <unistd.h>

namespace kinetri::cli {

class Progress {
 public:
  Progress(double until, bool enabled) : until_(until), enabled_(enabled && isatty(STDERR_FILENO)) {}

  void update(double sim_time, std::uint64_t events) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double frac = until_ > 0 ? std::min(1.0, sim_time / until_) : 0.0;
    const double rate = wall > 0 ? events / wall : 0;
    const double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
    char bar[31];
    const int filled = static_cast<int>(frac * 30);
    for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
    bar[30] = 0;
    std::fprintf(stderr, "\r[%s] t = %.4g / %.4g s  %.3g events/s  ETA %.0f s   ", bar, sim_time, until_, rate, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
  }

 private:
  double until_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace kinetri::cli
