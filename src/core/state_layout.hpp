#pragma once
// Where each field sits in the flat ODE state vector y.
//   y = [ r_0 .. r_{M-1} | v_0 .. v_{M-1} | rho_0 .. rho_{N-1} | S_s .. S_{M-1} ]
// M = number of moving particles (they come first in the ParticleSet), N = all particles:
// wall densities evolve by continuity too (METHOD §3), wall positions are fixed. Solid
// particles are the moving ones from `solid_begin` on; each has a deviatoric stress S, packed
// as its D(D+1)/2 independent components (sym_tensor.hpp).
#include <Eigen/Core>
#include <cstddef>

#include "src/core/sym_tensor.hpp"

namespace sphfsi {

template <int D> struct StateLayout {
  Index n_moving = 0;
  Index n_total = 0;
  Index solid_begin = 0;  // solid particles: [solid_begin, n_moving)

  Index n_solid() const { return n_moving - solid_begin; }
  std::size_t size() const { return stress_offset() + std::size_t(sym_components<D> * n_solid()); }
  std::size_t position_offset() const { return 0; }
  std::size_t velocity_offset() const { return std::size_t(D * n_moving); }
  std::size_t density_offset() const { return std::size_t(2 * D * n_moving); }
  std::size_t stress_offset() const { return density_offset() + std::size_t(n_total); }
  /// Packed deviatoric stress of solid particle i (a global index >= solid_begin).
  template <class Ptr> Ptr stress(Ptr y, Index i) const {
    return y + stress_offset() + std::size_t(sym_components<D> * (i - solid_begin));
  }

  static Eigen::Map<Vec<D>> vec(Real* base, Index i) { return Eigen::Map<Vec<D>>(base + D * i); }
  static Eigen::Map<const Vec<D>> vec(const Real* base, Index i) {
    return Eigen::Map<const Vec<D>>(base + D * i);
  }
  template <class Ptr> auto position(Ptr y, Index i) const { return vec(y + position_offset(), i); }
  template <class Ptr> auto velocity(Ptr y, Index i) const { return vec(y + velocity_offset(), i); }
  template <class Ptr> auto& density(Ptr y, Index i) const { return y[density_offset() + i]; }
};

}  // namespace sphfsi
