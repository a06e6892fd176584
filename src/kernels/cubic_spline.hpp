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
  Real support() const { return 2.0 * h; }

  Real value(Real r) const {
    const Real R = r * inv_h;
    if (R < 1.0) return sigma * (1.0 - 1.5 * R * R + 0.75 * R * R * R);
    if (R < 2.0) return 0.25 * sigma * (2.0 - R) * (2.0 - R) * (2.0 - R);
    return 0.0;
  }
  /// W and dW/dr together (one pass over the branches), for the pair loop.
  void evaluate(Real r, Real& W, Real& dW_dr) const {
    const Real R = r * inv_h;
    if (R < 1.0) {
      W = sigma * (1.0 - 1.5 * R * R + 0.75 * R * R * R);
      dW_dr = sigma * inv_h * (-3.0 * R + 2.25 * R * R);
    } else if (R < 2.0) {
      const Real q = 2.0 - R;
      W = 0.25 * sigma * q * q * q;
      dW_dr = -0.75 * sigma * inv_h * q * q;
    } else {
      W = dW_dr = 0.0;
    }
  }
  /// dW/dr [1/m^(D+1)].
  Real derivative(Real r) const {
    const Real R = r * inv_h;
    if (R < 1.0) return sigma * inv_h * (-3.0 * R + 2.25 * R * R);
    if (R < 2.0) return -0.75 * sigma * inv_h * (2.0 - R) * (2.0 - R);
    return 0.0;
  }
};

}  // namespace sphfsi
