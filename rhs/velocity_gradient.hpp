#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Velocity gradient of a solid particle, METHOD.md Eq. 23-27:
///   (grad v)_i = -sum_j (m_j / rho_j) (v_i - v_j) (x) gradW_ij,   (grad v)_ab = dv_a/dx_b
/// from which D = (grad v + grad v^T)/2 and W = (grad v - grad v^T)/2.
/// With the kernel correction (kernel_correction.hpp) finish() applies C_i, L_i = L_i C_i^T (the
/// same as correcting each pair's gradW), before the stress rate reads it, and corrects the
/// density rate the same way: Continuity has gathered -tr(L_i) over these neighbours (Eq. 18's
/// sum is exactly that) and multiplies by rho_i after this, so drho_i/dt = -rho_i tr(C-corrected L_i).
template <int D> struct VelocityGradient {
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, SolidPairFlux<D>& flux) const {
    flux.velocity_gradient.noalias() -= (f.v[i] - f.v[j]) * g.gradW_ij.transpose();
  }
  void finish(Index i, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    if (!f.kernel_correction) return;
    const Real uncorrected_divergence = acc.velocity_gradient.trace();
    acc.velocity_gradient = acc.velocity_gradient * f.kernel_correction[i].transpose();
    acc.drhodt += uncorrected_divergence - acc.velocity_gradient.trace();
  }
};

}  // namespace sphfsi
