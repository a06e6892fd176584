#pragma once
// The one owner of a run's time-step policy: which integrator, its step, its sub-steps, whether
// it takes the barrier force implicitly, and which combinations are refused. Cases state physics
// only (the barrier's dt_b included); integrators know nothing of physics.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "integrators/arkode_mri.hpp"
#include "integrators/integrator.hpp"
#include "integrators/symplectic.hpp"
#include "app/run_settings.hpp"
#include "cases/common.hpp"
#include "rhs/barrier_force.hpp"
#include "src/scene/scene.hpp"

namespace sphfsi {

namespace detail {
inline bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }
inline std::string seconds(double s) {
  std::ostringstream out;
  out.precision(3);
  out << s << " s";
  return out.str();
}
}  // namespace detail

/// The run's integrator settings from its parameters and its scene. With barrier_dt = stable
/// (the explicit schemes' rule), the scene's dt_b is set here from the step: the first step
/// times the barrier's one-step gain, so that one explicit step cannot reverse an approaching
/// pair. Throws InputError (exit 2) for a combination that cannot run stably.
template <int D> IntegratorSettings resolve_time_stepping(const Parameters& p, Scene<D>& scene) {
  const auto stepping = read_settings<TimeSteppingSettings>(p);
  IntegratorSettings settings;
  settings.spec = stepping.integrator;
  settings.fixed_step = stepping.dt.value_or(0.0);
  settings.rtol = stepping.rtol;
  settings.atol = stepping.atol;
  settings.verlet_steps = stepping.verlet_steps;
  settings.advection_cfl = stepping.advection_cfl;
  const bool pc = settings.spec == "pc", mri = detail::starts_with(settings.spec, "mri:");
  // The SPH codes' schemes (symplectic.hpp) take the barrier as pc does.
  const bool sph_scheme = SymplecticScheme::kind_named(settings.spec).has_value();
  // ARKStep's pairs and MRIStep's ImEx couplings take the implicit part implicitly, always.
  const bool imex = detail::starts_with(settings.spec, "ark:") || (mri && ArkodeMri::is_imex(settings.spec.substr(4)));
  const bool fluid_and_solid = scene.has_fluid() && scene.has_solid();
  // substeps = 0: as many as the solid's limit needs for the pc, which for a single-rate scheme
  // is one. kdk2 and dual sub-cycle the solid only when asked for a number of sub-steps: at the
  // paper's set-up their multi-rate form was no faster and less accurate (docs/integrators.md).
  const long substeps = stepping.substeps;
  const bool sph_sub_cycles = (settings.spec == "kdk2" || settings.spec == "dual") && substeps > 1;
  const bool multirate = (fluid_and_solid && ((pc && substeps != 1) || sph_sub_cycles)) || mri;
  if (mri && !fluid_and_solid) throw InputError("the mri integrators need a scene with fluid and solid");
  if (substeps > 1 && !multirate)
    throw InputError("substeps = " + std::to_string(substeps) +
                     " (multi-rate) needs the pc, kdk2, dual or an mri integrator and a scene with fluid and solid");
  settings.substeps = multirate ? int(substeps) : 1;
  if (settings.spec == "dual" && !scene.has_fluid())
    throw InputError("integrator dual needs a scene with fluid: its advection step follows the flow");

  make_integrator(settings);  // an unknown name or a setting it cannot take: its own message first
  if (scene.has(Term::barrier_force)) {
    SolidOptions& o = scene.solid_options;
    // The first step: the fixed one, or the CFL step at rest of the waves it is limited by
    // (the fluid's when the gate is sub-cycled).
    const Real c = multirate && !mri ? scene.fluid.sound_speed : std::max(scene.fluid.sound_speed, scene.solid.wave_speed());
    const auto sph = read_settings<SphSettings>(p);
    const Real step = settings.fixed_step > 0.0 ? settings.fixed_step : sph.cfl * sph.h_factor * scene.spacing / c;
    const Real gain = std::max(1.0, barrier_gain(scene));
    if (o.barrier_dt_from_run) o.barrier_dt = step * gain;
    // The pc takes the barrier implicitly at the scene's dt_b; at the stable rule's dt_b the
    // explicit form is stable and is kept, so earlier runs reproduce.
    settings.implicit = (pc || sph_scheme) && !o.barrier_dt_from_run;
    // The explicit barrier acts on the pairs' distances, which dual holds over an advection step.
    if (settings.spec == "dual" && !settings.implicit)
      throw InputError("integrator dual takes the barrier force implicitly: barrier_dt = stable (the explicit barrier) is refused");
    // An explicit step above dt_b / gain reverses approaching pairs and grows (docs/validation.md).
    const bool fixed_explicit = !settings.implicit && !imex && (settings.fixed_step > 0.0 || mri);
    if (fixed_explicit && step * gain > o.barrier_dt * (1.0 + 1e-9))
      throw InputError("integrator " + settings.spec + " takes the barrier force explicitly, and its step " +
                       detail::seconds(step) + " is above the barrier's limit dt_b / gain = " +
                       detail::seconds(o.barrier_dt / gain) + " (barrier_dt = " + detail::seconds(o.barrier_dt) +
                       "): use integrator=pc, ark:ark324 or mri:ARKODE_IMEX_MRI_GARK3b (the barrier implicit), a smaller dt, or barrier_dt=stable");
  }
  return settings;
}

}  // namespace sphfsi
