#pragma once
// Each pair of a range's particles evaluated once, its rates added onto both particles (the
// pair forces are equal and opposite, the continuity sum is symmetric): half the pair work of
// the gather loop (pair_loop.hpp), which evaluates every pair twice, once from each side.
//
// Deterministic and independent of the thread count: a pair is evaluated by its particle of
// lower index (the list's higher neighbours of each particle). The particles are sorted into
// slabs along one axis at least as wide as the longest listed pair, so a pair joins particles of
// one slab or of two neighbouring ones, and the particles of slab k add onto slabs k - 1, k and
// k + 1 only. Slabs three apart then run in parallel without two threads writing one particle, in
// three rounds (k mod 3 = 0, 1, 2); each slab's particles go in index order. Every particle's
// sums are so taken in an order fixed by the state alone (the slabs come from the current
// positions, not from those at the neighbour list's build), and a resumed run repeats them.
// Owning pairs by slab instead needed a filter of each list, which cost as much as the
// evaluations it saved (docs/performance.md, "Symmetric sweeps").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "rhs/pair_loop.hpp"

namespace sphfsi {

/// Particles [begin, end) sorted by slab: slab k spans x0 + [k w, (k + 1) w) along the axis in
/// which the range extends furthest (more slabs share the threads' work more evenly), x0 the
/// range's lowest coordinate on it; index order within a slab (a counting sort). Large ranges are
/// sorted by a team: each thread counts and places a contiguous block of particles, the blocks'
/// places in each slab in block order, so the order is the serial sort's for any thread count
/// (docs/performance.md, "Symmetric sweeps").
template <int D> class Slabs {
 public:
  void sort(const Vec<D>* r, Index begin, Index end, Real width) {
    begin_ = begin;
    const Index n = end - begin;
    slab_.resize(std::size_t(n));
    slot_.resize(std::size_t(n));
    members_.resize(std::size_t(n));
    // Three passes over the D coordinates (bounds, slab, place): a team from a third of the
    // usual count of values (docs/performance.md, "Fewer parallel regions").
    const int team = worth_a_team(3 * std::size_t(D) * std::size_t(n)) ? omp_get_max_threads() : 1;
    lo_.resize(std::size_t(team));
    hi_.resize(std::size_t(team));
    last_slab_.resize(std::size_t(team));
    bool diverged = false;
#pragma omp parallel num_threads(team)
    {
      const int threads = omp_get_num_threads(), t = omp_get_thread_num();
      const Index first = begin + Index(std::int64_t(n) * t / threads), last = begin + Index(std::int64_t(n) * (t + 1) / threads);
      // Each thread's bounds written once: neighbouring threads' share a cache line.
      Vec<D> block_lo = Vec<D>::Constant(std::numeric_limits<Real>::infinity()), block_hi = -block_lo;
      for (Index i = first; i < last; ++i) block_lo = block_lo.cwiseMin(r[i]), block_hi = block_hi.cwiseMax(r[i]);
      lo_[t] = block_lo, hi_[t] = block_hi;
#pragma omp barrier
      Vec<D> lo = lo_[0], hi = hi_[0];
      for (int u = 1; u < threads; ++u) lo = lo.cwiseMin(lo_[u]), hi = hi.cwiseMax(hi_[u]);
      int axis = 0;
      for (int d = 1; d < D; ++d)
        if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
      const Real x0 = lo[axis];
      bool finite = true;
      Index block_last_slab = -1;
      for (Index i = first; i < last; ++i) {
        const Real s = std::floor((r[i][axis] - x0) / width);
        // A NaN or runaway position: the run has diverged (and would overflow the slab index).
        if (!(s < 1e8 && r[i].allFinite())) {
          finite = false;
          break;
        }
        slab_[std::size_t(i - begin)] = Index(s);
        block_last_slab = std::max(block_last_slab, Index(s));
      }
      last_slab_[t] = block_last_slab;
      if (!finite) {
#pragma omp atomic write
        diverged = true;
      }
#pragma omp barrier
      bool stop;
#pragma omp atomic read
      stop = diverged;
      if (!stop) {
#pragma omp single
        {
          const Index count = *std::max_element(last_slab_.begin(), last_slab_.end()) + 1;
          block_start_.assign(std::size_t(threads) * std::size_t(count), 0);
          start_.assign(std::size_t(count) + 1, 0);
        }
        const Index count = this->count();
        Index* mine = block_start_.data() + std::size_t(t) * std::size_t(count);
        for (Index i = first; i < last; ++i) ++mine[slab(i)];
#pragma omp barrier
#pragma omp single
        {
          // Where each block's particles of each slab go: slab by slab, blocks in order.
          Index at = 0;
          for (Index k = 0; k < count; ++k) {
            start_[std::size_t(k)] = at;
            for (int u = 0; u < threads; ++u) {
              Index& place = block_start_[std::size_t(u) * std::size_t(count) + std::size_t(k)];
              const Index here = place;
              place = at;
              at += here;
            }
          }
          start_[std::size_t(count)] = at;
        }
        for (Index i = first; i < last; ++i) {
          const Index at = mine[slab(i)]++;
          members_[std::size_t(at)] = i;
          slot_[std::size_t(i - begin)] = at;
        }
      }
    }
    if (diverged) throw DivergenceError("non-finite or runaway particle position");
  }

  Index count() const { return Index(start_.size()) - 1; }
  Index slab(Index i) const { return slab_[std::size_t(i - begin_)]; }
  /// Where particle i comes in slab order.
  Index slot(Index i) const { return slot_[std::size_t(i - begin_)]; }
  const Index* begin(Index k) const { return members_.data() + start_[std::size_t(k)]; }
  const Index* end(Index k) const { return members_.data() + start_[std::size_t(k) + 1]; }
  Index size(Index k) const { return start_[std::size_t(k) + 1] - start_[std::size_t(k)]; }

 private:
  Index begin_ = 0;
  std::vector<Index> slab_, slot_, start_, members_;
  // Per thread of the sort: its block's bounds and last slab; per thread and slab, its block's
  // count, then where its block's particles of the slab go.
  std::vector<Vec<D>> lo_, hi_;
  std::vector<Index> last_slab_, block_start_;
};

/// The pairs i evaluates in a symmetric sweep of particles up to `end`: its neighbours of higher
/// index (so at least the sweep's first) below end.
template <int D> std::pair<const Index*, const Index*> evaluated_by(Index i, Index end, const NeighborList<D>& neighbors) {
  const Index* first = neighbors.higher(i);
  return {first, tail_from(first, neighbors.end(i), end)};
}

/// The sums of the terms over every pair of particles [begin, end) inside the support, each
/// pair once, onto sums[slabs.slot(i)] for both of its particles (set to zero first). Stored in
/// slab order, so two threads' slabs hold their sums in separate cache lines: in particle order
/// the particles of neighbouring slabs share lines (a lattice stored row by row), and two
/// threads writing them were slower than one (docs/performance.md, "Symmetric sweeps"). The terms'
/// pair rates must have the form of PairFlux, unless a term says it does not act between
/// particles of one kind. Particles from held_from on evaluate no pairs: a pair of two of them
/// is skipped, one with a particle below held_from is evaluated by that one as before. With
/// `held`, each particle's pairs come from there (HeldPairs), held with the slabs.
template <int D, class Smoothing, class... Terms>
[[gnu::flatten]] void sum_pairs_symmetric(HeldPairs<D>* held, Index begin, Index end, Index held_from, const Slabs<D>& slabs,
                                          const NeighborList<D>& neighbors, const Smoothing& kernel_in,
                                          const ParticleFields<D>& f_in,
                                          PairSumsOf<D, PairFluxOf<D, Terms...>>* sums, const Terms... terms) {
  using Flux = PairFluxOf<D, Terms...>;
  using Sums = PairSumsOf<D, Flux>;
  auto check = [](const auto& term) {
    using T = std::decay_t<decltype(term)>;
    static_assert(!has_interact<D, T> || requires { requires !T::acts_between_one_kind; },
                  "a term of a symmetric sweep needs a pair_flux, or to act on pairs of two kinds only");
  };
  (check(terms), ...);
  const Smoothing kernel = kernel_in;  // local copies, as in gather_pairs
  const ParticleFields<D> f = f_in;
  const Index slab_count = slabs.count();
  // Round r's slabs are k = r + 3 m. Each thread starts on its own run of them, about an equal
  // share of the round's particles and so the same stretch of the range in every round: it sums
  // onto the particles it summed onto in the round before, in its own core's cache, which one slab
  // at a time from a shared counter did not (docs/performance.md, "Thread schedules"). Then it
  // helps with the others' runs. Which thread takes a slab does not change the
  // order of any particle's sums, which the rounds fix.
  const int threads = omp_get_max_threads();
  // The particles of slab k that evaluate pairs: its first ones (index order), below held_from.
  auto evaluating = [&slabs, held_from, end](Index k) {
    return held_from >= end ? slabs.size(k) : Index(std::lower_bound(slabs.begin(k), slabs.end(k), held_from) - slabs.begin(k));
  };
  auto round_split = [&](Index round) {
    const Index in_round = (slab_count - round + 2) / 3;
    Index total = 0;
    for (Index m = 0; m < in_round; ++m) total += evaluating(round + 3 * m);
    return [=](int t, int blocks) -> std::int64_t {
      const std::int64_t target = std::int64_t(total) * t / blocks;
      Index m = 0;
      for (std::int64_t before = 0; m < in_round && before < target; ++m) before += evaluating(round + 3 * m);
      return t >= blocks ? in_round : m;
    };
  };
  BlockSchedule rounds[3] = {BlockSchedule(threads, round_split(0), 1), BlockSchedule(threads, round_split(1), 1),
                             BlockSchedule(threads, round_split(2), 1)};
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (Index k = 0; k < end - begin; ++k) sums[k] = Sums{};
    for (Index round = 0; round < 3; ++round) {
      // The barriers keep the rounds apart (the loop above ends in one).
      if (round > 0) {
#pragma omp barrier
      }
      rounds[round].run([&](std::int64_t m) {
        const Index k = round + 3 * Index(m);
        const Index* const evaluating_end = slabs.begin(k) + evaluating(k);
        for (const Index* member = slabs.begin(k); member != evaluating_end; ++member) {
          const Index i = *member;
          thread_local std::vector<NeighborGeom<D>> inside;
          std::size_t n;
          const NeighborGeom<D>* geom = pairs_of<D>(held, i, [&] { return evaluated_by(i, end, neighbors); }, kernel, f, inside, n);
          Sums acc;
          for (std::size_t q = 0; q < n; ++q) {
            const NeighborGeom<D>& ng = geom[q];
            const Flux flux = sum_pair_flux<D>(i, ng.j, ng.g, f, terms...);
            add_flux_on_i<D>(flux, ng.j, f, acc);
            add_flux_on_j<D>(flux, i, f, sums[slabs.slot(ng.j)]);
          }
          sums[member - slabs.begin(0)] += acc;
        }
      });
    }
  }
}

