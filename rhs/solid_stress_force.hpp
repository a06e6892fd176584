#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Solid momentum from the stress, METHOD.md Eq. 21 (pressure and deviatoric parts):
///   dv_i/dt += sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2) . gradW_ij,  sigma = -P I + S
/// (the symmetric form; the paper prints the indices swapped). Artificial viscosity and
/// artificial stress are their own terms. A fluid neighbour acts through the pair's pressures,
///   dv_i/dt -= sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) gradW_ij,
/// the fluid's own pair term (Eq. 19), so the two sides are equal and opposite. (Taking sigma_i
/// with its deviatoric part here, as METHOD §4 reads, leaves m_i m_j S_i/rho_i^2 gradW_ij
/// without a reaction and drove the elastic gate unstable; docs/validation.md.) Walls do not act
/// on the solid.
template <int D> struct SolidStressForce {
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) const {
    if (f.kind[j] == Kind::solid)
      flux.force.noalias() += (f.stress_over_rho2[i] + f.stress_over_rho2[j]) * g.gradW_ij;
    else if (f.kind[j] == Kind::fluid)
      flux.force.noalias() -= (f.p_over_rho2[i] + f.p_over_rho2[j]) * g.gradW_ij;
  }
};

}  // namespace sphfsi
