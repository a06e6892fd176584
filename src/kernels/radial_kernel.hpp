#pragma once
// What every radial kernel W(r) = sigma w(r/h) shares: the scaled value and derivative from
// the kernel's unnormalised shape w(R), dw/dR (Kernel::shape) and its normalisation sigma(h).
#include "src/core/types.hpp"

namespace sphfsi {

template <class Kernel> struct RadialKernel {
  Real h, inv_h, sigma;

  explicit RadialKernel(Real smoothing_length)
      : h(smoothing_length), inv_h(1.0 / smoothing_length), sigma(Kernel::normalisation(smoothing_length)) {}

  Real support() const { return 2.0 * h; }
  /// W and dW/dr together, for one distance (T = Real) or N side by side (T = Lanes<N>, the
  /// pair loop's lanes, each rounded as the scalar is).
  template <class T> void evaluate(const T& r, T& W, T& dW_dr) const {
    T w, dw;
    Kernel::shape(T(r * inv_h), w, dw);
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
