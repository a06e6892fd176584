#pragma once
// What the run loop needs from a time integrator. Integrators see only an OdeSystem.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "src/core/ode_system.hpp"

namespace sphfsi {

struct IntegratorStats {
  long steps = 0;              // accepted steps
  long attempts = 0;           // steps tried (accepted + rejected)
  long error_failures = 0;     // rejected by the error test
  long stability_limited = 0;  // accepted steps whose size the stability limit set
  long accuracy_limited = 0;   // accepted steps whose size the error controller set
  long rhs_evaluations = 0;    // of the whole system (multi-rate: of its slow part)
  long fast_evaluations = 0;   // of the fast part alone (multi-rate)
  long advection_steps = 0;    // dual: steps over which the pair configuration was held
  double last_step = 0.0;      // [s]
};

/// What a checkpoint keeps of an integrator beside the state vector: named numbers (times,
/// step counts, step sizes, statistics).
using IntegratorState = std::map<std::string, double>;
/// And the vectors a checkpoint keeps of an integrator (an earlier state of a multistep scheme,
/// the point a reused rate was taken at), by name.
using IntegratorVectors = std::map<std::string, std::vector<Real>>;

/// Asked between steps; true ends advance_to early (an interrupted run).
using StopRequest = std::function<bool()>;

/// Settings common to every integrator, from the case parameters.
struct IntegratorSettings {
  std::string spec = "pc";  // "pc", "kdk", "kdk2", "symplectic", "verlet", "dual", "erk:TABLE", "ark:PAIR", "mri:COUPLING"
  double fixed_step = 0.0;  // > 0: fixed step [s]; 0: CFL limit (pc, symplectic.hpp) or adaptive (erk, ark)
  int substeps = 1;         // pc, kdk2, dual: fast sub-steps per step (multi-rate); 0: from the stability limits
  double rtol = 1e-4;
  double atol = 1e-4;       // times each component's natural scale
  bool implicit = false;    // pc and symplectic.hpp's schemes: the system's implicit part (OdeSystem::solve_implicit)
  int verlet_steps = 40;    // verlet: every this many steps one forward-Euler step
  double advection_cfl = 0.25;  // dual: the advection step, times OdeSystem::max_advection_step
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Starts from y at t0. The integrator keeps its own work vectors; y stays the caller's.
  virtual void initialize(OdeSystem& system, double t0, Real* y) = 0;
  /// Advances y to exactly t_out, step by step; returns false if `stop` asked it to end after a
  /// step before t_out (time() then tells where). Throws DivergenceError naming the step and
  /// time when it cannot go on.
  virtual bool advance_to(double t_out, const StopRequest& stop = nullptr) = 0;
  virtual double time() const = 0;
  virtual IntegratorStats stats() const = 0;
  virtual std::string name() const = 0;
  virtual int order() const = 0;
  /// Everything besides y that the integrator needs to go on exactly as it would have.
  virtual IntegratorState save() const = 0;
  virtual IntegratorVectors save_vectors() const { return {}; }
  /// Instead of initialize(): continues from a checkpoint, y holding its state vector.
  virtual void restore(OdeSystem& system, const IntegratorState& state, const IntegratorVectors& vectors, Real* y) = 0;
  /// Anything a reader of the run record should know about how the method ran.
  virtual std::string notes() const { return ""; }
};

/// The statistics as named numbers, and back (for save() and restore()).
void save_stats(const IntegratorStats& stats, IntegratorState& state);
IntegratorStats restore_stats(const IntegratorState& state);

/// "pc" or "erk:NAME"; throws InputError for an unknown integrator or Butcher table.
std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings);

}  // namespace sphfsi
