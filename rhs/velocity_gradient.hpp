#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Velocity gradient of a solid particle, METHOD.md Eq. 23-27:
///   (grad v)_i = -sum_j (m_j / rho_j) (v_i - v_j) (x) gradW_ij,   (grad v)_ab = dv_a/dx_b
/// from which D = (grad v + grad v^T)/2 and W = (grad v - grad v^T)/2.
template <int D> struct VelocityGradient {
  void interact(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f,
                RateAccumulator<D>& acc) const {
    acc.velocity_gradient.noalias() -= f.volume[j] * (f.v[i] - f.v[j]) * g.gradW_ij.transpose();
  }
};

}  // namespace sphfsi
