#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Monaghan artificial viscosity, METHOD.md Eq. 22.
///   Pi_ij = -alpha c mu_ij / rho_bar_ij  when v_ij . r_ij < 0, else 0,
///   mu_ij = h (v_ij . r_ij) / (|r_ij|^2 + 0.01 h^2),   dv_i/dt -= sum_j m_j Pi_ij gradW_ij.
/// c is the sound speed of the phase being solved (the pair mean within one phase).
template <int D> struct ArtificialViscosity {
  Real alpha;
  Real sound_speed;        // [m/s]

  void interact(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f,
                RateAccumulator<D>& acc) const {
    const Real vr = (f.v[i] - f.v[j]).dot(g.r_ij);
    if (vr >= 0.0) return;
    const Real mu_ij = g.h_ij * vr * g.inv_r2_eta2;  // 0.01 h^2 = eta^2
    const Real Pi_ij = -2.0 * alpha * sound_speed * mu_ij * g.inv_rho_sum;
    acc.dvdt -= f.m[j] * Pi_ij * g.gradW_ij;
  }
};

}  // namespace sphfsi
