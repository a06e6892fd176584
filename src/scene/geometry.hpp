#pragma once
// Lattice geometry for scenes: blocks of particles and dummy-particle walls with layers.
// Points lie on the lattice origin + k dx (k integer), so fluid and walls share one lattice;
// origin (dx/2, ...) puts them at cell centres, so blocks of different spacing tile a region.
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "src/core/particles.hpp"

namespace sphfsi {

/// The most particles one block may hold: beyond it a spacing is a typo, not a run (and the
/// 32-bit particle index would overflow). Adjustable (the fuzz harness keeps scenes small).
inline double& max_block_particles() {
  static double limit = 1e8;
  return limit;
}

/// InputError when a block of `points` particles at spacing dx is more than sphfsi takes.
inline void check_block_size(double points, Real dx) {
  if (points <= max_block_particles()) return;
  char msg[160];
  std::snprintf(msg, sizeof msg, "particle spacing %g m gives %.3g particles in one block, more than sphfsi takes (%.3g)",
                dx, points, max_block_particles());
  throw InputError(msg);
}

/// Integer lattice coordinates of the points of [lo, hi] (inclusive, with round-off slack).
template <int D> struct LatticeRange {
  std::array<long, D> first, last;
  LatticeRange(const Vec<D>& origin, const Vec<D>& lo, const Vec<D>& hi, Real dx) {
    double points = 1.0;
    for (int d = 0; d < D; ++d) points *= std::max(0.0, (hi[d] - lo[d]) / dx + 1.0);
    check_block_size(points, dx);
    for (int d = 0; d < D; ++d) {
      first[d] = long(std::ceil((lo[d] - origin[d]) / dx - 1e-6));
      last[d] = long(std::floor((hi[d] - origin[d]) / dx + 1e-6));
    }
  }
  template <class Visit> void for_each(Visit&& visit) const {
    std::array<long, D> k = first;
    if (empty()) return;
    while (true) {
      visit(k);
      int d = 0;
      while (d < D && ++k[d] > last[d]) k[d] = first[d], ++d;
      if (d == D) break;
    }
  }
  bool empty() const {
    for (int d = 0; d < D; ++d)
      if (last[d] < first[d]) return true;
    return false;
  }
};

template <int D> Vec<D> lattice_point(const Vec<D>& origin, const std::array<long, D>& k, Real dx) {
  Vec<D> x = origin;
  for (int d = 0; d < D; ++d) x[d] += Real(k[d]) * dx;
  return x;
}

/// Adds one particle per lattice point in the box [lo, hi]; returns how many.
template <int D>
Index add_block(ParticleSet<D>& P, const Vec<D>& lo, const Vec<D>& hi, Real dx, Real mass,
                const std::function<Real(const Vec<D>&)>& density, Kind kind, std::uint16_t body,
                const Vec<D>& origin = Vec<D>::Zero()) {
  Index added = 0;
  LatticeRange<D>(origin, lo, hi, dx).for_each([&](const std::array<long, D>& k) {
    const Vec<D> x = lattice_point<D>(origin, k, dx);
    P.add(x, mass, density(x), kind, body);
    ++added;
  });
  return added;
}

/// Dummy-particle walls around the open-topped box [lo, hi] (METHOD §3): a layer on each wall
/// and `layers - 1` more outside it, up to the height hi[up]. Outer particles carry the pressure
/// of the wall-layer particle nearest to them.
template <int D>
Index add_box_walls(ParticleSet<D>& P, const Vec<D>& lo, const Vec<D>& hi, Real dx, int layers, Real mass,
                    const std::function<Real(const Vec<D>&)>& density, std::uint16_t body,
                    const Vec<D>& origin = Vec<D>::Zero()) {
  const LatticeRange<D> inner(origin, lo, hi, dx);
  LatticeRange<D> outer = inner;
  for (int d = 0; d < D; ++d) {
    outer.first[d] -= layers - 1;
    if (d != up_axis<D>) outer.last[d] += layers - 1;
  }
  std::map<std::array<long, D>, Index> on_wall;
  std::vector<std::pair<Index, std::array<long, D>>> behind;
  outer.for_each([&](const std::array<long, D>& k) {
    bool interior = true;
    std::array<long, D> nearest = k;
    for (int d = 0; d < D; ++d) {
      const bool open_top = d == up_axis<D>;
      if (k[d] <= inner.first[d] || (!open_top && k[d] >= inner.last[d])) interior = false;
      nearest[d] = std::clamp(k[d], inner.first[d], inner.last[d]);
    }
    if (interior) return;
    const Vec<D> x = lattice_point<D>(origin, k, dx);
    const Index i = P.add(x, mass, density(x), Kind::wall, body);
    if (nearest == k) on_wall[k] = i;
    else behind.emplace_back(i, nearest);
  });
  for (const auto& [i, k] : behind) P.pressure_source[i] = on_wall.at(k);
  return Index(on_wall.size() + behind.size());
}
template <int D>
Index add_box_walls(ParticleSet<D>& P, const Vec<D>& lo, const Vec<D>& hi, Real dx, int layers, Real mass,
                    Real density, std::uint16_t body, const Vec<D>& origin = Vec<D>::Zero()) {
  return add_box_walls<D>(P, lo, hi, dx, layers, mass, [density](const Vec<D>&) { return density; }, body, origin);
}

}  // namespace sphfsi
