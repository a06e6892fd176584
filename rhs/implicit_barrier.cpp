#include "rhs/implicit_barrier.hpp"

#include <Eigen/SparseCholesky>
#include <tuple>
#include <utility>

namespace sphfsi {

template <int D> struct ImplicitBarrier<D>::Workspace {
  using Matrix = Eigen::SparseMatrix<Real, Eigen::ColMajor, Index>;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> a, rhs, permuted_rhs, permuted_solution, solution;
  std::vector<Eigen::Triplet<Real, Index>> triplets;
  // The upper triangle of P A P^T that the LDL^T factorises, P the AMD ordering of the system A
  // in the unknowns' numbering: SimplicialLDLT<Matrix> with its default AMD ordering forms P A P^T
  // anew at every factorisation; here it is formed once per pattern (build_pattern), by the same
  // routine, and the iterations write its values directly. The same factors to the bit.
  Matrix permuted;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, Index> permutation, inverse_permutation;
  Eigen::SimplicialLDLT<Matrix, Eigen::Upper, Eigen::NaturalOrdering<Index>> solver;

  std::vector<Index> diagonal, blocks;  // offsets into the permuted matrix's values; -1: not stored there
  // The pairs (solid, fluid, whether the solid moves) the pattern was built for, and their unknowns.
  std::vector<std::tuple<Index, Index, bool>> pattern;
  std::vector<std::pair<Index, Index>> unknowns;
  std::vector<std::pair<Index, Index>> last_pairs;  // (solid, fluid) of the last solve's pairs
  std::vector<char> last_active;                    // which acted at its solution
};

template <int D> ImplicitBarrier<D>::ImplicitBarrier() : work_(std::make_unique<Workspace>()) {}
template <int D> ImplicitBarrier<D>::~ImplicitBarrier() = default;
template <int D> ImplicitBarrier<D>::ImplicitBarrier(ImplicitBarrier&&) noexcept = default;
template <int D> ImplicitBarrier<D>& ImplicitBarrier<D>::operator=(ImplicitBarrier&&) noexcept = default;

template <int D> void ImplicitBarrier<D>::number_unknowns() {
  slot_.clear();
  for (const Pair& p : pairs_) {
    slot_.push_back(p.fluid);
    if (p.mass_ratio != 0.0) slot_.push_back(p.solid);
  }
  std::sort(slot_.begin(), slot_.end());
  slot_.erase(std::unique(slot_.begin(), slot_.end()), slot_.end());
  auto unknown = [&](Index i) { return Index(std::lower_bound(slot_.begin(), slot_.end(), i) - slot_.begin()); };
  for (Pair& p : pairs_) {
    p.unknown_fluid = unknown(p.fluid);
    p.unknown_solid = p.mass_ratio != 0.0 ? unknown(p.solid) : -1;
  }
}

template <int D> int ImplicitBarrier<D>::solve(const StateLayout<D>& L, Real gamma, Real* z, int max_iterations) {
  if (pairs_.empty() || gamma == 0.0) return 0;
  Workspace& w = *work_;
  // The numbering, the pattern, its analysis and where each value sits depend on the pairs
  // alone: built again only when they have changed since the last solve (between most steps
  // they have not), the same bits either way.
  auto key = [](const Pair& p) { return std::tuple<Index, Index, bool>(p.solid, p.fluid, p.mass_ratio != 0.0); };
  bool same_pairs = w.pattern.size() == pairs_.size();
  for (std::size_t q = 0; same_pairs && q < pairs_.size(); ++q) same_pairs = w.pattern[q] == key(pairs_[q]);
  if (same_pairs) {
    for (std::size_t q = 0; q < pairs_.size(); ++q) std::tie(pairs_[q].unknown_fluid, pairs_[q].unknown_solid) = w.unknowns[q];
  } else {
    build_pattern();
    w.pattern.clear();
    w.unknowns.clear();
    for (const Pair& p : pairs_) {
      w.pattern.push_back(key(p));
      w.unknowns.emplace_back(p.unknown_fluid, p.unknown_solid);
    }
  }
  const Index n = Index(slot_.size());
  w.a.resize(D * n);
  w.rhs.resize(D * n);
  for (Index k = 0; k < n; ++k) w.a.template segment<D>(D * k) = L.velocity(z, slot_[k]);
  // The first guess: the pairs that acted at the last solve's solution, where they were there;
  // the others by their approach at a. Both lists are sorted by (solid, fluid): one merge.
  active_.assign(pairs_.size(), 0);
  auto last = w.last_pairs.begin();
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const std::pair<Index, Index> key(pairs_[q].solid, pairs_[q].fluid);
    while (last != w.last_pairs.end() && *last < key) ++last;
    active_[q] = last != w.last_pairs.end() && *last == key ? w.last_active[std::size_t(last - w.last_pairs.begin())]
                                                            : approach(L, z, pairs_[q]) < 0.0;
  }
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    // The minimiser's condition for the active pairs: M (z - a) + gamma sum_p m_a k_p (J_p z) J_p^T = 0,
    // J_p z = (z_a - z_b) . n_b.
    Real* value = w.permuted.valuePtr();
    std::fill(value, value + w.permuted.nonZeros(), 0.0);
    for (Index k = 0; k < n; ++k) {
      const Real m = mass_[slot_[k]];
      for (int d = 0; d < D; ++d) value[w.diagonal[std::size_t(D * k + d)]] = m;
      w.rhs.template segment<D>(D * k) = m * w.a.template segment<D>(D * k);
    }
    for (std::size_t q = 0; q < pairs_.size(); ++q) {
      if (!active_[q]) continue;
      const Pair& p = pairs_[q];
      const Real c = gamma * mass_[p.fluid] * p.rate;
      const Mat<D> block = c * p.normal * p.normal.transpose();
      // The blocks (a, a) and (b, b) add the pair's block, (a, b) and (b, a) subtract it.
      for (int e = 0; e < 4; ++e) {
        const Index* at = &w.blocks[(q * 4 + std::size_t(e)) * D * D];
        for (int k = 0; k < D * D; ++k)
          if (at[k] >= 0) value[at[k]] += (e < 2 ? 1.0 : -1.0) * block(k % D, k / D);
      }
      if (p.unknown_solid < 0)  // a held solid particle: its velocity is a constant of the pair's term
        w.rhs.template segment<D>(D * p.unknown_fluid) += c * L.velocity(z, p.solid).dot(p.normal) * p.normal;
    }
    w.solver.factorize(w.permuted);
    if (w.solver.info() != Eigen::Success) break;
    w.permuted_rhs = w.permutation * w.rhs;
    w.permuted_solution = w.solver.solve(w.permuted_rhs);
    w.solution = w.inverse_permutation * w.permuted_solution;
    for (Index k = 0; k < n; ++k) L.velocity(z, slot_[k]) = w.solution.template segment<D>(D * k);
    // A pair whose approach is zero to round-off can flip from one iteration to the next: after
    // a few iterations a pair changes only by more than round-off of the velocities.
    const Real margin = iteration > 10 ? 1e-12 * w.a.cwiseAbs().maxCoeff() : 0.0;
    bool changed = false;
    for (std::size_t q = 0; q < pairs_.size(); ++q) {
      const Real u = approach(L, z, pairs_[q]);
      const char now = active_[q] ? u < margin : u < -margin;
      changed = changed || now != active_[q];
      active_[q] = now;
    }
    if (!changed) {
      w.last_pairs.clear();
      for (const Pair& p : pairs_) w.last_pairs.emplace_back(p.solid, p.fluid);  // sorted, as collect() lists them
      w.last_active = active_;
      return iteration;
    }
  }
  throw DivergenceError("the implicit barrier's velocity update found no consistent set of approaching pairs in " +
                        std::to_string(max_iterations) + " iterations over " + std::to_string(pairs_.size()) +
                        " interface pairs");
}

