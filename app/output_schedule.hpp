#pragma once
// When a run writes: frames every frame_interval, probe rows every probe_interval, both at t_end;
// the integrator stops at each of these times (the events) and at no other.
#include <algorithm>
#include <cmath>
#include <vector>

namespace sphfsi {

class OutputSchedule {
 public:
  OutputSchedule(double frame_interval, double probe_interval, double t_end)
      : frames_(times(frame_interval, t_end)), probes_(times(probe_interval, t_end)) {
    events_ = frames_;
    events_.insert(events_.end(), probes_.begin(), probes_.end());
    std::sort(events_.begin(), events_.end());
    events_.erase(std::unique(events_.begin(), events_.end(), [](double a, double b) { return same(a, b); }), events_.end());
  }
  /// Every time the integrator stops at, in order.
  const std::vector<double>& events() const { return events_; }
  /// A resumed run: the output times up to t were written before.
  void written_up_to(double t) {
    const double done = t * (1.0 + 1e-12) + 1e-300;
    while (next_frame_ < frames_.size() && frames_[next_frame_] <= done) ++next_frame_;
    while (next_probe_ < probes_.size() && probes_[next_probe_] <= done) ++next_probe_;
  }
  /// Whether a frame (a probe row) is due at event time t; each is reported once.
  bool frame_due(double t) { return due(frames_, next_frame_, t); }
  bool probe_due(double t) { return due(probes_, next_probe_, t); }

  /// Output times k * interval in (0, t_end], and t_end itself.
  static std::vector<double> times(double interval, double t_end) {
    std::vector<double> t;
    for (long k = 1;; ++k) {
      const double tk = double(k) * interval;
      if (tk > t_end * (1.0 + 1e-12)) break;
      t.push_back(std::min(tk, t_end));
    }
    if (t.empty() || t.back() < t_end * (1.0 - 1e-12)) t.push_back(t_end);
    return t;
  }

 private:
  static bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, a); }
  static bool due(const std::vector<double>& times, std::size_t& next, double t) {
    if (next < times.size() && std::abs(times[next] - t) <= 1e-12 * std::max(1.0, t)) {
      ++next;
      return true;
    }
    return false;
  }
  std::vector<double> frames_, probes_, events_;
  std::size_t next_frame_ = 0, next_probe_ = 0;
};

}  // namespace sphfsi
