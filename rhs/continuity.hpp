#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Continuity equation, METHOD.md Eq. 18.
///   drho_i/dt = rho_i sum_j (m_j / rho_j) (v_i - v_j) . gradW_ij        [kg m^-3 s^-1]
template <int D> struct Continuity {
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) const {
    flux.divergence += (f.v[i] - f.v[j]).dot(g.gradW_ij);
  }
  void finish(Index i, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    acc.drhodt *= f.rho[i];
  }
};

}  // namespace sphfsi
