#pragma once
// What the hand-written integrators (pc and the schemes of symplectic.hpp) share: where the
// next step ends, and the implicit stage of the ImEx split.
#include <cmath>
#include <vector>

#include "integrators/integrator.hpp"
#include "src/core/ode_system.hpp"

namespace sphfsi {

struct NextStep {
  double t_next;
  bool on_lattice;  // a fixed step that ends on t0 + (k + 1) dt
};

/// The end of the next step from t toward t_out. Fixed steps (fixed_step > 0) sit on the
/// lattice t0 + k dt, k = fixed_steps_taken + 1 (no drift); an output time between two of them
/// gets a shortened step to it, and the next step goes on to the lattice point. Otherwise the
/// step is auto_step(). Steps that land within a billionth of a step of t_out land on it.
template <class AutoStep>
NextStep next_step(double t, double t_out, double t0, long fixed_steps_taken, double fixed_step, AutoStep&& auto_step) {
  constexpr double land = 1e-9;
  if (fixed_step > 0.0) {
    const double lattice = t0 + double(fixed_steps_taken + 1) * fixed_step;
    const bool on_lattice = lattice <= t_out + land * fixed_step;
    double t_next = on_lattice ? lattice : t_out;
    if (std::abs(t_next - t_out) <= land * fixed_step) t_next = t_out;
    return {t_next, on_lattice};
  }
  const double dt = auto_step();
  return {t + dt >= t_out - land * dt ? t_out : t + dt, false};
}

/// The fixed-step lattice t0 + k dt of a run (no drift over many steps), and where it stands.
struct StepLattice {
  double step = 0.0;  // > 0: fixed steps; 0: the caller's auto_step()
  double t0 = 0.0;
  long taken = 0;     // lattice points reached
  template <class AutoStep> NextStep next(double t, double t_out, AutoStep&& auto_step) const {
    return next_step(t, t_out, t0, taken, step, auto_step);
  }
  void passed(const NextStep& next) {
    if (next.on_lattice) ++taken;
  }
  void save(IntegratorState& s) const {
    s["t0"] = t0;
    s["fixed_steps_taken"] = double(taken);
  }
  void restore(const IntegratorState& s) {
    t0 = s.at("t0");
    taken = long(s.at("fixed_steps_taken"));
  }
};

/// The implicit stage of the ImEx split: z = a + g f_I(t, z) solved in place (z holds a on
/// entry, OdeSystem::solve_implicit), and f_I at the solution, (z - a) / g, into
/// implicit_rate, without evaluating it again.
inline void implicit_stage(OdeSystem& system, double t, double g, Real* z, std::vector<Real>& implicit_rate) {
  implicit_rate.assign(z, z + system.size());
  system.solve_implicit(t, g, z);
  for_each_component(system.all_components(), [&](std::size_t k) { implicit_rate[k] = (z[k] - implicit_rate[k]) / g; });
}

}  // namespace sphfsi
