#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Uniform body force per unit mass (gravity), added once per particle.
template <int D> struct Gravity {
  Vec<D> g;  // [m/s^2]
  void finish(Index, const ParticleFields<D>&, RateAccumulator<D>& acc) const { acc.dvdt += g; }
};

}  // namespace sphfsi