/// A store whose sums start from the symmetric sweep's (gather_pairs then adds the pairs with
/// particles outside the sweep's range and the per-particle terms).
template <int D, class Sums, class Store> struct StartFromPairSums {
  const Sums* sums;  // in slab order
  const Slabs<D>* slabs;
  Store store;
  void start(Index i, RateAccumulator<D>& acc) const {
    const Sums& s = sums[slabs->slot(i)];
    acc.dvdt = s.dvdt;
    acc.drhodt = s.drhodt;
    acc.xsph_shift = s.xsph_shift;
    if constexpr (std::is_same_v<Sums, SolidPairSums<D>>) acc.velocity_gradient = s.velocity_gradient;
  }
  void operator()(Index i, const ParticleFields<D>& f, const RateAccumulator<D>& acc) const { store(i, f, acc); }
};

/// The pass of TermsPass with the pairs inside its range [begin, end) evaluated once
/// (sum_pairs_symmetric), and those with the neighbours from `end` on that its neighbour range
/// takes gathered as before. That range starts at `begin`, so the rest of each list is one index
/// range: the fluid's pass (from particle 0, every neighbour: walls and solid gathered) and the
/// solid's own stress waves (its solid neighbours alone: nothing gathered).
template <int D, class Smoothing, class Store, class... Terms>
struct SymmetricTermsPass final : PairPass<D> {
  using Sums = PairSumsOf<D, PairFluxOf<D, Terms...>>;
  Index begin, end;
  Smoothing kernel;
  Store store;
  std::tuple<Terms...> terms;
  // Scratch of each run, kept for the next; the slabs and pairs held (hold()).
  mutable Slabs<D> slabs;
  mutable std::vector<Sums> sums;
  mutable HeldPairs<D> held_pairs, held_tail;

