#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// XSPH velocity for the position update, METHOD.md Eq. 41.
///   v_hat_i = v_i - eps sum_j (m_j / rho_bar_ij) (v_i - v_j) W_ij
/// Summed over neighbours of the same phase only (METHOD is silent; walls would drag the
/// particles next to them, which the no-slip viscosity already does).
template <int D> struct Xsph {
  Real epsilon;
  Kind phase;

  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) const {
    if (f.kind[j] != phase) return;  // i is of the phase: the pass is over its particles
    flux.smoothing -= 2.0 * epsilon * g.inv_rho_sum * g.W_ij * (f.v[i] - f.v[j]);
  }
};

}  // namespace sphfsi
