#include "integrators/predictor_corrector.hpp"

#include <cmath>
#include <sstream>

namespace sphfsi {

void PredictorCorrector::initialize(OdeSystem& system, double t0, Real* y) {
  system_ = &system;
  y_ = y;
  t0_ = t_ = t0;
  rate_.assign(system.size(), 0.0);
  half_.assign(system.size(), 0.0);
}

void PredictorCorrector::step(double dt) {
  system_->increment(y_, 0.5 * dt, rate_.data(), half_.data());
  system_->finish_stage(t_ + 0.5 * dt, half_.data());
  system_->rhs(t_ + 0.5 * dt, half_.data(), rate_.data());
  system_->increment(y_, dt, rate_.data(), y_);
  system_->finish_stage(t_ + dt, y_);
  stats_.rhs_evaluations += 2;
  ++stats_.steps;
  ++stats_.attempts;
  stats_.last_step = dt;
}

IntegratorState PredictorCorrector::save() const {
  IntegratorState s{{"t", t_}, {"t0", t0_}, {"fixed_steps_taken", double(fixed_steps_taken_)}};
  save_stats(stats_, s);
  return s;
}

void PredictorCorrector::restore(OdeSystem& system, const IntegratorState& s, Real* y) {
  initialize(system, s.at("t0"), y);
  t_ = s.at("t");
  fixed_steps_taken_ = long(s.at("fixed_steps_taken"));
  stats_ = restore_stats(s);
}

bool PredictorCorrector::advance_to(double t_out, const StopRequest& stop) {
  // Steps that land within this fraction of a step of t_out land on it.
  constexpr double land = 1e-9;
  while (t_ < t_out) {
    double t_next;
    bool on_lattice = false;
    try {
      system_->rhs(t_, y_, rate_.data());
      if (fixed_step_ > 0.0) {
        // Fixed steps sit on t0 + k dt (no drift); an output time between two of them gets a
        // shortened step to it, and the next step goes on to the lattice point.
        const double lattice = t0_ + double(fixed_steps_taken_ + 1) * fixed_step_;
        on_lattice = lattice <= t_out + land * fixed_step_;
        t_next = on_lattice ? lattice : t_out;
        if (std::abs(t_next - t_out) <= land * fixed_step_) t_next = t_out;
      } else {
        const double dt = system_->max_stable_step(t_, y_);
        ++stats_.stability_limited;
        t_next = t_ + dt >= t_out - land * dt ? t_out : t_ + dt;
      }
      step(t_next - t_);
    } catch (const DivergenceError& e) {
      std::ostringstream msg;
      msg << e.what() << " (pc step " << stats_.steps + 1 << ", t = " << t_ << " s)";
      throw DivergenceError(msg.str());
    }
    if (on_lattice) ++fixed_steps_taken_;
    t_ = t_next;
    if (t_ < t_out && stop && stop()) return false;
  }
  return true;
}

}  // namespace sphfsi
