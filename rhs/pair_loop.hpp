#pragma once
// The one gather loop over neighbour pairs. Each term is a small struct with
//   void interact(Index i, Index j, const PairGeom<D>&, const ParticleFields<D>&, RateAccumulator<D>&) const
// and optionally
//   void finish(Index i, const ParticleFields<D>&, RateAccumulator<D>&) const
// Rates are gathered onto i only (no writes to j, no atomics), so results do not depend on the
// thread count. The terms of a pass are fixed at compile time: no branching on options inside.
#include <memory>
#include <optional>
#include <tuple>

#include "rhs/pair_geometry.hpp"
#include "src/neighbors/neighbor_list.hpp"

namespace sphfsi {

template <int D, class Kernel, class Store, class... Terms>
void gather_pairs(Index begin, Index end, const NeighborList<D>& neighbors, const Kernel& kernel_in,
                  const ParticleFields<D>& f_in, const Store& store, const Terms&... terms) {
  // Local copies: the compiler then knows nothing in the loop writes to them.
  const Kernel kernel = kernel_in;
  const ParticleFields<D> f = f_in;
  const Real support2 = sq(kernel.support());
  const Real eta2 = sq(0.1 * kernel.h);
  // Dynamic chunks: particles differ in neighbour count (walls far from water have none);
  // each i is computed alone, so the schedule does not change the results.
#pragma omp parallel for schedule(dynamic, 128)
  for (Index i = begin; i < end; ++i) {
    RateAccumulator<D> acc;
    const Vec<D> r_i = f.r[i];
    for (const Index* it = neighbors.begin(i); it != neighbors.end(i); ++it) {
      const Index j = *it;
      PairGeom<D> g;
      g.r_ij = r_i - f.r[j];
      const Real d2 = g.r_ij.squaredNorm();
      if (d2 >= support2) continue;
      g.d_ij = std::sqrt(d2);
      Real dW_dr;
      kernel.evaluate(g.d_ij, g.W_ij, dW_dr);
      // One division for three reciprocals: divisions dominate the cost of a pair.
      const Real a = d2 + eta2, b = f.rho[i] + f.rho[j];
      const Real q = 1.0 / (g.d_ij * a * b);
      g.inv_r2_eta2 = g.d_ij * b * q;
      g.inv_rho_sum = g.d_ij * a * q;
      g.gradW_ij = (dW_dr * a * b * q) * g.r_ij;
      (terms.interact(i, j, g, f, acc), ...);
    }
    auto finish = [&](const auto& term) {
      if constexpr (requires { term.finish(i, f, acc); }) term.finish(i, f, acc);
    };
    (finish(terms), ...);
    store(i, f, acc);
  }
}

/// One fused sweep over a range of particles with a fixed set of terms, behind a virtual call
/// so the right-hand side can hold the passes a scene asked for.
template <int D> struct PairPass {
  virtual ~PairPass() = default;
  virtual void run(const NeighborList<D>& neighbors, const ParticleFields<D>& f) const = 0;
};

template <int D, class Kernel, class Store, class... Terms>
struct TermsPass final : PairPass<D> {
  Index begin, end;
  Kernel kernel;
  Store store;
  std::tuple<Terms...> terms;

  TermsPass(Index b, Index e, Kernel k, Store s, std::tuple<Terms...> t)
      : begin(b), end(e), kernel(k), store(s), terms(std::move(t)) {}

  void run(const NeighborList<D>& neighbors, const ParticleFields<D>& f) const override {
    std::apply([&](const auto&... t) { gather_pairs<D>(begin, end, neighbors, kernel, f, store, t...); },
               terms);
  }
};

/// Builds a pass from required terms plus optional ones: each std::optional that holds a value
/// joins the pass at compile time (one instantiation per combination).
template <int D, class Kernel, class Store, class... Chosen>
std::unique_ptr<PairPass<D>> make_pass(Index b, Index e, const Kernel& k, const Store& s,
                                       std::tuple<Chosen...> chosen) {
  return std::make_unique<TermsPass<D, Kernel, Store, Chosen...>>(b, e, k, s, std::move(chosen));
}
template <int D, class Kernel, class Store, class... Chosen, class Opt, class... Rest>
std::unique_ptr<PairPass<D>> make_pass(Index b, Index e, const Kernel& k, const Store& s,
                                       std::tuple<Chosen...> chosen, const std::optional<Opt>& opt,
                                       const Rest&... rest) {
  if (opt) return make_pass<D>(b, e, k, s, std::tuple_cat(std::move(chosen), std::tuple<Opt>(*opt)), rest...);
  return make_pass<D>(b, e, k, s, std::move(chosen), rest...);
}

}  // namespace sphfsi
