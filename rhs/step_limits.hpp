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

  Real max_step(Real h, Real sound_speed, Real v_max, Real a_max, Real kinematic_viscosity) const {
    Real dt = cfl * h / (sound_speed + v_max);
    if (a_max > 0.0) dt = std::min(dt, force * std::sqrt(h / a_max));
    if (kinematic_viscosity > 0.0) dt = std::min(dt, viscous * h * h / kinematic_viscosity);
    return dt;
  }
};

}  // namespace sphfsi
