#pragma once
// Verlet neighbour list with a skin. Built from a cell list with radius cutoff + skin; stays
// valid while no moving particle has moved more than skin/2 since the build, so it holds every
// pair within the cutoff for any trial state an integrator evaluates in between.
// Each particle's neighbours are sorted by index: the sums over a list are then the same
// whenever the list was rebuilt (pairs beyond the cutoff are skipped by the pair loop).
// Pairs of two fixed particles (wall-wall) are left out: nothing acts between them.
// With variable spacing a pair is listed within its own support h_i + h_j (+ skin), not the
// largest one, so the fine particles do not carry the coarse ones' neighbour counts.
#include <omp.h>

#include <algorithm>
#include <vector>

#include "src/core/parallel.hpp"
#include "src/neighbors/cell_list.hpp"

namespace sphfsi {

template <int D> class NeighborList {
 public:
  NeighborList(const Vec<D>& domain_min, const Vec<D>& domain_max, Real cutoff, Real skin)
      : cells_(domain_min, domain_max, cutoff + skin), cutoff_(cutoff), skin_(skin) {}

  /// Per-particle smoothing lengths: pairs are kept within h_i + h_j + skin (the cutoff given
  /// to the constructor must be at least twice the largest h). The vector must outlive the list.
  void use_pair_cutoffs(const std::vector<Real>& smoothing_length) { smoothing_length_ = &smoothing_length; }

  /// Rebuilds the list when needed; returns true if it did. Particles [0, n_moving) move; only
  /// those from moved_begin on have moved since the last update (a multi-rate integrator's
  /// sub-steps move the solid alone), so only they are checked.
  bool update(const std::vector<Vec<D>>& r, Index n_moving, Index moved_begin = 0) {
    if (!needs_rebuild(r, n_moving, moved_begin)) return false;
    build(r, n_moving);
    return true;
  }

  void build(const std::vector<Vec<D>>& r, Index n_moving) {
    const Index n = Index(r.size());
    cells_.bin(r);
    const Real rc2 = sq(cutoff_ + skin_);
    const Real* h = smoothing_length_ ? smoothing_length_->data() : nullptr;
    start_.assign(std::size_t(n) + 1, 0);
    lower_.resize(std::size_t(n));
    auto for_each_pair = [&](Index i, auto&& emit) {
      cells_.for_each_near(r[i], [&](Index j) {
        if (j == i || (i >= n_moving && j >= n_moving)) return;
        const Real d2 = (r[i] - r[j]).squaredNorm();
        if (h ? d2 < sq(h[i] + h[j] + skin_) : d2 < rc2) emit(j);
      });
    };
    // One distance test per candidate pair: each thread lists its particles into its own buffer,
    // then copies it into place. A static schedule gives each thread one contiguous block, so
    // its buffer is that block's lists in order and starts at start_[block_begin].
    thread_lists_.resize(std::size_t(omp_get_max_threads()));
#pragma omp parallel
    {
      // Moved out and back so each thread's vector header is its own (no false sharing).
      std::vector<Index> mine = std::move(thread_lists_[std::size_t(omp_get_thread_num())]);
      mine.clear();
      Index block_begin = -1;
#pragma omp for schedule(static)
      for (Index i = 0; i < n; ++i) {
        if (block_begin < 0) block_begin = i;
        const std::size_t first = mine.size();
        for_each_pair(i, [&](Index j) { mine.push_back(j); });
        std::sort(mine.begin() + std::ptrdiff_t(first), mine.end());
        start_[i + 1] = Index(mine.size() - first);
        lower_[i] = Index(std::lower_bound(mine.begin() + std::ptrdiff_t(first), mine.end(), i) - mine.begin()) - Index(first);
      }
#pragma omp single
      {
        for (Index i = 0; i < n; ++i) start_[i + 1] += start_[i];
        neighbors_.resize(std::size_t(start_[n]));
      }
      if (block_begin >= 0) std::copy(mine.begin(), mine.end(), neighbors_.begin() + start_[block_begin]);
      thread_lists_[std::size_t(omp_get_thread_num())] = std::move(mine);
    }
    built_at_.assign(r.begin(), r.begin() + n_moving);
    ++builds_;
  }

  const Index* begin(Index i) const { return neighbors_.data() + start_[i]; }
  const Index* end(Index i) const { return neighbors_.data() + start_[i + 1]; }
  /// The first neighbour of i with a higher index: [higher(i), end(i)) lists each pair once.
  const Index* higher(Index i) const { return begin(i) + lower_[i]; }
  Index count(Index i) const { return start_[i + 1] - start_[i]; }
  std::size_t total_pairs() const { return neighbors_.size(); }
  Real cutoff() const { return cutoff_; }
  Real skin() const { return skin_; }
  long builds() const { return builds_; }

 private:
  bool needs_rebuild(const std::vector<Vec<D>>& r, Index n_moving, Index moved_begin) const {
    if (builds_ == 0 || Index(built_at_.size()) != n_moving || start_.size() != r.size() + 1)
      return true;
    const Real limit2 = sq(0.5 * skin_);
    bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved) if (worth_a_team(std::size_t(2 * D * (n_moving - moved_begin))))
    for (Index i = moved_begin; i < n_moving; ++i)
      // A NaN displacement also forces a rebuild, whose domain check then reports it.
      if (!((r[i] - built_at_[i]).squaredNorm() <= limit2)) moved = true;
    return moved;
  }

  CellList<D> cells_;
  Real cutoff_, skin_;
  const std::vector<Real>* smoothing_length_ = nullptr;
  std::vector<Index> start_, neighbors_;
  std::vector<Index> lower_;  // per particle, how many of its neighbours have a lower index
  std::vector<std::vector<Index>> thread_lists_;  // build()'s per-thread scratch, kept for the next build
  std::vector<Vec<D>> built_at_;
  long builds_ = 0;
};

}  // namespace sphfsi
