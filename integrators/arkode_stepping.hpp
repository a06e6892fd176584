#pragma once
// What the single-rate ARKode adapters (ERKStep's tables, ARKStep's ImEx pairs) share: the run
// loop, the adaptive step's stability limit, and the step a checkpoint carries.
#include <arkode/arkode.h>
#include <nvector/nvector_serial.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "integrators/arkode_errors.hpp"
#include "integrators/integrator.hpp"

namespace sphfsi {

/// The stepper's own functions (ERKStep's or ARKStep's).
struct SteppingApi {
  int (*set_stop_time)(void*, realtype);
  int (*evolve)(void*, realtype, N_Vector, realtype*, int);
  int (*num_steps)(void*, long*);
  int (*current_time)(void*, realtype*);
  int (*set_stability_fn)(void*, ARKExpStabFn, void*);
  int (*set_cfl_fraction)(void*, realtype);
  int (*set_init_step)(void*, realtype);
  int (*current_step)(void*, realtype*);
  int (*num_step_attempts)(void*, long*);
  int (*num_error_failures)(void*, long*);
  int (*num_stability_limited)(void*, long*);
  int (*num_accuracy_limited)(void*, long*);
  int (*last_step)(void*, realtype*);
};

/// The statistics of a run: the stepper's counts since it started, added to `resumed` (those
/// before the checkpoint it resumed from). The right-hand side's evaluations are each
/// stepper's own to count.
inline IntegratorStats stepper_stats(void* mem, const SteppingApi& api, const IntegratorStats& resumed) {
  IntegratorStats s = resumed;
  if (!mem) return s;
  long steps = 0, attempts = 0, error_failures = 0, stability = 0, accuracy = 0;
  api.num_steps(mem, &steps);
  api.num_step_attempts(mem, &attempts);
  api.num_error_failures(mem, &error_failures);
  api.num_stability_limited(mem, &stability);
  api.num_accuracy_limited(mem, &accuracy);
  realtype h = 0.0;
  api.last_step(mem, &h);
  s.steps += steps;
  s.attempts += attempts;
  s.error_failures += error_failures;
  s.stability_limited += stability;
  s.accuracy_limited += accuracy;
  s.last_step = h;
  return s;
}

/// The system's step limit (OdeSystem::max_stable_step) as ARKode's explicit stability function,
/// for an adapter's Impl (user data) with an OdeSystem* system.
template <class Impl> int stability_limit(N_Vector y, realtype t, realtype* hstab, void* data) {
  *hstab = static_cast<Impl*>(data)->system->max_stable_step(t, N_VGetArrayPointer(y));
  return 0;
}

/// An adaptive run's steps within the system's step limit. The limit already applies the scene's
/// CFL number: ARKode's own safety fraction (0.5 by default) would make `cfl` mean half as much
/// here as for pc, and ARKode accepts fractions below 1 only, so the largest double below 1. The
/// first step is half the limit at t0 (ARKode's own estimate knows nothing of it), taken after
/// `rates` has evaluated the rates the limit reads.
template <class Impl, class Rates>
void limit_steps_by_stability(void* mem, const SteppingApi& api, Impl& m, double t0, const Real* y, Rates rates) {
  m.check(api.set_stability_fn(mem, &stability_limit<Impl>, &m), "SetStabilityFn");
  m.check(api.set_cfl_fraction(mem, std::nextafter(1.0, 0.0)), "SetCFLFraction");
  std::vector<Real> ydot(m.system->size());
  rates(t0, y, ydot.data());
  m.check(api.set_init_step(mem, 0.5 * m.system->max_stable_step(t0, y)), "SetInitStep");
}

/// A checkpoint's time, the step ARKode would try next and the statistics.
inline IntegratorState saved_stepper_state(void* mem, const SteppingApi& api, double t, const IntegratorStats& stats) {
  IntegratorState s{{"t", t}};
  realtype h = 0.0;
  if (mem) api.current_step(mem, &h);
  s["next_step"] = h;
  save_stats(stats, s);
  return s;
}

/// Resumed adaptive runs start with the step the checkpoint's run would have tried next.
inline void resume_next_step(void* mem, const SteppingApi& api, const ArkodeErrors& errors,
                             const IntegratorSettings& settings, const IntegratorState& s) {
  if (settings.fixed_step <= 0.0 && s.at("next_step") > 0.0)
    errors.check(api.set_init_step(mem, s.at("next_step")), "SetInitStep");
}

/// Advances t to exactly t_out, one step per call so that a stop request is seen between steps
/// (with the stop time set ARKode lands on t_out exactly, as in its normal mode). Returns false
/// if `stop` ended it early; throws DivergenceError naming the step (counting `steps_before`, a
/// resumed run's) and the time when ARKode fails.
inline bool advance_stepper(void* mem, const SteppingApi& api, const ArkodeErrors& errors, N_Vector y, double& t,
                            double t_out, const StopRequest& stop, const std::string& name, long steps_before) {
  errors.check(api.set_stop_time(mem, t_out), "SetStopTime");
  while (t < t_out) {
    realtype t_reached = t;
    const int flag = api.evolve(mem, t_out, y, &t_reached, ARK_ONE_STEP);
    if (flag < 0) {
      long steps = 0;
      api.num_steps(mem, &steps);
      realtype t_cur = t_reached;
      api.current_time(mem, &t_cur);
      std::ostringstream msg;
      msg << errors.what_failed() << " (" << name << " step " << steps_before + steps + 1 << ", t = " << t_cur << " s)";
      throw DivergenceError(msg.str());
    }
    t = flag == ARK_TSTOP_RETURN ? t_out : t_reached;
    if (t < t_out && stop && stop()) return false;
  }
  return true;
}

}  // namespace sphfsi
