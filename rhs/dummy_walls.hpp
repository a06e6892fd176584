#pragma once
// Dummy-particle walls (Koshizuka et al. 1998), METHOD.md §3: the layer on the wall evolves its
// density by continuity and takes its pressure from the EOS; the layers behind it carry the
// pressure of their particle on the wall (ParticleSet::pressure_source).
#include <algorithm>

#include "src/core/types.hpp"

namespace sphfsi {

struct DummyWalls {
  /// A wall pushes but never pulls: negative EOS pressures are clipped to zero, otherwise a wall
  /// that the water leaves (the dam-break's back wall) would hold it back. METHOD is silent.
  static Real wall_pressure(Real p_eos) { return std::max(p_eos, 0.0); }
};

}  // namespace sphfsi
