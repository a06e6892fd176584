#pragma once
// Symmetric D x D tensors (deviatoric stress) packed in the state vector:
// 2D (xx, xy, yy), 3D (xx, xy, xz, yy, yz, zz).
#include "src/core/types.hpp"

namespace sphfsi {

template <int D> inline constexpr int sym_components = D * (D + 1) / 2;

template <int D> Mat<D> unpack_symmetric(const Real* s) {
  Mat<D> m;
  int k = 0;
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) m(a, b) = m(b, a) = s[k++];
  return m;
}

template <int D> void pack_symmetric(const Mat<D>& m, Real* s) {
  int k = 0;
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) s[k++] = m(a, b);
}

/// von Mises stress of a deviatoric stress S: sqrt(3/2 S:S). In 2D (plane strain) the
/// out-of-plane component S_zz = -(S_xx + S_yy) counts too.
template <int D> Real von_mises(const Mat<D>& S) {
  Real s2 = S.squaredNorm();
  if constexpr (D == 2) s2 += sq(S.trace());
  return std::sqrt(1.5 * s2);
}

}  // namespace sphfsi
