#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Pressure force, METHOD.md Eq. 19 (first sum).
///   dv_i/dt -= sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) gradW_ij                 [m s^-2]
template <int D> struct PressureForce {
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) const {
    flux.force -= (f.p_over_rho2[i] + f.p_over_rho2[j]) * g.gradW_ij;
  }
};

}  // namespace sphfsi
