#pragma once
// Artificial stress against the tensile instability (Gray, Monaghan & Swift 2001), METHOD.md
// Eq. 29-36.
#include <Eigen/Eigenvalues>
#include <memory>
#include <vector>

#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// R_i for a particle with total stress sigma and density rho: in principal axes
/// R_kk = -e sigma_kk / rho^2 where sigma_kk > 0 (tension), else 0; rotated back.
template <int D> Mat<D> artificial_stress_tensor(const Mat<D>& sigma, Real rho, Real e) {
  const Real c = -e / (rho * rho);
  if constexpr (D == 2) {
    // Closed form, cheaper than an eigen solver per particle: eigenvalues m +- r; with one
    // in tension, R = c l1 P1 with the projector P1 = (sigma - l2 I) / (l1 - l2).
    const Real m = 0.5 * (sigma(0, 0) + sigma(1, 1));
    const Real r = std::sqrt(sq(0.5 * (sigma(0, 0) - sigma(1, 1))) + sq(sigma(0, 1)));
    const Real l1 = m + r, l2 = m - r;
    if (!(l1 > 0.0)) return Mat<D>::Zero();
    if (l2 > 0.0) return c * sigma;
    return (c * l1 / (2.0 * r)) * (sigma - l2 * Mat<D>::Identity());
  } else {
    Eigen::SelfAdjointEigenSolver<Mat<D>> eig;
    eig.computeDirect(sigma);
    Vec<D> r;
    for (int k = 0; k < D; ++k) r[k] = eig.eigenvalues()[k] > 0.0 ? c * eig.eigenvalues()[k] : 0.0;
    return eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
  }
}

/// The artificial stress force:  dv_i/dt += sum_j m_j (R_i + R_j) f_ij^n . gradW_ij,
/// f_ij = W(r_ij) / W(l0), l0 the initial particle spacing, n = 4. R_i of each particle of the
/// pass is computed once per evaluation, before the sweeps (initialize), and kept here.
template <int D> struct ArtificialStress {
  Real inv_W_l0;  // 1 / W(l0)
  Real exponent;  // n
  Real fraction;  // e of R_kk = -e sigma_kk / rho^2
  std::shared_ptr<std::vector<Mat<D>>> stored;  // R_i of every particle (zero outside the pass)
  const Mat<D>* R;

  ArtificialStress(Real inv_W_l0_, Real n, Real e, Index particles)
      : inv_W_l0(inv_W_l0_), exponent(n), fraction(e),
        stored(std::make_shared<std::vector<Mat<D>>>(std::size_t(particles), Mat<D>::Zero())), R(stored->data()) {}

  void initialize(Index i, const ParticleFields<D>& f) const {
    (*stored)[std::size_t(i)] = artificial_stress_tensor<D>(f.deviatoric[i] - f.p[i] * Mat<D>::Identity(), f.rho[i], fraction);
  }
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>&, PairFlux<D>& flux) const {
    const Real fij = g.W_ij * inv_W_l0;
    const Real fn = exponent == 4.0 ? sq(sq(fij)) : std::pow(fij, exponent);
    flux.force.noalias() += fn * (R[i] + R[j]) * g.gradW_ij;
  }
};

}  // namespace sphfsi