template <int D> void ImplicitBarrier<D>::build_pattern() {
  number_unknowns();
  Workspace& w = *work_;
  const Index n = Index(slot_.size());
  // The matrix's pattern holds every pair's blocks, so that it is analysed once; an iteration
  // writes its values (zero for the pairs not taken as approaching) and factorises.
  w.triplets.clear();
  for (Index k = 0; k < D * n; ++k) w.triplets.emplace_back(k, k, 0.0);
  for (const Pair& p : pairs_)
    for (Index r : {p.unknown_fluid, p.unknown_solid})
      for (Index c : {p.unknown_fluid, p.unknown_solid})
        if (r >= 0 && c >= 0)
          for (int dr = 0; dr < D; ++dr)
            for (int dc = 0; dc < D; ++dc) w.triplets.emplace_back(D * r + dr, D * c + dc, 0.0);
  typename Workspace::Matrix matrix(D * n, D * n);
  matrix.setFromTriplets(w.triplets.begin(), w.triplets.end());
  // P as SimplicialLDLT orders (SimplicialCholeskyBase::ordering): AMD on the lower triangle's
  // symmetric pattern.
  {
    const typename Workspace::Matrix pattern = matrix.template selfadjointView<Eigen::Lower>();
    Eigen::AMDOrdering<Index>()(pattern, w.inverse_permutation);
  }
  w.permutation = w.inverse_permutation.inverse();
  // Where each entry of the lower triangle lands in P A P^T's upper one: each value set to its
  // own offset, then permuted as the factorisation permutes it.
  Real* ids = matrix.valuePtr();
  for (Index k = 0; k < matrix.nonZeros(); ++k) ids[k] = Real(k);
  w.permuted.resize(D * n, D * n);
  w.permuted.template selfadjointView<Eigen::Upper>() = matrix.template selfadjointView<Eigen::Lower>().twistedBy(w.permutation);
  std::vector<Index> slot(std::size_t(matrix.nonZeros()), -1);
  for (Index k = 0; k < w.permuted.nonZeros(); ++k) slot[std::size_t(w.permuted.valuePtr()[k])] = k;
  w.solver.analyzePattern(w.permuted);
  // Where each unknown's diagonal and each pair's four blocks sit among its values (an entry of
  // the upper triangle is not read: -1).
  auto at = [&](Index row, Index col) {
    return row >= col ? slot[std::size_t(&matrix.coeffRef(row, col) - matrix.valuePtr())] : Index(-1);
  };
  w.diagonal.resize(std::size_t(D * n));
  for (Index k = 0; k < D * n; ++k) w.diagonal[std::size_t(k)] = at(k, k);
  w.blocks.assign(pairs_.size() * 4 * D * D, -1);
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const Pair& p = pairs_[q];
    const Index ends[4][2] = {{p.unknown_fluid, p.unknown_fluid}, {p.unknown_solid, p.unknown_solid},
                              {p.unknown_fluid, p.unknown_solid}, {p.unknown_solid, p.unknown_fluid}};
    for (int e = 0; e < 4; ++e)
      if (ends[e][0] >= 0 && ends[e][1] >= 0)
        for (int c = 0; c < D; ++c)
          for (int r = 0; r < D; ++r)
            w.blocks[((q * 4 + std::size_t(e)) * D + std::size_t(c)) * D + std::size_t(r)] = at(D * ends[e][0] + r, D * ends[e][1] + c);
  }
}

template class ImplicitBarrier<2>;
template class ImplicitBarrier<3>;

}  // namespace sphfsi
