#pragma once
#include "src/core/types.hpp"

namespace sphfsi {

/// Free-surface rule, METHOD.md §3: a fluid particle whose density has fallen below
/// threshold * rho0 lies on the free surface and gets P = 0.
struct FreeSurface {
  Real threshold_density;  // threshold * rho0 [kg/m^3]
  Real pressure(Real rho, Real p_eos) const { return rho < threshold_density ? 0.0 : p_eos; }
};

}  // namespace sphfsi
