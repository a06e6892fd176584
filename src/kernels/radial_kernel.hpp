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
  /// W and dW/dr together (one pass over the branches), for the pair loop.
  void evaluate(Real r, Real& W, Real& dW_dr) const {
    Real w, dw;
    Kernel::shape(r * inv_h, w, dw);
    W = sigma * w;
    dW_dr = sigma * inv_h * dw;
  }
  /// The same for two distances at once, each lane rounded as evaluate() rounds it.
  void evaluate(const Array2& r, Array2& W, Array2& dW_dr) const {
    Array2 w, dw;
    Kernel::shape(Array2(r * inv_h), w, dw);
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
