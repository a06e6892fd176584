#pragma once
#include "src/core/types.hpp"

namespace sphfsi {

/// Linear equation of state, METHOD.md Eq. 20:  P = c0^2 (rho - rho0)   [Pa]
/// Fluid: c0^2 = beta / rho0; solid: c0^2 = K / rho0.
struct EquationOfState {
  Real rest_density;  // rho0 [kg/m^3]
  Real sound_speed;   // c0 [m/s]
  Real pressure(Real rho) const { return sq(sound_speed) * (rho - rest_density); }
};

}  // namespace sphfsi
