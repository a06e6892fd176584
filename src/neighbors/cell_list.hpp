#pragma once
// Uniform grid of cells over the scene's domain; particles binned by a stable counting sort so
// every query visits particles in a fixed order (results do not depend on the thread count).
#include <cmath>
#include <sstream>
#include <vector>

#include "src/core/types.hpp"

namespace sphfsi {

template <int D> class CellList {
 public:
  CellList(const Vec<D>& domain_min, const Vec<D>& domain_max, Real cell_size)
      : lo_(domain_min), inv_cell_(1.0 / cell_size) {
    n_cells_ = 1;
    for (int d = 0; d < D; ++d) {
      dims_[d] = std::max<Index>(1, Index(std::ceil((domain_max[d] - domain_min[d]) * inv_cell_)));
      n_cells_ *= dims_[d];
    }
    hi_ = domain_max;
  }

  /// Bins positions r[0..n). Throws DivergenceError if a particle is outside the domain
  /// (NaN included: comparisons with NaN are false).
  void bin(const std::vector<Vec<D>>& r) {
    const Index n = Index(r.size());
    cell_of_.resize(n);
    Index bad = -1;
#pragma omp parallel for schedule(static) reduction(max : bad)
    for (Index i = 0; i < n; ++i) {
      Index c = 0;
      bool inside = true;
      for (int d = D - 1; d >= 0; --d) {
        const Real x = r[i][d];
        if (!(x >= lo_[d] && x <= hi_[d])) inside = false;
        Index k = inside ? std::min<Index>(Index((x - lo_[d]) * inv_cell_), dims_[d] - 1) : 0;
        c = c * dims_[d] + k;
      }
      cell_of_[i] = c;
      if (!inside) bad = std::max(bad, i);
    }
    if (bad >= 0) {
      std::ostringstream msg;
      msg << "particle " << bad << " left the domain (at " << r[bad].transpose() << ")";
      throw DivergenceError(msg.str());
    }
    cell_start_.assign(std::size_t(n_cells_) + 1, 0);
    for (Index i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (Index c = 0; c < n_cells_; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (Index i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
  }

  /// Calls visit(j) for every particle j in the 3^D cells around the cell of point x.
  template <class Visit> void for_each_near(const Vec<D>& x, Visit&& visit) const {
    Index k[D];
    for (int d = 0; d < D; ++d)
      k[d] = std::clamp<Index>(Index((x[d] - lo_[d]) * inv_cell_), 0, dims_[d] - 1);
    visit_block(k, 0, 0, visit);
  }

 private:
  template <class Visit> void visit_block(const Index* k, int d, Index c, Visit& visit) const {
    // Dimensions are walked from the slowest (last) to the fastest, matching bin().
    const int axis = D - 1 - d;
    for (Index o = -1; o <= 1; ++o) {
      const Index kk = k[axis] + o;
      if (kk < 0 || kk >= dims_[axis]) continue;
      const Index cc = c * dims_[axis] + kk;
      if (d + 1 < D) {
        visit_block(k, d + 1, cc, visit);
      } else {
        for (Index s = cell_start_[cc]; s < cell_start_[cc + 1]; ++s) visit(sorted_[s]);
      }
    }
  }

  Vec<D> lo_, hi_;
  Real inv_cell_;
  Index dims_[D];
  Index n_cells_;
  std::vector<Index> cell_of_, cell_start_, sorted_;
};

}  // namespace sphfsi
