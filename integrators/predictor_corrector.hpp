#pragma once
#include <vector>

#include "integrators/integrator.hpp"

namespace sphfsi {

/// The paper's predictor-corrector (Monaghan 1989), METHOD.md Eq. 42-44:
///   y_half = y_n + dt/2 f(t_n, y_n);   y_{n+1} = y_n + dt f(t_n + dt/2, y_half)
/// (the system may make the increments semi-implicit and recompute fields after each stage).
/// Fixed dt, or the CFL-type limit of the system evaluated at the start of each step.
class PredictorCorrector final : public Integrator {
 public:
  explicit PredictorCorrector(double fixed_step) : fixed_step_(fixed_step) {}
  void initialize(OdeSystem& system, double t0, Real* y) override;
  bool advance_to(double t_out, const StopRequest& stop = nullptr) override;
  IntegratorState save() const override;
  void restore(OdeSystem& system, const IntegratorState& state, Real* y) override;
  double time() const override { return t_; }
  IntegratorStats stats() const override { return stats_; }
  std::string name() const override { return "pc"; }
  int order() const override { return 2; }

 private:
  void step(double dt);

  double fixed_step_;
  OdeSystem* system_ = nullptr;
  Real* y_ = nullptr;
  double t0_ = 0.0, t_ = 0.0;
  long fixed_steps_taken_ = 0;  // t = t0 + k dt exactly for fixed steps (no drift)
  std::vector<Real> rate_, half_;
  IntegratorStats stats_;
};

}  // namespace sphfsi
