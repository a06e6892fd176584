#pragma once
// Cubic-spline kernel, METHOD.md Eq. 12 (Monaghan & Lattanzio 1985), support 2h.
//   W = sigma (1 - 1.5 R^2 + 0.75 R^3)   0 <= R < 1
//     = sigma/4 (2 - R)^3                1 <= R < 2,   R = r/h
#include <numbers>

#include "src/kernels/radial_kernel.hpp"

namespace sphfsi {

template <int D> struct CubicSpline : RadialKernel<CubicSpline<D>> {
  static constexpr const char* name = "cubic";
  using RadialKernel<CubicSpline<D>>::RadialKernel;

  static Real normalisation(Real h) {
    if constexpr (D == 1) return 2.0 / (3.0 * h);
    if constexpr (D == 2) return 10.0 / (7.0 * std::numbers::pi * h * h);
    if constexpr (D == 3) return 1.0 / (std::numbers::pi * h * h * h);
  }
  /// The kernel's shape w(R) and dw/dR, without the normalisation.
  static void shape(Real R, Real& w, Real& dw_dR) {
    if (R < 1.0) {
      w = 1.0 - 1.5 * R * R + 0.75 * R * R * R;
      dw_dR = -3.0 * R + 2.25 * R * R;
    } else if (R < 2.0) {
      const Real q = 2.0 - R;
      w = 0.25 * q * q * q;
      dw_dR = -0.75 * q * q;
    } else {
      w = dw_dR = 0.0;
    }
  }
};

}  // namespace sphfsi
