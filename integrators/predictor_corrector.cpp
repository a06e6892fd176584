#include "integrators/predictor_corrector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sphfsi {

void PredictorCorrector::initialize(OdeSystem& system, double t0, Real* y) {
  system_ = &system;
  y_ = y;
  lattice_.t0 = t_ = t0;
  rate_.assign(system.size(), 0.0);
  half_.assign(system.size(), 0.0);
  everything_ = system.all_components();
  if (multirate()) {
    if (!system.has_fast_part()) throw InputError("multi-rate pc (substeps != 1) needs a system with a fast part");
    slow_.assign(system.size(), 0.0);
    fast_.assign(system.size(), 0.0);
    fast_part_ = system.fast_components();
    slow_part_ = complement(fast_part_, system.size());
  }
  if (implicit_ && !system.has_implicit_part()) throw InputError("ImEx pc needs a system with an implicit part");
}

void PredictorCorrector::whole_rate(double t, const Real* y, Real* rate) {
  if (implicit_) system_->rhs_explicit(t, y, rate);
  else system_->rhs(t, y, rate);
}
void PredictorCorrector::slow_rate(double t, const Real* y, Real* rate) {
  if (implicit_) system_->rhs_slow_explicit(t, y, rate);
  else system_->rhs_slow(t, y, rate);
}
void PredictorCorrector::predict(double dt) {
  system_->increment(y_, 0.5 * dt, rate_.data(), half_.data(), everything_);
  if (implicit_) implicit_stage(*system_, t_ + 0.5 * dt, 0.5 * dt, half_.data(), implicit_rate_);
  system_->finish_stage(t_ + 0.5 * dt, half_.data());
}
void PredictorCorrector::add_implicit_rate(Real* rate) {
  if (implicit_) for_each_component(everything_, [&](std::size_t k) { rate[k] += implicit_rate_[k]; });
}

void PredictorCorrector::evaluate_start() {
  if (!multirate()) {
    whole_rate(t_, y_, rate_.data());
    return;
  }
  system_->rhs_fast(t_, y_, fast_.data());
  slow_rate(t_, y_, slow_.data());
  sum_parts(everything_);  // fast_ stays zero off the fast part's components
}

void PredictorCorrector::sum_parts(const ComponentRanges& part) {
  for_each_component(part, [&](std::size_t k) { rate_[k] = slow_[k] + fast_[k]; });
}

void PredictorCorrector::multirate_step(double dt, int m) {
  // Predictor: the whole system's rate at y_n; then the slow rate at the midpoint, held.
  predict(dt);
  slow_rate(t_ + 0.5 * dt, half_.data(), slow_.data());
  add_implicit_rate(slow_.data());
  // Corrector: m predictor-corrector sub-steps of z' = slow + f_fast(z) from y_n, in place, on
  // the fast part's components. The first sub-step reuses f_fast(y_n); increment() reads the
  // fast part's last evaluation, which is of the sub-step's own starting state.
  const double h = dt / m;
  for (int k = 0; k < m; ++k) {
    const double t = t_ + k * h;
    if (k > 0) system_->rhs_fast(t, y_, fast_.data());
    sum_parts(fast_part_);
    system_->increment(y_, 0.5 * h, rate_.data(), half_.data(), fast_part_);
    system_->rhs_fast(t + 0.5 * h, half_.data(), fast_.data());
    sum_parts(fast_part_);
    system_->increment(y_, h, rate_.data(), y_, fast_part_);
  }
  // The other components see the slow rate alone over the sub-steps: the same m increments
  // (so the same rounding) as sub-stepping them with the rest, without their sub-stage work.
  for (int k = 0; k < m; ++k) system_->increment(y_, h, slow_.data(), y_, slow_part_);
  system_->finish_stage(t_ + dt, y_);
  stats_.rhs_evaluations += 2;
  stats_.fast_evaluations += 2 * m;
  ++stats_.steps;
  ++stats_.attempts;
  stats_.last_step = dt;
}

void PredictorCorrector::step(double dt) {
  predict(dt);
  whole_rate(t_ + 0.5 * dt, half_.data(), rate_.data());
  add_implicit_rate(rate_.data());
  system_->increment(y_, dt, rate_.data(), y_, everything_);
  system_->finish_stage(t_ + dt, y_);
  stats_.rhs_evaluations += 2;
  ++stats_.steps;
  ++stats_.attempts;
  stats_.last_step = dt;
}

IntegratorState PredictorCorrector::save() const {
  IntegratorState s{{"t", t_}};
  lattice_.save(s);
  save_stats(stats_, s);
  return s;
}

void PredictorCorrector::restore(OdeSystem& system, const IntegratorState& s, const IntegratorVectors&, Real* y) {
  initialize(system, s.at("t0"), y);
  t_ = s.at("t");
  lattice_.restore(s);
  stats_ = restore_stats(s);
}

bool PredictorCorrector::advance_to(double t_out, const StopRequest& stop) {
  while (t_ < t_out) {
    NextStep next{};
    try {
      evaluate_start();
      next = lattice_.next(t_, t_out, [&] {
        ++stats_.stability_limited;
        return multirate() ? system_->max_multirate_step(t_, y_, substeps_) : system_->max_stable_step(t_, y_);
      });
      const double dt = next.t_next - t_;
      if (multirate()) {
        const int m = substeps_ > 0 ? substeps_ : std::max(1, int(std::ceil(dt / system_->max_fast_step(t_, y_) - 1e-9)));
        multirate_step(dt, m);
      } else {
        step(dt);
      }
    } catch (const DivergenceError& e) {
      std::ostringstream msg;
      msg << e.what() << " (pc step " << stats_.steps + 1 << ", t = " << t_ << " s)";
      throw DivergenceError(msg.str());
    }
    lattice_.passed(next);
    t_ = next.t_next;
    if (t_ < t_out && stop && stop()) return false;
  }
  return true;
}

}  // namespace sphfsi
