#pragma once
// The contract between physics and integrators: y' = f(t, y) over a flat state vector.
// rhs/ implements it, integrators/ drive it; neither knows the other.
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "src/core/parallel.hpp"
#include "src/core/types.hpp"

namespace sphfsi {

/// The components [begin, end) of a state vector.
struct ComponentRange {
  std::size_t begin, end;
};
using ComponentRanges = std::vector<ComponentRange>;
inline std::size_t component_count(const ComponentRanges& part) {
  std::size_t n = 0;
  for (const ComponentRange& range : part) n += range.end - range.begin;
  return n;
}
/// The components of a state of n values outside `part` (increasing ranges inside it).
inline ComponentRanges complement(const ComponentRanges& part, std::size_t n) {
  ComponentRanges gaps;
  std::size_t next = 0;
  for (const ComponentRange& range : part) {
    if (range.begin < next || range.end < range.begin || range.end > n)
      throw std::logic_error("component ranges must be increasing ranges inside the state");
    if (range.begin > next) gaps.push_back({next, range.begin});
    next = range.end;
  }
  if (next < n) gaps.push_back({next, n});
  return gaps;
}
/// The components in both parts (each of increasing ranges), in increasing ranges.
inline ComponentRanges intersection(const ComponentRanges& a, const ComponentRanges& b) {
  ComponentRanges both;
  for (const ComponentRange& r : a)
    for (const ComponentRange& s : b) {
      const std::size_t begin = std::max(r.begin, s.begin), end = std::min(r.end, s.end);
      if (begin < end) both.push_back({begin, end});
    }
  return both;
}
/// f(k) for every component k of the part, on a team of threads when the part is worth one:
/// `terms` is how many values f sums per component (1: a few operations, as y0 + dt rate).
template <class F> void for_each_component(const ComponentRanges& part, F f, std::size_t terms = 1) {
#pragma omp parallel if (worth_a_team(terms * component_count(part)))
  for (const ComponentRange& range : part) {
#pragma omp for schedule(static) nowait
    for (std::size_t k = range.begin; k < range.end; ++k) f(k);
  }
}

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  virtual std::size_t size() const = 0;
  /// ydot = f(t, y). Throws DivergenceError when the state is no longer physical.
  virtual void rhs(Real t, const Real* y, Real* ydot) = 0;
  /// The largest step the explicit stability limits allow at (t, y), from the rates of the most
  /// recent rhs() call.
  virtual Real max_stable_step(Real t, const Real* y) = 0;
  /// Natural size of each component (for per-field absolute tolerances); scale[i] > 0.
  virtual void component_scales(Real* scale) const = 0;

  /// A split f = f_slow + f_fast for multi-rate integrators: the fast part carries the stiff
  /// waves of one subsystem and is cheap to evaluate, the slow part everything else. Systems
  /// without one leave has_fast_part() false.
  virtual bool has_fast_part() const { return false; }
  virtual void rhs_slow(Real /*t*/, const Real* /*y*/, Real* /*ydot*/) { throw std::logic_error("no multi-rate split"); }
  virtual void rhs_fast(Real /*t*/, const Real* /*y*/, Real* /*ydot*/) { throw std::logic_error("no multi-rate split"); }
  /// The largest step the slow part's stability limits allow (the fast part sub-stepped).
  virtual Real max_slow_step(Real t, const Real* y) { return max_stable_step(t, y); }
  /// The step of a multi-rate scheme that takes `substeps` sub-steps of the fast part a step (0:
  /// as many as max_fast_step needs): the slow part's limit, and with a fixed number of
  /// sub-steps at most that many stable steps, beyond which the sub-steps leave the fast part's
  /// own limit.
  virtual Real max_multirate_step(Real t, const Real* y, int substeps) {
    const Real slow = max_slow_step(t, y);
    return substeps > 0 ? std::min(slow, substeps * max_stable_step(t, y)) : slow;
  }
  /// The largest sub-step of the fast part alone (how many sub-steps a slow step needs).
  virtual Real max_fast_step(Real t, const Real* y) { return max_stable_step(t, y); }
  /// The components the fast part changes, in increasing order: rhs_fast() reads y and writes
  /// ydot on these alone, and its rates are zero on the others, so a multi-rate integrator may
  /// sub-step these alone and advance the rest with the slow rate. By default all of y.
  virtual ComponentRanges fast_components() const { return all_components(); }
  /// All of y, as one range.
  ComponentRanges all_components() const { return {{0, size()}}; }

