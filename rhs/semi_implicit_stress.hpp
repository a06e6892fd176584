#pragma once
// The predictor-corrector's stress update, METHOD.md Eq. 28, semi-implicit in the rotation:
//   (S_new - S_old) / dt = E + S_new W^T + W S_new,   E = 2 G (D - tr(D)/3 I)
// A linear system in the D(D+1)/2 components of S_new, solved per particle.
#include <Eigen/LU>

#include "src/core/sym_tensor.hpp"

namespace sphfsi {

template <int D> Mat<D> semi_implicit_stress(const Mat<D>& S_old, const Mat<D>& E, const Mat<D>& W, Real dt) {
  constexpr int n = sym_components<D>;
  using Matrix = Eigen::Matrix<Real, n, n>;
  using Vector = Eigen::Matrix<Real, n, 1>;
  // Column k of the operator S -> S W^T + W S, applied to the k-th basis tensor.
  Matrix A = Matrix::Identity();
  for (int k = 0; k < n; ++k) {
    Vector e = Vector::Zero();
    e[k] = 1.0;
    const Mat<D> B = unpack_symmetric<D>(e.data());
    Vector column;
    pack_symmetric<D>(B * W.transpose() + W * B, column.data());
    A.col(k) -= dt * column;
  }
  Vector rhs;
  pack_symmetric<D>(S_old + dt * E, rhs.data());
  // A is I - dt (rotation operator), far from singular for any stable step. Eigen inverts fixed
  // sizes up to 4x4 in closed form (cofactors): a general LU here took 15 % of the plate's time.
  const Vector s = A.inverse() * rhs;
  return unpack_symmetric<D>(s.data());
}

}  // namespace sphfsi
