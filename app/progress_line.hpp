#pragma once
// The progress line on a terminal: simulated time, step, steps per second, ETA, and the solid
// particles broken away; redrawn at most twice a second, ended with a newline.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace sphfsi {

class ProgressLine {
 public:
  ProgressLine(bool quiet, std::string case_name, double t_end)
      : enabled_(!quiet && isatty(STDERR_FILENO)), case_name_(std::move(case_name)), t_end_(t_end) {}
  bool enabled() const { return enabled_; }
  void update(double t, long steps, double wall_seconds, long broken_away) {
    if (!enabled_ || std::chrono::duration<double>(clock::now() - last_).count() <= 0.5) return;
    last_ = clock::now();
    std::fprintf(stderr, "\r%s: t = %.4f / %.4f s  step %ld  %.0f steps/s  ETA %.0f s%s   ", case_name_.c_str(), t, t_end_,
                 steps, steps / wall_seconds, wall_seconds * (t_end_ - t) / t,
                 broken_away > 0 ? ("  " + std::to_string(broken_away) + " solid particles broken away").c_str() : "");
  }
  void end() const {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  bool enabled_;
  std::string case_name_;
  double t_end_;
  clock::time_point last_ = clock::now();
};

}  // namespace sphfsi
