#pragma once
// Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012 normalisation), support 2h:
//   W = sigma (1 - R/2)^4 (2R + 1),  0 <= R < 2,  R = r/h
// An option to the cubic spline: no pairing instability at large neighbour counts.
#include <numbers>

#include "src/kernels/radial_kernel.hpp"

namespace sphfsi {

template <int D> struct WendlandC2 : RadialKernel<WendlandC2<D>> {
  static_assert(D == 2 || D == 3, "Wendland C2 is defined here for 2D and 3D");
  static constexpr const char* name = "wendland";
  using RadialKernel<WendlandC2<D>>::RadialKernel;

  static Real normalisation(Real h) {
    if constexpr (D == 2) return 7.0 / (4.0 * std::numbers::pi * h * h);
    if constexpr (D == 3) return 21.0 / (16.0 * std::numbers::pi * h * h * h);
  }
  /// The kernel's shape w(R) and dw/dR, without the normalisation; T is Real or Lanes<N>.
  template <class T> static void shape(const T& R, T& w, T& dw_dR) {
    // (1 - R/2)+ written (x + |x|) / 2 (exact): zero beyond the support 2h, without a branch.
    using std::abs;
    const T x = 1.0 - 0.5 * R;
    const T a = 0.5 * (x + abs(x));
    const T a3 = a * a * a;
    w = a3 * a * (2.0 * R + 1.0);
    dw_dR = -5.0 * R * a3;
  }
};

}  // namespace sphfsi
