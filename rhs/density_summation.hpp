#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Density by summation, METHOD.md Eq. 17:  rho_i = sum_j m_j W_ij  (self term included),
/// over all neighbours (walls too, so the density does not drop next to a wall).
/// Used by the predictor-corrector after each stage instead of integrating Eq. 18 for fluid.
template <int D> struct DensitySummation {
  Real self_weight;  // W(0) [1/m^D]
  void interact(Index, Index j, const PairGeom<D>& g, const ParticleFields<D>& f,
                RateAccumulator<D>& acc) const {
    acc.drhodt += f.m[j] * g.W_ij;
  }
  void finish(Index i, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    acc.drhodt += f.m[i] * self_weight;
  }
};

}  // namespace sphfsi
