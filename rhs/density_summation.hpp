#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Density by summation, METHOD.md Eq. 17:  rho_i = sum_j m_j W_ij  (self term included),
/// over all neighbours (walls too, so the density does not drop next to a wall).
/// Used by the predictor-corrector after each stage instead of integrating Eq. 18 for fluid.
/// A solid neighbour is treated with fluid properties (METHOD §4): it counts with the mass a
/// fluid particle of its volume would have, m_j rho0_fluid / rho0_solid.
template <int D> struct DensitySummation {
  Real unit_self_weight;   // W(0) at h = 1; W(0) = unit_self_weight / h^D
  Real solid_mass_factor;  // rho0_fluid / rho0_solid
  void interact(Index, Index j, const PairGeom<D>& g, const ParticleFields<D>& f,
                RateAccumulator<D>& acc) const {
    acc.drhodt += (f.kind[j] == Kind::solid ? solid_mass_factor : 1.0) * f.m[j] * g.W_ij;
  }
  void finish(Index i, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    Real self_weight = unit_self_weight;
    for (int d = 0; d < D; ++d) self_weight /= f.h[i];
    acc.drhodt += f.m[i] * self_weight;
  }
};

}  // namespace sphfsi
