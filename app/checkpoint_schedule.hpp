#pragma once
// When a run checkpoints: at output times only (so checkpoints never change the steps taken),
// every checkpoint_interval of simulated time or checkpoint_minutes of wall time, at the end,
// and when interrupted; the last checkpoint_keep files are kept.
#include <chrono>

#include "app/run_settings.hpp"
#include "src/io/checkpoint.hpp"

namespace sphfsi {

class CheckpointSchedule {
 public:
  CheckpointSchedule(const RunSettings& run, const Checkpoint* resumed)
      : interval_(run.checkpoint_interval.value_or(10.0 * run.frame_interval)),
        seconds_(60.0 * run.checkpoint_minutes),
        keep_(run.checkpoint_keep),
        sequence_(resumed ? resumed->sequence : 0),
        last_t_(resumed ? resumed->record.at("time_s").get<double>() : 0.0) {}

  /// The time of the last checkpoint written (a resumed run's, before it writes one).
  double last_time() const { return last_t_; }
  bool due(double t, double t_end) const {
    const double wall = std::chrono::duration<double>(clock::now() - last_wall_).count();
    return (interval_ > 0.0 && t >= last_t_ + interval_ * (1.0 - 1e-9)) || (seconds_ > 0.0 && wall >= seconds_) ||
           t >= t_end * (1.0 - 1e-12);
  }
  /// Numbers c, writes it into run_dir (dropping the oldest beyond checkpoint_keep) and restarts
  /// both clocks at its time.
  void write(const std::string& run_dir, Checkpoint& c, double t) {
    c.sequence = ++sequence_;
    write_checkpoint(run_dir, c, keep_);
    last_t_ = t;
    last_wall_ = clock::now();
  }

 private:
  using clock = std::chrono::steady_clock;
  double interval_, seconds_;
  int keep_;
  long sequence_;
  double last_t_;
  clock::time_point last_wall_ = clock::now();
};

}  // namespace sphfsi
