// Neighbour search against brute force, 2D and 3D, and the Verlet list's validity with a skin.
#include <catch2/catch.hpp>
#include <omp.h>
#include <random>
#include <set>

#include "src/neighbors/neighbor_list.hpp"

using namespace sphfsi;

namespace {

template <int D> std::vector<Vec<D>> random_points(int n, double size, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, size);
  std::vector<Vec<D>> r(n);
  for (auto& x : r)
    for (int d = 0; d < D; ++d) x[d] = u(gen);
  return r;
}

/// Every pair within `wanted` is listed and none beyond `bound`; pairs of two fixed particles
/// are left out.
template <int D>
void check_against_brute_force(const NeighborList<D>& list, const std::vector<Vec<D>>& r, Index n_moving,
                               double wanted, double bound) {
  const Index n = Index(r.size());
  for (Index i = 0; i < n; ++i) {
    std::set<Index> listed(list.begin(i), list.end(i));
    REQUIRE(std::is_sorted(list.begin(i), list.end(i)));
    // The upper half (each pair once, for the symmetric sweep) starts at the first higher index.
    REQUIRE((list.higher(i) >= list.begin(i) && list.higher(i) <= list.end(i)));
    for (const Index* p = list.begin(i); p != list.end(i); ++p) REQUIRE((*p > i) == (p >= list.higher(i)));
    for (Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const double d = (r[i] - r[j]).norm();
      const bool in_range = d < wanted && (i < n_moving || j < n_moving);
      if (in_range) REQUIRE(listed.count(j) == 1);
      if (listed.count(j)) {
        REQUIRE(d < bound);
        REQUIRE((i < n_moving || j < n_moving));
      }
    }
  }
}

template <int D> void neighbor_test(unsigned seed) {
  const double size = 1.0, cutoff = 0.12, skin = 0.02;
  auto r = random_points<D>(D == 2 ? 1500 : 2500, size, seed);
  const Index n_moving = Index(r.size()) * 2 / 3;
  NeighborList<D> list(Vec<D>::Zero(), Vec<D>::Constant(size), cutoff, skin);
  list.update(r, n_moving);
  check_against_brute_force(list, r, n_moving, cutoff + skin, cutoff + skin);

  // Moves smaller than skin/2 keep the list (it must still hold every pair within the cutoff);
  // a larger move rebuilds it.
  std::mt19937 gen(seed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Index i = 0; i < n_moving; ++i) {
    Vec<D> step;
    for (int d = 0; d < D; ++d) step[d] = u(gen);
    r[i] += 0.49 * skin / std::sqrt(double(D)) * step.normalized() * std::abs(u(gen));
    for (int d = 0; d < D; ++d) r[i][d] = std::clamp(r[i][d], 0.0, size);
  }
  REQUIRE_FALSE(list.update(r, n_moving));
  // Each of a pair moved less than skin/2: every pair now within the cutoff was within
  // cutoff + skin at the build.
  check_against_brute_force(list, r, n_moving, cutoff, cutoff + 2 * skin);
  r[0][0] = std::min(size, r[0][0] + skin);
  REQUIRE(list.update(r, n_moving));
  check_against_brute_force(list, r, n_moving, cutoff + skin, cutoff + skin);
}

}  // namespace

TEST_CASE("neighbour list matches brute force in 2D", "[neighbors]") { neighbor_test<2>(7); }
TEST_CASE("neighbour list matches brute force in 3D", "[neighbors]") { neighbor_test<3>(11); }

TEST_CASE("the neighbour list does not depend on the thread count", "[neighbors]") {
  // ctest runs the unit tests on one thread; the build's per-thread blocks are checked here.
  const auto r = random_points<2>(3000, 1.0, 13);
  const Index n_moving = 2000;
  auto listed = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    NeighborList<2> list(Vec<2>::Zero(), Vec<2>::Ones(), 0.05, 0.01);
    list.build(r, n_moving);
    omp_set_num_threads(before);
    check_against_brute_force(list, r, n_moving, 0.06, 0.06);
    std::vector<std::vector<Index>> lists;
    for (Index i = 0; i < Index(r.size()); ++i) lists.emplace_back(list.begin(i), list.end(i));
    return lists;
  };
  const auto one = listed(1);
  CHECK(listed(2) == one);
  CHECK(listed(3) == one);
}

TEST_CASE("a particle outside the domain is reported", "[neighbors]") {
  std::vector<Vec<2>> r = {Vec<2>(0.5, 0.5), Vec<2>(1.5, 0.5)};
  NeighborList<2> list(Vec<2>::Zero(), Vec<2>::Ones(), 0.1, 0.01);
  REQUIRE_THROWS_AS(list.update(r, 2), DivergenceError);
  r[1] = Vec<2>(std::nan(""), 0.5);
  REQUIRE_THROWS_AS(list.update(r, 2), DivergenceError);
}
