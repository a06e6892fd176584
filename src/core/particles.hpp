#pragma once
// Structure-of-arrays particle storage. The evolving state (positions, velocities, densities)
// lives in the integrator's flat vector (see state_layout.hpp); this set holds what does not
// evolve plus the initial state the scene builds.
#include <vector>

#include "src/core/types.hpp"

namespace sphfsi {

/// Particles are ordered moving first (fluid, later solid), then walls, so the moving ones form
/// one contiguous block of the state vector.
template <int D> struct ParticleSet {
  std::vector<Vec<D>> position;    // initial positions; walls keep theirs forever [m]
  std::vector<Vec<D>> velocity;    // initial velocities [m/s]
  std::vector<Real> density;       // initial densities [kg/m^3]
  std::vector<Real> mass;          // [kg] (per unit depth in 2D)
  std::vector<Kind> kind;
  std::vector<std::uint16_t> body; // index into Scene::bodies
  /// Dummy walls (METHOD §3): the particle whose pressure this one carries; itself for the
  /// layer on the wall and for fluid.
  std::vector<Index> pressure_source;
  /// Per-particle smoothing length h [m], for scenes of variable spacing; empty when every
  /// particle has the scene's h.
  std::vector<Real> smoothing_length;

  Index size() const { return static_cast<Index>(position.size()); }

  Index add(const Vec<D>& r, Real m, Real rho, Kind k, std::uint16_t b) {
    position.push_back(r);
    velocity.push_back(Vec<D>::Zero());
    density.push_back(rho);
    mass.push_back(m);
    kind.push_back(k);
    body.push_back(b);
    pressure_source.push_back(size() - 1);
    return size() - 1;
  }
};

}  // namespace sphfsi