  /// An additive split f = f_E + f_I for implicit-explicit (ImEx) integrators: f_I carries a
  /// stiff term, f_E everything else (and, with a multi-rate split, f_I is part of the slow
  /// part). f_I changes velocities alone and its coefficients depend on positions alone, so a
  /// stage z = a + gamma f_I(t, z) keeps the positions of a. Systems without one leave
  /// has_implicit_part() false, and then f_E = f.
  virtual bool has_implicit_part() const { return false; }
  /// f_E = f - f_I, and f_slow - f_I; the step limits asked after them are those of f_E.
  virtual void rhs_explicit(Real t, const Real* y, Real* ydot) { rhs(t, y, ydot); }
  virtual void rhs_slow_explicit(Real t, const Real* y, Real* ydot) { rhs_slow(t, y, ydot); }
  /// f_I(t, y) (zero on the components it does not change).
  virtual void rhs_implicit(Real /*t*/, const Real* /*y*/, Real* ydot) { std::fill(ydot, ydot + size(), 0.0); }
  /// The stage equation z = a + gamma f_I(t, z), solved in place: z holds a on entry. Throws
  /// DivergenceError when the solve fails.
  virtual void solve_implicit(Real /*t*/, Real /*gamma*/, Real* /*z*/) {}
  /// For Newton-Krylov solvers: prepare_implicit_jacobian(t, y) takes the Jacobian J_I of f_I at
  /// y, and implicit_jacobian_times(w, jw) then gives jw = J_I w, until the next prepare.
  virtual void prepare_implicit_jacobian(Real /*t*/, const Real* /*y*/) {}
  virtual void implicit_jacobian_times(const Real* /*w*/, Real* jw) { std::fill(jw, jw + size(), 0.0); }

  /// For schemes that move positions apart from the other fields (leapfrog, symplectic and
  /// Verlet schemes): which components are positions, which is the velocity of each (the same
  /// count, in the same order), and which are densities (a scheme may update them by its own
  /// rule). A position's rate is its velocity plus whatever the system adds to it (XSPH), which
  /// may depend on velocities. The rest (velocities, densities, stresses) is kicked by its rate.
  /// Systems without positions leave the ranges empty.
  struct Kinematics {
    ComponentRanges positions, velocities, densities;
  };
  virtual Kinematics kinematics() const { return {}; }

  /// For dual-criteria time stepping: hold_configuration(y) computes the pair configuration
  /// (which neighbours interact, their kernel values and gradients) at y's positions once, and
  /// the evaluations after it take their pairs from there, with their own velocities, densities
  /// and stresses, until release_configuration(). The positions move on and the pair sums do
  /// not see it: an approximation of f, close over a step short against h / |v|, which
  /// max_advection_step() gives at CFL number 1 (from the rates of the most recent rhs() call).
  /// Systems that cannot leave can_hold_configuration() false.
  virtual bool can_hold_configuration() const { return false; }
  virtual void hold_configuration(const Real* /*y*/) { throw std::logic_error("no configuration to hold"); }
  virtual void release_configuration() {}
  virtual Real max_advection_step(Real /*t*/, const Real* /*y*/) { throw std::logic_error("no advection step"); }

  /// The stage hook, for every integrator: replaces the fields of a stage or step's state that
  /// are recomputed from the others (density summation, METHOD Eq. 17), before f is evaluated
  /// there. The pc and the SPH schemes call it after each stage, the ARKode adapters as
  /// ARKode's stage and step postprocessing, where finishes_stages() says it does something.
  virtual void finish_stage(Real /*t*/, Real* /*y*/) {}
  virtual bool finishes_stages() const { return false; }
  /// For the schemes that form their stages as y0 + dt * rate themselves (the pc and the SPH
  /// schemes): y_out = y0 + dt * rate on the components in `part` (the others of y_out are left
  /// as they are), where the system may apply a semi-implicit update to some fields (METHOD
  /// Eq. 28). A Runge-Kutta stage is a combination of several rates, which this cannot take.
  virtual void increment(const Real* y0, Real dt, const Real* rate, Real* y_out, const ComponentRanges& part) {
    for_each_component(part, [&](std::size_t k) { y_out[k] = y0[k] + dt * rate[k]; });
  }
};

}  // namespace sphfsi
