#pragma once
// Cubic-spline kernel, METHOD.md Eq. 12 (Monaghan & Lattanzio 1985), support 2h.
//   W = sigma (1 - 1.5 R^2 + 0.75 R^3)   0 <= R < 1
//     = sigma/4 (2 - R)^3                1 <= R < 2,   R = r/h
#include <cmath>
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
  /// The kernel's shape w(R) and dw/dR, without the normalisation; T is Real or Lanes<N>.
  template <class T> static void shape(const T& R, T& w, T& dw_dR) {
    // Both pieces as one expression, 0.25 (2-R)+^3 - (1-R)+^3, without branches: in a flow that
    // has mixed, which piece a pair falls in is random and a branch mispredicts
    // (docs/performance.md, "The kernel and the artificial viscosity without branches").
    // max(x, 0) is written (x + |x|) / 2 (exact) because GCC turns std::max here back into a branch.
    using std::abs;
    const T a2 = 2.0 - R, a1 = 1.0 - R;
    const T q2 = 0.5 * (a2 + abs(a2)), q1 = 0.5 * (a1 + abs(a1));
    w = 0.25 * q2 * q2 * q2 - q1 * q1 * q1;
    dw_dR = -0.75 * q2 * q2 + 3.0 * q1 * q1;
  }
};

}  // namespace sphfsi