  SymmetricTermsPass(Index b, Index e, Smoothing k, Store s, std::tuple<Terms...> t)
      : begin(b), end(e), kernel(k), store(s), terms(std::move(t)) {}

  void run(const NeighborList<D>& neighbors, const ParticleFields<D>& f) const override {
    if (this->neighbors.begin != begin)
      throw std::logic_error("a symmetric pass takes the neighbours of its own range and of those after it");
    const bool held = held_pairs.held();
    if (!held) sort_slabs(neighbors, f);
    sums.resize(std::size_t(end - begin));
    std::apply([&](const auto&... t) {
      sum_pairs_symmetric<D>(held ? &held_pairs : nullptr, begin, end, this->held_from, slabs, neighbors, kernel, f,
                             sums.data(), t...);
      gather_pairs_from<D>(held ? &held_tail : nullptr, begin, end, tail(), neighbors, kernel, f,
                           StartFromPairSums<D, Sums, Store>{sums.data(), &slabs, store}, t...);
    }, terms);
  }
  void initialize(const ParticleFields<D>& f, Index from, Index to) const override {
    std::apply([&](const auto&... t) { initialize_terms<D>(std::max(begin, from), std::min(end, to), f, t...); }, terms);
  }
  void hold(const NeighborList<D>& neighbors, const ParticleFields<D>& f) override {
    sort_slabs(neighbors, f);
    held_pairs.hold(begin, end, neighbors, kernel, f, [&](Index i) { return evaluated_by(i, end, neighbors); });
    held_tail.hold(begin, end, neighbors, kernel, f, [&](Index i) { return listed_in(i, tail(), neighbors); });
  }
  void release() override {
    held_pairs.release();
    held_tail.release();
  }

 private:
  NeighborRange tail() const { return {end, this->neighbors.end}; }
  void sort_slabs(const NeighborList<D>& neighbors, const ParticleFields<D>& f) const {
    // Wider than any listed pair now: listed within cutoff + skin, each particle since moved
    // by at most skin / 2.
    slabs.sort(f.r, begin, end, neighbors.cutoff() + 2.0 * neighbors.skin());
  }
};

}  // namespace sphfsi
