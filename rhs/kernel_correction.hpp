#pragma once
// First-order kernel-gradient correction of the solid (Randles & Libersky 1996; Bonet & Lok 1999;
// SPHinXsys corrects its solids the same way). Not part of the paper's method: an option
// (`kernel_correction`), off by default.
//
// Why: where the support is cut (the plate's faces), sum_j V_j (x_j - x_i) (x) gradW_ij falls
// below the identity, so the velocity gradient of Eq. 23 sees only part of the strain of the
// outer fibres, which carry the bending; the uncorrected plate is softer than the continuum
// (docs/validation.md). With the corrected gradient C_i gradW_ij, C_i = M_i^-T,
//   M_i = sum_j V_j (x_j - x_i) (x) gradW_ij      (the velocity gradient of Eq. 23 for v = x),
// a linear velocity field has its exact gradient at every particle.
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// M_i over the solid neighbours (the pass's range).
template <int D> struct KernelMoment {
  void interact(Index, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    acc.kernel_moment.noalias() -= f.volume[j] * g.r_ij * g.gradW_ij.transpose();
  }
};
/// C_i = M_i^-T; the identity where M_i is too close to singular to invert (a particle with
/// neighbours on one line only), i.e. no correction there.
template <int D> Mat<D> kernel_correction_of(const Mat<D>& moment) {
  return moment.determinant() > 1e-3 ? Mat<D>(moment.transpose().inverse()) : Mat<D>::Identity();
}
/// Stores C_i, and sigma_i C_i / rho_i^2 in place of sigma_i / rho_i^2, so SolidStressForce sums
/// m_j (sigma_i C_i / rho_i^2 + sigma_j C_j / rho_j^2) gradW_ij: the corrected gradient, still
/// equal and opposite for each pair. (M_i reads no stress, so i's may change while others sum.)
template <int D> struct StoreKernelCorrection {
  Mat<D>* correction;
  Mat<D>* stress_over_rho2;
  void operator()(Index i, const ParticleFields<D>&, const RateAccumulator<D>& acc) const {
    correction[i] = kernel_correction_of<D>(acc.kernel_moment);
    stress_over_rho2[i] = stress_over_rho2[i] * correction[i];
  }
};

}  // namespace sphfsi
