#pragma once
// The gather loop over neighbour pairs. Each term is a small struct with a pair rate, either
//   void pair_flux(Index i, Index j, const PairGeom<D>&, const ParticleFields<D>&, PairFlux<D>&) const
// (the equal-and-opposite form, which the symmetric sweep of symmetric_pair_loop.hpp can evaluate
// once for both particles; pair_geometry.hpp; a solid's velocity gradient takes a SolidPairFlux) or
//   void interact(Index i, Index j, const PairGeom<D>&, const ParticleFields<D>&, RateAccumulator<D>&) const
// and optionally
//   void finish(Index i, const ParticleFields<D>&, RateAccumulator<D>&) const
//   void initialize(Index i, const ParticleFields<D>&) const
// (initialize: per particle of the pass, before every evaluation's sweeps, e.g. a per-particle
// factor the term keeps for its pair rates; initialize_terms).
// Rates are gathered onto i only (no writes to j, no atomics), so results do not depend on the
// thread count. A pass's required terms are fixed at compile time; its optional ones
// (OptionalTerm) are switched on or off once, when the pass is built.
#include <algorithm>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "rhs/pair_geometry.hpp"
#include "src/core/parallel.hpp"
#include "src/neighbors/neighbor_list.hpp"

namespace sphfsi {

/// One smoothing length for every pair (uniform spacing): the kernel's constants are folded.
/// pair_h and evaluate take one neighbour j (T = Real) or N (T = Lanes<N>, the pair loop's).
template <class Kernel> struct UniformSmoothing {
  Kernel kernel;
  Real pair_h(Index, Index) const { return kernel.h; }
  template <int N> Lanes<N> pair_h(Index, const Index (&)[N]) const { return kernel.h; }
  template <class T> void evaluate(const T& r, const T&, T& W, T& dW_dr) const { kernel.evaluate(r, W, dW_dr); }
};

/// Variable spacing: each particle has its own h, a pair uses the symmetric mean
/// h_ij = (h_i + h_j) / 2, so W_ij = W_ji and the pair forces stay equal and opposite.
template <int D, class Kernel> struct PairMeanSmoothing {
  const Real* h;  // per particle [m]
  Real unit_normalisation = Kernel::normalisation(1.0);  // sigma at h = 1

  Real pair_h(Index i, Index j) const { return 0.5 * (h[i] + h[j]); }
  template <int N> Lanes<N> pair_h(Index i, const Index (&j)[N]) const {
    return 0.5 * (h[i] + Lanes<N>::of([&](int l) { return h[j[l]]; }));
  }
  /// The kernel at the pair's h: sigma(h_ij) = sigma(1) / h_ij^D.
  template <class T> void evaluate(const T& r, const T& h_ij, T& W, T& dW_dr) const {
    const T inv = 1.0 / h_ij;
    T s = unit_normalisation * inv;
    for (int d = 1; d < D; ++d) s *= inv;
    T w, dw;
    Kernel::shape(T(r * inv), w, dw);
    W = s * w;
    dW_dr = s * inv * dw;
  }
};

/// A neighbour j inside the support and the geometry of its pair with the particle summed onto.
template <int D> struct NeighborGeom {
  Index j;
  PairGeom<D> g;
};

/// Which neighbours a pass sums over: those with index in [begin, end). Particles are stored
/// by kind (fluid, solid, walls) and each neighbour list is sorted by index, so a range is a
/// kind and its neighbours are one stretch of the list, found by bisection: a pass over the
/// solid's own neighbours never touches the fluid ones.
struct NeighborRange {
  Index begin = 0;
  Index end = std::numeric_limits<Index>::max();
  bool everything() const { return begin <= 0 && end == std::numeric_limits<Index>::max(); }
};

/// Where block k of n of particles [begin, end) starts: the first particle at or past k/n of
/// the listed pairs of the range.
template <int D> Index pair_balanced_split(const NeighborList<D>& neighbors, Index begin, Index end, int k, int n) {
  if (k >= n) return end;  // not the first particle past all pairs: trailing ones may have none
  const Index* first = neighbors.begin(begin);
  const std::ptrdiff_t target = (neighbors.begin(end) - first) * k / n;
  Index lo = begin, hi = end;  // bisection for the first particle with at least `target` pairs before it
  while (lo < hi) {
    const Index mid = lo + (hi - lo) / 2;
    if (neighbors.begin(mid) - first < target) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/// Whether a term has a pair rate of the general form (interact); others have a PairFlux or
/// act per particle only (finish).
template <int D, class Term>
inline constexpr bool has_interact =
    requires(const Term& t, const PairGeom<D>& g, const ParticleFields<D>& f, RateAccumulator<D>& a) {
      t.interact(0, 0, g, f, a);
    };

/// Whether a term computes per-particle values before the sweeps (initialize).
template <int D, class Term>
inline constexpr bool has_initialize = requires(const Term& t, const ParticleFields<D>& f) { t.initialize(0, f); };

/// The terms' initialize for particles [begin, end). Called by every thread of a parallel
/// region, which share the particles (an orphaned worksharing loop, no barrier at its end).
template <int D, class... Terms>
void initialize_terms(Index begin, Index end, const ParticleFields<D>& f, const Terms&... terms) {
  if constexpr ((has_initialize<D, Terms> || ...)) {
#pragma omp for schedule(static) nowait
    for (Index i = begin; i < end; ++i) {
      auto initialize = [&](const auto& term) {
        if constexpr (has_initialize<D, std::decay_t<decltype(term)>>) term.initialize(i, f);
      };
      (initialize(terms), ...);
    }
  }
}

/// Where the neighbours of a list [first, last) sorted by index reach `index`. Scanned back from
/// the end, for the few at the tail (a fluid particle's walls and solid): two bisections per
/// particle, whose branches the CPU mispredicts, were a visible share of the symmetric sweep
/// in its profile (docs/performance.md, "Symmetric sweeps").
inline const Index* tail_from(const Index* first, const Index* last, Index index) {
  while (last != first && last[-1] >= index) --last;
  return last;
}

/// The neighbours js[0..count) of particle i that lie inside the support, with the geometry of
/// each pair, written to `inside`; returns how many. N neighbours a step, side by side in the
/// lanes of packed instructions: the steps are independent chains of dependent operations (load,
/// subtract, square root, kernel, division), N pairs per chain divide their number by N, and no
/// branch on whether a neighbour is inside lets the CPU overlap them. Each lane is rounded as the
/// scalar operations would round it (no fused operations, the same order), so every width gives
/// the same bits (docs/performance.md, "Pair geometry in lanes").
template <int D, int N, class Smoothing>
std::size_t inside_support_lanes(Index i, const Index* js, std::ptrdiff_t count, const Smoothing& kernel,
                                 const ParticleFields<D>& f, std::vector<NeighborGeom<D>>& inside) {
  using L = Lanes<N>;
  // N - 1 slots spare: the lanes of the last step past the count are written there, not counted.
  if (inside.size() < static_cast<std::size_t>(count + N - 1)) inside.resize(count + N - 1);
  const Vec<D> r_i = f.r[i];
  const Real rho_i = f.rho[i];
  std::size_t n = 0;
  for (std::ptrdiff_t k = 0; k < count; k += N) {
    Index pair[N];
    for (int l = 0; l < N; ++l) pair[l] = js[std::min<std::ptrdiff_t>(k + l, count - 1)];
    L x[D];  // component c of r_ij, one lane per neighbour
    for (int c = 0; c < D; ++c) x[c] = r_i[c] - L::of([&](int l) { return f.r[pair[l]][c]; });
    L d2 = x[0] * x[0];
    for (int c = 1; c < D; ++c) d2 += x[c] * x[c];
    const L h_ij = kernel.pair_h(i, pair);
    const L d = sqrt(d2);
    L W, dW_dr;
    kernel.evaluate(d, h_ij, W, dW_dr);
    // One division for three reciprocals: divisions dominate the cost of a pair.
    const L a = d2 + 0.01 * (h_ij * h_ij), b = rho_i + L::of([&](int l) { return f.rho[pair[l]]; });  // eta = 0.1 h
    const L q = 1.0 / (d * a * b);
    const L inv_r2_eta2 = d * b * q, inv_rho_sum = d * a * q, gradW_factor = dW_dr * a * b * q;
    for (int l = 0; l < N; ++l) {
      NeighborGeom<D>& ng = inside[n];
      PairGeom<D>& g = ng.g;
      ng.j = pair[l];
      for (int c = 0; c < D; ++c) g.r_ij[c] = x[c][l];
      g.d_ij = d[l];
      g.h_ij = h_ij[l];
      g.W_ij = W[l];
      g.inv_r2_eta2 = inv_r2_eta2[l];
      g.inv_rho_sum = inv_rho_sum[l];
      g.gradW_ij = gradW_factor[l] * g.r_ij;
      // Kept only inside the support 2h; a NaN position stays in, so its rates turn NaN and
      // the divergence check catches it.
      n += !(d2[l] >= 4.0 * sq(h_ij[l])) && k + l < count;
    }
  }
  return n;
}

#if defined(__x86_64__)
/// Whether this processor has AVX2 (checked once).
inline bool has_avx2() {
  static const bool yes = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return yes;
}
/// inside_support_lanes four neighbours a step, compiled for AVX2 without its fused
/// multiply-adds (which are FMA's, not AVX2's): the same bits as two lanes. flatten compiles the
/// kernel and the lanes' operations into it for AVX2 too; noinline keeps the portable pair loops
/// (flatten too) from taking it in, where it would be compiled for SSE2.
template <int D, class Smoothing>
[[gnu::target("avx2"), gnu::flatten, gnu::noinline]] std::size_t inside_support_avx2(
    Index i, const Index* js, std::ptrdiff_t count, const Smoothing& kernel, const ParticleFields<D>& f,
    std::vector<NeighborGeom<D>>& inside) {
  return inside_support_lanes<D, 4>(i, js, count, kernel, f, inside);
}
#endif

/// inside_support_lanes four lanes at a time where the processor has AVX2 and the neighbours
/// fill two steps or more, else in SSE2's two (every x86-64 processor has SSE2). The short
/// ranges (a fluid particle's walls, the gate's fluid neighbours) ran slower in four
/// (docs/performance.md, "Pair geometry in lanes").
template <int D, class Smoothing>
std::size_t inside_support(Index i, const Index* js, std::ptrdiff_t count, const Smoothing& kernel,
                           const ParticleFields<D>& f, std::vector<NeighborGeom<D>>& inside) {
#if defined(__x86_64__)
  if (count >= 8 && has_avx2()) return inside_support_avx2<D>(i, js, count, kernel, f, inside);
#endif
  return inside_support_lanes<D, 2>(i, js, count, kernel, f, inside);
}

/// The stretch [first, last) of i's neighbour list that lies in `from`.
template <int D> std::pair<const Index*, const Index*> listed_in(Index i, NeighborRange from, const NeighborList<D>& neighbors) {
  const Index* first = neighbors.begin(i);
  const Index* last = neighbors.end(i);
  if (from.begin >= from.end) {
    last = first;  // no neighbour in range (the solid's sweep after its own pairs): the stores alone
  } else if (!from.everything() && from.end == std::numeric_limits<Index>::max()) {
    first = tail_from(first, last, from.begin);
  } else if (!from.everything()) {
    first = std::lower_bound(first, last, from.begin);
    last = std::lower_bound(first, last, from.end);
  }
  return {first, last};
}

/// The pair geometry of a sweep held for the sweeps after it (OdeSystem::hold_configuration):
/// each particle's neighbours inside the support and the geometry of each pair, at the
/// positions they were held at. A sweep then takes its pairs from here, with 1 / (rho_i + rho_j)
/// of its own densities: the positions move on, the pairs do not see it. Each particle's pairs
/// sit where its listed neighbours start in the list it was held with, so each is written by
/// the thread that takes the particle, and the sums go in the same order for any thread count.
template <int D> class HeldPairs {
 public:
  bool held() const { return held_; }
  void release() { held_ = false; }
  /// Holds the pairs of particles [begin, end) with the listed neighbours span(i) = {first, last}.
  template <class Smoothing, class Span>
  void hold(Index begin, Index end, const NeighborList<D>& neighbors, const Smoothing& kernel,
            const ParticleFields<D>& f, Span span) {
    begin_ = begin;
    const Index* base = neighbors.begin(begin);
    start_.resize(std::size_t(end - begin));
    count_.resize(std::size_t(end - begin));
    pairs_.resize(std::size_t(neighbors.begin(end) - base));
#pragma omp parallel for schedule(dynamic, 64)
    for (Index i = begin; i < end; ++i) {
      const auto [first, last] = span(i);
      thread_local std::vector<NeighborGeom<D>> inside;
      const std::size_t n = inside_support<D>(i, first, last - first, kernel, f, inside);
      const std::size_t at = std::size_t(neighbors.begin(i) - base);
      std::copy_n(inside.begin(), n, pairs_.begin() + std::ptrdiff_t(at));
      start_[std::size_t(i - begin)] = at;
      count_[std::size_t(i - begin)] = n;
    }
    held_ = true;
  }
  /// The held pairs of i (n of them), 1 / (rho_i + rho_j) from f's densities.
  const NeighborGeom<D>* pairs(Index i, const ParticleFields<D>& f, std::size_t& n) {
    NeighborGeom<D>* p = pairs_.data() + start_[std::size_t(i - begin_)];
    n = count_[std::size_t(i - begin_)];
    for (std::size_t k = 0; k < n; ++k) p[k].g.inv_rho_sum = 1.0 / (f.rho[i] + f.rho[p[k].j]);
    return p;
  }

 private:
  bool held_ = false;
  Index begin_ = 0;
  std::vector<std::size_t> start_, count_;
  std::vector<NeighborGeom<D>> pairs_;
};

/// The n pairs of particle i inside the support: from `held` if given, else computed into
/// `inside` from the listed neighbours listed() = {first, last}.
template <int D, class Smoothing, class Listed>
const NeighborGeom<D>* pairs_of(HeldPairs<D>* held, Index i, Listed listed, const Smoothing& kernel,
                                const ParticleFields<D>& f, std::vector<NeighborGeom<D>>& inside, std::size_t& n) {
  if (held) return held->pairs(i, f, n);
  const auto [first, last] = listed();
  n = inside_support<D>(i, first, last - first, kernel, f, inside);
  return inside.data();
}

/// Sums the terms over the neighbours in `from` of particles [begin, end), then stores them.
/// Two loops per particle: the first computes the geometry of every neighbour inside the
/// support (inside_support); the second applies the terms, whose sums onto i are the only chain
/// from one neighbour to the next; one loop doing both was slower (docs/performance.md, "Pair
/// geometry in lanes"). A store with start(i, acc) gives the sums their starting values (the
/// symmetric sweep's pair sums), others start from zero.
// flatten: every term inlined into the loop (GCC otherwise calls some, e.g. the solid stress
// force, out of line per pair). With `held`, the pairs come from there (HeldPairs), not from
// the list.
template <int D, class Smoothing, class Store, class... Terms>
[[gnu::flatten]] void gather_pairs_from(HeldPairs<D>* held, Index begin, Index end, NeighborRange from,
                                        const NeighborList<D>& neighbors, const Smoothing& kernel_in,
                                        const ParticleFields<D>& f_in, const Store& store, const Terms... terms) {
  // Local copies: the compiler then knows nothing in the loop writes to them.
  const Smoothing kernel = kernel_in;
  const ParticleFields<D> f = f_in;
  // Each thread starts on its own contiguous block with about equal numbers of listed pairs
  // (particles differ in neighbour count; walls far from water have none): close to the block
  // the unpacking's static loops had it write, so it reads its particles' fields from its own
  // core's cache. Then it helps with the other blocks (BlockSchedule); dynamic chunks scattered
  // each thread over the whole range (docs/performance.md, "Thread schedules"). Each i is
  // computed alone, so the sharing does not change the results.
  const int threads = omp_get_max_threads();
  BlockSchedule schedule(threads, [&](int t, int blocks) { return pair_balanced_split(neighbors, begin, end, t, blocks); }, 64);
#pragma omp parallel
  schedule.run([&](std::int64_t particle) {
    const Index i = Index(particle);
    // Grows to the largest neighbour count once per thread, then is reused.
    thread_local std::vector<NeighborGeom<D>> inside;
    std::size_t n;
    const NeighborGeom<D>* geom = pairs_of<D>(held, i, [&] { return listed_in(i, from, neighbors); }, kernel, f, inside, n);
    RateAccumulator<D> acc;
    if constexpr (requires { store.start(i, acc); }) store.start(i, acc);
    // The PairFlux terms' sum is weighed once per pair, then the others add theirs.
    constexpr bool any_flux = (has_pair_flux<D, Terms> || ...);
    for (std::size_t k = 0; k < n; ++k) {
      const NeighborGeom<D>& ng = geom[k];
      if constexpr (any_flux) add_flux_on_i<D>(sum_pair_flux<D>(i, ng.j, ng.g, f, terms...), ng.j, f, acc);
      auto interact = [&](const auto& term) {
        if constexpr (has_interact<D, std::decay_t<decltype(term)>>) term.interact(i, ng.j, ng.g, f, acc);
      };
      (interact(terms), ...);
    }
    auto finish = [&](const auto& term) {
      if constexpr (requires { term.finish(i, f, acc); }) term.finish(i, f, acc);
    };
    (finish(terms), ...);
    store(i, f, acc);
  });
}
template <int D, class Smoothing, class Store, class... Terms>
void gather_pairs(Index begin, Index end, NeighborRange from, const NeighborList<D>& neighbors, const Smoothing& kernel,
                  const ParticleFields<D>& f, const Store& store, const Terms&... terms) {
  gather_pairs_from<D>(nullptr, begin, end, from, neighbors, kernel, f, store, terms...);
}

/// One fused sweep over a range of particles with a fixed set of terms, behind a virtual call
/// so the right-hand side can hold the passes a scene asked for. Only the neighbours in
/// `neighbors` take part (e.g. a solid's own stress waves from its solid neighbours alone).
template <int D> struct PairPass {
  NeighborRange neighbors;
  /// The particles from here to the end of the pass's range are held (a clamp): a pass may skip
  /// the pairs of two of them where its terms add nothing to them that is kept (the symmetric
  /// pass does; SphRhs says where).
  Index held_from = std::numeric_limits<Index>::max();
  /// Whether its optional terms are checked pair by pair (make_pass_of), not compiled in.
  bool checks_options = false;
  virtual ~PairPass() = default;
  virtual void run(const NeighborList<D>& neighbors, const ParticleFields<D>& f) const = 0;
  /// Its terms' initialize for its particles in [begin, end), inside the caller's parallel
  /// region (initialize_terms).
  virtual void initialize(const ParticleFields<D>& /*f*/, Index /*begin*/, Index /*end*/) const {}
  /// Holds the pass's pair geometry at f's positions for the runs after it, until release()
  /// (OdeSystem::hold_configuration). A pass whose pairs never change may ignore it.
  virtual void hold(const NeighborList<D>& /*neighbors*/, const ParticleFields<D>& /*f*/) {}
  virtual void release() {}
};

template <int D, class Smoothing, class Store, class... Terms>
struct TermsPass final : PairPass<D> {
  Index begin, end;
  Smoothing kernel;
  Store store;
  std::tuple<Terms...> terms;

  TermsPass(Index b, Index e, Smoothing k, Store s, std::tuple<Terms...> t)
      : begin(b), end(e), kernel(k), store(s), terms(std::move(t)) {}

  mutable HeldPairs<D> held;

  void run(const NeighborList<D>& neighbors, const ParticleFields<D>& f) const override {
    std::apply([&](const auto&... t) {
      gather_pairs_from<D>(held.held() ? &held : nullptr, begin, end, this->neighbors, neighbors, kernel, f, store, t...);
    }, terms);
  }
  void initialize(const ParticleFields<D>& f, Index from, Index to) const override {
    std::apply([&](const auto&... t) { initialize_terms<D>(std::max(begin, from), std::min(end, to), f, t...); }, terms);
  }
  void hold(const NeighborList<D>& neighbors, const ParticleFields<D>& f) override {
    held.hold(begin, end, neighbors, kernel, f, [&](Index i) { return listed_in(i, this->neighbors, neighbors); });
  }
  void release() override { held.release(); }
};

/// A set of terms named by the values of an enum (the scene's Term), as bits.
struct TermSet {
  std::uint64_t bits = 0;
  constexpr bool has(auto name) const { return (bits >> unsigned(name)) & 1u; }
};
template <class Name> constexpr TermSet term_set(std::initializer_list<Name> names) {
  TermSet set;
  for (Name n : names) set.bits |= std::uint64_t(1) << unsigned(n);
  return set;
}

/// Whether a term says it acts between particles of two kinds only (acts_between_one_kind).
template <class Term> struct KindsActedOn {};
template <class Term>
  requires requires { Term::acts_between_one_kind; }
struct KindsActedOn<Term> {
  static constexpr bool acts_between_one_kind = Term::acts_between_one_kind;
};

/// A term of a pass that a scene may leave out, the scene's term `name`: `term` holds it when
/// the scene has it. As a term of a pass it adds the pair rates of the term it holds, and none
/// when it holds none: the sums are those of a pass without it, bit for bit, at the cost of one
/// branch per pair and term (docs/performance.md, "Optional terms").
template <auto name, class Term> struct OptionalTerm : KindsActedOn<Term> {
  std::optional<Term> term;

  template <int D, class Flux>
    requires requires(const Term& t, const PairGeom<D>& g, const ParticleFields<D>& f, Flux& flux) {
      t.pair_flux(0, 0, g, f, flux);
    }
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, Flux& flux) const {
    if (term) term->pair_flux(i, j, g, f, flux);
  }
  template <int D>
    requires requires(const Term& t, const PairGeom<D>& g, const ParticleFields<D>& f, RateAccumulator<D>& a) {
      t.interact(0, 0, g, f, a);
    }
  void interact(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    if (term) term->interact(i, j, g, f, acc);
  }
  template <int D>
    requires requires(const Term& t, const ParticleFields<D>& f, RateAccumulator<D>& a) { t.finish(0, f, a); }
  void finish(Index i, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    if (term) term->finish(i, f, acc);
  }
  template <int D>
    requires has_initialize<D, Term>
  void initialize(Index i, const ParticleFields<D>& f) const {
    if (term) term->initialize(i, f);
  }
};

template <template <int, class, class, class...> class Pass, int D, class Smoothing, class Store, class... Terms>
std::unique_ptr<PairPass<D>> make_pass_from(Index b, Index e, const Smoothing& k, const Store& s, std::tuple<Terms...> terms) {
  return std::make_unique<Pass<D, Smoothing, Store, Terms...>>(b, e, k, s, std::move(terms));
}

/// `chosen` and the terms held by the optional ones that `set` names, unwrapped.
template <TermSet set, class Chosen> Chosen only_in(Chosen chosen) { return chosen; }
template <TermSet set, class Chosen, auto name, class Term, class... Rest>
auto only_in(Chosen chosen, const OptionalTerm<name, Term>& optional, const Rest&... rest) {
  if constexpr (set.has(name)) {
    return only_in<set>(std::tuple_cat(std::move(chosen), std::tuple<Term>(*optional.term)), rest...);
  } else {
    return only_in<set>(std::move(chosen), rest...);
  }
}

/// Builds a pass of type Pass (TermsPass, or SymmetricTermsPass of symmetric_pair_loop.hpp)
/// from required terms and optional ones, in that order. Where the optional terms a scene has
/// are one of the sets `compiled` (std::array<TermSet, N>), the pass is compiled for exactly
/// its terms; otherwise it takes them all as OptionalTerm and checks which it holds, pair by
/// pair. Both give the same sums. One pass of each kind serves every combination of options,
/// where a pass compiled for each would take one instantiation per combination (2^k, most of
/// them never run, and minutes of compile time), and the sets the cases run take no checks.
template <template <int, class, class, class...> class Pass, int D, auto compiled = std::array<TermSet, 0>{},
          class Smoothing, class Store, class... Required, auto... names, class... Optional>
std::unique_ptr<PairPass<D>> make_pass_of(Index b, Index e, const Smoothing& k, const Store& s,
                                          std::tuple<Required...> required,
                                          const OptionalTerm<names, Optional>&... optional) {
  std::unique_ptr<PairPass<D>> pass;
  auto compile_for = [&]<std::size_t c>() {
    constexpr TermSet set = compiled[c];
    if (!pass && ((bool(optional.term) == set.has(names)) && ...))
      pass = make_pass_from<Pass, D>(b, e, k, s, only_in<set>(required, optional...));
  };
  [&]<std::size_t... c>(std::index_sequence<c...>) {
    (compile_for.template operator()<c>(), ...);
  }(std::make_index_sequence<compiled.size()>{});
  if (pass) return pass;
  pass = make_pass_from<Pass, D>(b, e, k, s, std::tuple_cat(std::move(required), std::tuple<OptionalTerm<names, Optional>...>(optional...)));
  pass->checks_options = sizeof...(Optional) > 0;
  return pass;
}
template <int D, auto compiled = std::array<TermSet, 0>{}, class... Args>
std::unique_ptr<PairPass<D>> make_pass(const Args&... args) {
  return make_pass_of<TermsPass, D, compiled>(args...);
}

}  // namespace sphfsi
