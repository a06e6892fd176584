#pragma once
// Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012 normalisation), support 2h:
//   W = sigma (1 - R/2)^4 (2R + 1),  0 <= R < 2,  R = r/h
// An option to the cubic spline: no pairing instability at large neighbour counts.
#include <numbers>

#include "src/core/types.hpp"

namespace sphfsi {

template <int D> struct WendlandC2 {
  static_assert(D == 2 || D == 3, "Wendland C2 is defined here for 2D and 3D");
  static constexpr const char* name = "wendland";
  Real h, inv_h, sigma;

  explicit WendlandC2(Real smoothing_length)
      : h(smoothing_length), inv_h(1.0 / smoothing_length), sigma(normalisation(smoothing_length)) {}

  static Real normalisation(Real h) {
    if constexpr (D == 2) return 7.0 / (4.0 * std::numbers::pi * h * h);
    if constexpr (D == 3) return 21.0 / (16.0 * std::numbers::pi * h * h * h);
  }
  /// The kernel's shape w(R) and dw/dR, without the normalisation.
  static void shape(Real R, Real& w, Real& dw_dR) {
    if (R >= 2.0) {
      w = dw_dR = 0.0;
      return;
    }
    const Real a = 1.0 - 0.5 * R;
    const Real a3 = a * a * a;
    w = a3 * a * (2.0 * R + 1.0);
    dw_dR = -5.0 * R * a3;
  }
  Real support() const { return 2.0 * h; }

  void evaluate(Real r, Real& W, Real& dW_dr) const {
    Real w, dw;
    shape(r * inv_h, w, dw);
    W = sigma * w;
    dW_dr = sigma * inv_h * dw;
  }
  Real value(Real r) const {
    Real W, dW;
    evaluate(r, W, dW);
    return W;
  }
  Real derivative(Real r) const {
    Real W, dW;
    evaluate(r, W, dW);
    return dW;
  }
};

}  // namespace sphfsi
