#include "app/run_settings.hpp"

#include "cases/common.hpp"

namespace sphfsi {

void RunSettings::bind(ParameterBinding& b) {
  using C = Parameters::Check;
  b.integer(dim, "dim", "spatial dimension (2 or 3)");
  b.real(t_end, "t_end", "s", "simulated end time", C::positive);
  b.real(frame_interval, "frame_interval", "s", "time between frames in frames.h5", C::positive);
  b.real(probe_interval, "probe_interval", "s", "time between rows of probes.csv", C::positive);
  b.text(probes, "probes",
         "probes of your own, after the case's: items separated by ';', each [NAME=]KIND(ARGS): pressure(x, y[, z], "
         "size_x, size_y[, size_z]) a sensor's pressure [Pa], level(x) the water level [m], velocity(x, y[, z]) [m/s]");
  b.real_or_auto(checkpoint_interval, "checkpoint_interval", "s", "simulated time between checkpoints (auto: 10 frame intervals; 0: only at the end)", C::non_negative);
  b.real(checkpoint_minutes, "checkpoint_minutes", "min", "wall-clock time between checkpoints (0: none by the clock)", C::non_negative);
  b.integer(checkpoint_keep, "checkpoint_keep", "checkpoints kept in DIR/checkpoints (the newest)");
}

void TimeSteppingSettings::bind(ParameterBinding& b) {
  using C = Parameters::Check;
  b.text(integrator, "integrator", "pc, kdk (leapfrog kick-drift-kick, one evaluation), kdk2 (leapfrog, velocities kicked, the rest drifted; two evaluations), symplectic (DualSPHysics' symplectic position Verlet), verlet (DualSPHysics' Verlet), dual (SPHinXsys' dual-criteria time stepping: kdk2 acoustic steps, the pair configuration held over each advection step), erk:TABLE_NAME (an ARKode explicit Butcher table), ark:PAIR (ARKode ARKStep ImEx, e.g. ark:ark324: the barrier force implicit) or mri:COUPLING (ARKode MRIStep, fluid slow, solid fast)");
  b.real_or_auto(dt, "dt", "s", "time step: a number for fixed steps, auto for the CFL limit (pc, kdk, kdk2, symplectic, verlet, dual) or adaptive steps (erk, ark)");
  b.integer(verlet_steps, "verlet_steps", "verlet integrator: one forward-Euler step every this many steps", C::positive);
  b.real(advection_cfl, "advection_cfl", "", "dual integrator: advection step advection_cfl h / max(|v|max, v_ref, nu / h), the pair configuration held over it", C::positive);
  b.integer(substeps, "substeps", "multi-rate solid sub-steps: pc, per fluid step dt (1: single-rate); kdk2 and dual, per step when 2 or more; mri, per stage interval; 0: as many as the solid's limit at substep_cfl needs (pc; one for the single-rate integrators)", C::non_negative);
  b.real(rtol, "rtol", "", "relative tolerance of adaptive ERK runs", C::positive);
  b.real(atol, "atol", "", "absolute tolerance of adaptive ERK runs, in units of each field's scale (dx, sqrt(g H), rho0)", C::positive);
}

Parameters case_parameters(const CaseInfo& info) {
  Parameters p;
  declare_settings<RunSettings>(p);
  declare_settings<TimeSteppingSettings>(p);
  declare_common_parameters(p);
  info.declare(p);
  return p;
}

}  // namespace sphfsi
