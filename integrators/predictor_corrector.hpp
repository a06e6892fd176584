#pragma once
#include <vector>

#include "integrators/integrator.hpp"
#include "integrators/stepping_rules.hpp"

namespace sphfsi {

/// The paper's predictor-corrector (Monaghan 1989), METHOD.md Eq. 42-44:
///   y_half = y_n + dt/2 f(t_n, y_n);   y_{n+1} = y_n + dt f(t_n + dt/2, y_half)
/// (the system may make the increments semi-implicit and recompute fields after each stage).
/// Fixed dt, or the CFL-type limit of the system evaluated at the start of each step.
///
/// Multi-rate (substeps != 1, for a system with a fast part): the slow rate is evaluated at
/// y_n and at the predicted midpoint as above, and held while the fast part is sub-cycled with
/// the same predictor-corrector over m sub-steps of dt/m (the classic solid sub-cycling):
///   y_half = y_n + dt/2 (f_s + f_f)(y_n);   z' = f_s(y_half) + f_f(z), z(t_n) = y_n -> y_{n+1}.
/// Second order; 2 slow and 2m fast evaluations a step. dt is then the slow part's limit (or the
/// fixed step), and m given or, with substeps = 0, ceil(dt / the fast part's sub-step limit,
/// OdeSystem::max_fast_step). Only the fast part's components (OdeSystem::fast_components) are
/// sub-stepped with their sub-stages; the others take the m sub-steps' increments of the held
/// slow rate alone.
///
/// ImEx (implicit = true, for a system with an implicit part f_I): the predictor takes the stiff
/// part by backward Euler, the corrector takes it at the predicted midpoint,
///   y_half = S(dt/2)[y_n + dt/2 f_E(y_n)];   y_{n+1} = y_n + dt (f_E + f_I)(y_half),
/// where S(g)[a] solves z = a + g f_I(z) (OdeSystem::solve_implicit). Still second order; for a
/// linear damping f_I = -lambda v the step multiplies v by (1 - lambda dt/2) / (1 + lambda dt/2),
/// |.| <= 1 at any step (A-stable), so f_E's limits alone set the step. Multi-rate, the held
/// slow rate is (f_slow - f_I + f_I)(y_half) in the same way, so the fast part's sub-steps (the
/// gate) and the slow components (the water) see one and the same barrier over the step.
class PredictorCorrector final : public Integrator {
 public:
  explicit PredictorCorrector(double fixed_step, int substeps = 1, bool implicit = false)
      : substeps_(substeps), implicit_(implicit) {
    lattice_.step = fixed_step;
  }
  void initialize(OdeSystem& system, double t0, Real* y) override;
  bool advance_to(double t_out, const StopRequest& stop = nullptr) override;
  IntegratorState save() const override;
  void restore(OdeSystem& system, const IntegratorState& state, const IntegratorVectors& vectors, Real* y) override;
  double time() const override { return t_; }
  IntegratorStats stats() const override { return stats_; }
  std::string name() const override { return substeps_ == 1 ? "pc" : "pc-multirate"; }
  std::string notes() const override {
    return implicit_ ? "ImEx: the system's implicit part by backward Euler over each stage" : "";
  }
  int order() const override { return 2; }

 private:
  void step(double dt);
  void multirate_step(double dt, int substeps);
  /// The rate at (t_, y_) into rate_ (and its parts into slow_, fast_ when multi-rate).
  void evaluate_start();
  void sum_parts(const ComponentRanges& part);  // rate_ = slow_ + fast_ on the part
  bool multirate() const { return substeps_ != 1; }
  // The whole rate and the slow part's: f or f_E (ImEx).
  void whole_rate(double t, const Real* y, Real* rate);
  void slow_rate(double t, const Real* y, Real* rate);
  /// half_ = y_ + dt/2 rate_, its implicit part solved (ImEx; f_I there kept in implicit_rate_),
  /// its recomputed fields.
  void predict(double dt);
  /// rate += f_I at the predicted midpoint (ImEx).
  void add_implicit_rate(Real* rate);

  int substeps_;
  bool implicit_;
  StepLattice lattice_;
  OdeSystem* system_ = nullptr;
  Real* y_ = nullptr;
  double t_ = 0.0;
  std::vector<Real> rate_, half_;
  ComponentRanges everything_;
  // Multi-rate only: the rates of the two parts, and the components the fast part changes
  // (sub-stepped) and the others (advanced by the slow rate alone).
  std::vector<Real> slow_, fast_, implicit_rate_;
  ComponentRanges fast_part_, slow_part_;
  IntegratorStats stats_;
};

}  // namespace sphfsi
