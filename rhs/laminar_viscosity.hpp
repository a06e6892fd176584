#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Laminar (Morris-type) viscosity, METHOD.md Eq. 19 (second sum).
///   dv_i/dt += sum_j 4 m_j (mu_i + mu_j) (r_ij . gradW_ij) / ((rho_i + rho_j)^2 (|r_ij|^2 + eta^2)) v_ij
/// with eta = 0.1 h. Neighbours of another phase are treated with the fluid's mu (METHOD §4);
/// walls have v = 0, which makes them no-slip.
template <int D> struct LaminarViscosity {
  Real dynamic_viscosity;  // mu [Pa s]

  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) const {
    const Real mu_sum = 2.0 * dynamic_viscosity;
    flux.force += 4.0 * mu_sum * g.r_ij.dot(g.gradW_ij) * sq(g.inv_rho_sum) * g.inv_r2_eta2 * (f.v[i] - f.v[j]);
  }
};

}  // namespace sphfsi
