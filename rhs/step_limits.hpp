#pragma once
// Explicit step limits of weakly compressible SPH, METHOD.md §5a.
#include <algorithm>
#include <cmath>
#include <limits>

#include "src/core/types.hpp"

namespace sphfsi {

struct StepLimits {
  Real cfl = 0.2;      // C_cfl: dt <= C_cfl h / (c0 + |v|max)
  Real force = 0.25;   // C_f:   dt <= C_f sqrt(h / |a|max)
  Real viscous = 0.125;// C_nu:  dt <= C_nu h^2 / nu

  /// Which limit sets the step.
  enum class Bound { sound_speed, force, viscous };

  Real max_step(Real h, Real sound_speed, Real v_max, Real a_max, Real kinematic_viscosity, Bound* bound = nullptr) const {
    Real dt = cfl * h / (sound_speed + v_max);
    Bound b = Bound::sound_speed;
    if (a_max > 0.0 && force * std::sqrt(h / a_max) < dt) dt = force * std::sqrt(h / a_max), b = Bound::force;
    if (kinematic_viscosity > 0.0 && viscous * h * h / kinematic_viscosity < dt)
      dt = viscous * h * h / kinematic_viscosity, b = Bound::viscous;
    if (bound) *bound = b;
    return dt;
  }

  /// The step over which particles move by h at most (CFL number 1): h over the largest of the
  /// fastest particle's speed, a reference speed of the flow (for a flow that starts at rest)
  /// and the viscous speed nu / h (Zhang, Rezavand & Hu 2020's advection criterion).
  static Real advection_step(Real h, Real v_max, Real v_ref, Real kinematic_viscosity) {
    return h / std::max({v_max, v_ref, kinematic_viscosity / h});
  }
};

}  // namespace sphfsi
