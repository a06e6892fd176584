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
  Real support() const { return 2.0 * h; }

  Real value(Real r) const {
    const Real R = r * inv_h;
    if (R >= 2.0) return 0.0;
    const Real a = 1.0 - 0.5 * R;
    return sigma * a * a * a * a * (2.0 * R + 1.0);
  }
  void evaluate(Real r, Real& W, Real& dW_dr) const {
    const Real R = r * inv_h;
    if (R >= 2.0) {
      W = dW_dr = 0.0;
      return;
    }
    const Real a = 1.0 - 0.5 * R;
    const Real a3 = a * a * a;
    W = sigma * a3 * a * (2.0 * R + 1.0);
    dW_dr = -5.0 * sigma * inv_h * R * a3;
  }
  Real derivative(Real r) const {
    const Real R = r * inv_h;
    if (R >= 2.0) return 0.0;
    const Real a = 1.0 - 0.5 * R;
    return -5.0 * sigma * inv_h * R * a * a * a;
  }
};

}  // namespace sphfsi
