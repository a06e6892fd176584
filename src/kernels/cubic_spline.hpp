#pragma once
// Cubic-spline kernel, METHOD.md Eq. 12 (Monaghan & Lattanzio 1985), support 2h.
//   W = sigma (1 - 1.5 R^2 + 0.75 R^3)   0 <= R < 1
//     = sigma/4 (2 - R)^3                1 <= R < 2,   R = r/h
#include <numbers>

#include "src/core/types.hpp"

namespace sphfsi {

template <int D> struct CubicSpline {
  static constexpr const char* name = "cubic";
  Real h, inv_h, sigma;

  explicit CubicSpline(Real smoothing_length)
      : h(smoothing_length), inv_h(1.0 / smoothing_length), sigma(normalisation(smoothing_length)) {}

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
  Real support() const { return 2.0 * h; }

  /// W and dW/dr together (one pass over the branches), for the pair loop.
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
  /// dW/dr [1/m^(D+1)].
  Real derivative(Real r) const {
    Real W, dW;
    evaluate(r, W, dW);
    return dW;
  }
};

}  // namespace sphfsi
