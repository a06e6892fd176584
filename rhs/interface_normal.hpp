#pragma once
// Normals of the solid's interface particles, pointing into the fluid (METHOD.md §4).
#include <vector>

#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Eq. 39-40 for interface particles ordered along the interface (2D), walked with the solid on
/// the right:  t_a = (r_{a+1} - r_{a-1}) / |r_{a+1} - r_{a-1}|,  n_a = (-t_ay, t_ax).
/// The two ends of a chain use the one-sided difference.
inline void ordered_normals(const std::vector<std::vector<Index>>& chains, const Vec<2>* r, Vec<2>* normal) {
  for (const auto& chain : chains) {
    const std::size_t n = chain.size();
    for (std::size_t k = 0; k < n && n > 1; ++k) {
      const Vec<2> t = (r[chain[k + 1 < n ? k + 1 : k]] - r[chain[k > 0 ? k - 1 : k]]).normalized();
      normal[chain[k]] = Vec<2>(-t[1], t[0]);
    }
  }
}

/// A normal for any solid shape: minus the gradient of the solid's colour function
/// c(x) = sum_j V_j W(x - x_j) over solid neighbours, normalised. It points out of the solid and
/// equals Eq. 39-40 on a straight interface of a regular lattice (the lateral terms cancel).
/// Stored for the interface particles only (normal = 0 marks the others).
template <int D> struct ColourGradient {
  void interact(Index, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    if (f.kind[j] == Kind::solid) acc.colour_gradient += f.volume[j] * g.gradW_ij;
  }
};
template <int D> struct StoreColourNormal {
  const std::vector<char>* on_interface;  // per particle
  Vec<D>* normal;
  void operator()(Index i, const ParticleFields<D>&, const RateAccumulator<D>& acc) const {
    const Real norm = acc.colour_gradient.norm();
    normal[i] = (*on_interface)[i] && norm > 0.0 ? Vec<D>(-acc.colour_gradient / norm) : Vec<D>::Zero();
  }
};

}  // namespace sphfsi
