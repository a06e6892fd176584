// Kernels: normalisation, compact support, the derivative against a finite difference, and the
// pair loop's evaluation in lanes (two and four neighbours at a time) against the scalar one.
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "rhs/pair_loop.hpp"
#include "src/kernels/cubic_spline.hpp"
#include "src/kernels/wendland_c2.hpp"

using namespace sphfsi;

namespace {

/// Integral of W over the plane (D = 2) or space (D = 3) by the radial quadrature
/// int_0^2h W(r) S_D r^(D-1) dr, S_2 = 2 pi, S_3 = 4 pi (midpoint rule, fine enough).
template <class K, int D> double radial_integral(const K& kernel) {
  const int n = 200000;
  const double dr = kernel.support() / n;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * dr;
    sum += kernel.value(r) * std::pow(r, D - 1) * dr;
  }
  return sum * (D == 2 ? 2.0 * std::numbers::pi : 4.0 * std::numbers::pi);
}

/// Sum of W over a lattice of spacing dx = h/4: a discrete check of the normalisation independent
/// of the radial formula (fine enough that the lattice's own error is below 1e-3).
template <class K, int D> double lattice_sum(const K& kernel, double dx) {
  const int n = int(std::ceil(kernel.support() / dx)) + 1;
  double sum = 0.0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = (D == 3 ? -n : 0); k <= (D == 3 ? n : 0); ++k) {
        const double r = dx * std::sqrt(double(i * i + j * j + k * k));
        sum += kernel.value(r) * std::pow(dx, D);
      }
  return sum;
}

template <class K> void check_derivative(const K& kernel) {
  const double h = kernel.h, e = 1e-7 * h;
  for (double R = 0.05; R < 2.0; R += 0.0731) {
    const double r = R * h;
    const double fd = (kernel.value(r + e) - kernel.value(r - e)) / (2.0 * e);
    CHECK(kernel.derivative(r) == Approx(fd).epsilon(1e-6).margin(1e-8 * kernel.sigma / h));
  }
}

}  // namespace

TEMPLATE_TEST_CASE("kernels integrate to one", "[kernel]", CubicSpline<2>, WendlandC2<2>) {
  const TestType k(0.013);
  CHECK(radial_integral<TestType, 2>(k) == Approx(1.0).epsilon(1e-8));
  CHECK(lattice_sum<TestType, 2>(k, k.h / 4) == Approx(1.0).epsilon(1e-3));
}

TEMPLATE_TEST_CASE("kernels integrate to one in 3D", "[kernel]", CubicSpline<3>, WendlandC2<3>) {
  const TestType k(0.026);
  CHECK(radial_integral<TestType, 3>(k) == Approx(1.0).epsilon(1e-8));
  CHECK(lattice_sum<TestType, 3>(k, k.h / 4) == Approx(1.0).epsilon(1e-3));
}

TEMPLATE_TEST_CASE("kernels have compact support 2h", "[kernel]", CubicSpline<2>, CubicSpline<3>,
                   WendlandC2<2>, WendlandC2<3>) {
  const TestType k(0.5);
  CHECK(k.support() == 1.0);
  CHECK(k.value(1.0) == 0.0);
  CHECK(k.value(1.0 + 1e-12) == 0.0);
  CHECK(k.value(3.0) == 0.0);
  CHECK(k.derivative(1.0) == 0.0);
  CHECK(k.value(0.999) > 0.0);
  CHECK(k.derivative(0.999) < 0.0);
}

TEMPLATE_TEST_CASE("kernel derivative matches a finite difference", "[kernel]", CubicSpline<2>,
                   CubicSpline<3>, WendlandC2<2>, WendlandC2<3>) {
  check_derivative(TestType(0.0026));
}

TEST_CASE("cubic spline matches METHOD Eq. 12 at its knots", "[kernel]") {
  const double h = 0.01;
  const CubicSpline<2> k(h);
  const double sigma = 10.0 / (7.0 * std::numbers::pi * h * h);
  CHECK(k.value(0.0) == Approx(sigma));
  CHECK(k.value(h) == Approx(0.25 * sigma));
  CHECK(k.value(1.5 * h) == Approx(sigma / 4.0 * 0.125));
}

namespace {
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }
}  // namespace

// The pair loop evaluates several neighbours at once (rhs/pair_loop.hpp); its results are the
// scalar ones only if every lane is rounded as the scalar code rounds it.
template <class Kernel, int N> void check_kernel_lanes() {
  const Kernel k(0.0026);
  for (double R = 0.0; R < 2.3; R += 0.0137) {
    const auto r = Lanes<N>::of([&](int l) { return (l % 2 == 0 ? R + 0.1 * l : 2.3 - R) * k.h; });
    Lanes<N> W, dW;
    k.evaluate(r, W, dW);
    for (int l = 0; l < N; ++l) {
      double w, dw;
      k.evaluate(r[l], w, dw);
      CHECK(bits(W[l]) == bits(w));
      CHECK(bits(dW[l]) == bits(dw));
    }
  }
}
TEMPLATE_TEST_CASE("kernels in two and four lanes give the scalar values bit for bit", "[kernel]", CubicSpline<2>,
                   CubicSpline<3>, WendlandC2<2>, WendlandC2<3>) {
  check_kernel_lanes<TestType, 2>();
  check_kernel_lanes<TestType, 4>();
}

TEST_CASE("the pair loop's smoothing in two lanes gives the pairwise values bit for bit", "[kernel]") {
  // Three spacings as a variable-spacing scene has them, and a uniform one.
  const std::vector<Real> h = {1.3e-3, 2.6e-3, 1.3e-3, 1.625e-3};
  const PairMeanSmoothing<2, CubicSpline<2>> variable{h.data()};
  const UniformSmoothing<CubicSpline<2>> uniform{CubicSpline<2>(1.3e-3)};
  auto check = [](const auto& smoothing, Index i, Index j0, Index j1, Real r0, Real r1) {
    const Index js[2] = {j0, j1};
    const Lanes<2> h_ij = smoothing.pair_h(i, js), r = Lanes<2>::of([&](int l) { return l == 0 ? r0 : r1; });
    Lanes<2> W, dW;
    smoothing.evaluate(r, h_ij, W, dW);
    for (int l = 0; l < 2; ++l) {
      const Real h_pair = smoothing.pair_h(i, js[l]);
      Real w, dw;
      smoothing.evaluate(r[l], h_pair, w, dw);
      CHECK(bits(h_ij[l]) == bits(h_pair));
      CHECK(bits(W[l]) == bits(w));
      CHECK(bits(dW[l]) == bits(dw));
      // And it is the kernel at the pair's smoothing length (to rounding: sigma is computed
      // another way).
      const CubicSpline<2> at_pair(h_pair);
      CHECK(w == Approx(at_pair.value(r[l])).epsilon(1e-13).margin(1e-12 * at_pair.sigma));
      CHECK(dw == Approx(at_pair.derivative(r[l])).epsilon(1e-13).margin(1e-12 * at_pair.sigma / h_pair));
    }
  };
  for (Index i = 0; i < 4; ++i)
    for (Index j0 = 0; j0 < 4; ++j0)
      for (Index j1 = 0; j1 < 4; ++j1)
        for (Real R : {0.0, 0.3, 0.99, 1.0, 1.7, 2.0, 2.4}) {
          check(variable, i, j0, j1, R * h[i], (2.4 - R) * h[j1]);
          check(uniform, i, j0, j1, R * 1.3e-3, (2.4 - R) * 1.3e-3);
        }
}

namespace {
/// The geometry of pair (i, j) one pair at a time, in inside_support_lanes's operations and
/// order; nullopt outside the support.
template <int D, class Smoothing>
std::optional<PairGeom<D>> scalar_geometry(Index i, Index j, const Smoothing& kernel, const ParticleFields<D>& f) {
  PairGeom<D> g;
  g.r_ij = f.r[i] - f.r[j];
  Real d2 = g.r_ij[0] * g.r_ij[0];
  for (int c = 1; c < D; ++c) d2 += g.r_ij[c] * g.r_ij[c];
  g.h_ij = kernel.pair_h(i, j);
  if (d2 >= 4.0 * sq(g.h_ij)) return std::nullopt;
  g.d_ij = std::sqrt(d2);
  Real dW_dr;
  kernel.evaluate(g.d_ij, g.h_ij, g.W_ij, dW_dr);
  const Real a = d2 + 0.01 * (g.h_ij * g.h_ij), b = f.rho[i] + f.rho[j], q = 1.0 / (g.d_ij * a * b);
  g.inv_r2_eta2 = g.d_ij * b * q;
  g.inv_rho_sum = g.d_ij * a * q;
  g.gradW_ij = (dW_dr * a * b * q) * g.r_ij;
  return g;
}

/// Random particles in a box a few smoothing lengths wide, with their own h and density; every
/// other particle's pair with particle 0 (at the box's centre) in two lanes, in four (SSE2's
/// code), in four compiled for AVX2 where the processor has it, and one at a time.
template <int D, class Smoothing> void check_pair_geometry() {
  constexpr bool variable = !requires(Smoothing s) { s.kernel; };  // PairMeanSmoothing: per-particle h
  const int n = 61;  // 59 neighbours: the last step of two lanes and of four partly filled
  std::mt19937 gen(7);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  std::vector<Vec<D>> r(n);
  std::vector<Real> rho(n), h(n);
  const Real side = D == 2 ? 8e-3 : 6e-3;  // about a third of the others inside particle 0's support
  for (int k = 0; k < n; ++k) {
    for (int c = 0; c < D; ++c) r[k][c] = side * u(gen);
    rho[k] = 1000.0 * (0.98 + 0.04 * u(gen));
    h[k] = variable ? 1.3e-3 * (1.0 + u(gen)) : 1.3e-3;
  }
  r[0] = Vec<D>::Constant(0.5 * side);
  ParticleFields<D> f{};
  f.r = r.data();
  f.rho = rho.data();
  f.h = h.data();
  Smoothing kernel = [&] {
    if constexpr (variable) return Smoothing{h.data()};
    else return Smoothing{CubicSpline<D>(1.3e-3)};
  }();
  std::vector<Index> js;
  for (Index j = 2; j < n; ++j) js.push_back(j);
  std::vector<PairGeom<D>> expected;
  std::vector<Index> expected_j;
  for (Index j : js)
    if (auto g = scalar_geometry<D>(0, j, kernel, f)) expected.push_back(*g), expected_j.push_back(j);
  REQUIRE(expected.size() > 10);
  REQUIRE(expected.size() < js.size());  // some neighbours outside the support
  // And the scalar geometry is what its names say (to rounding).
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const PairGeom<D>& g = expected[k];
    const Index j = expected_j[k];
    CHECK(g.inv_r2_eta2 == Approx(1.0 / (g.r_ij.squaredNorm() + 0.01 * sq(g.h_ij))).epsilon(1e-14));
    CHECK(g.inv_rho_sum == Approx(1.0 / (rho[0] + rho[j])).epsilon(1e-14));
    CHECK(g.d_ij == Approx(g.r_ij.norm()).epsilon(1e-14));
  }
  auto check = [&](const char* name, auto inside_support_of) {
    INFO(name);
    std::vector<NeighborGeom<D>> inside;
    const std::size_t count = inside_support_of(inside);
    REQUIRE(count == expected.size());
    for (std::size_t k = 0; k < count; ++k) {
      const PairGeom<D>& g = inside[k].g;
      const PairGeom<D>& e = expected[k];
      CHECK(inside[k].j == expected_j[k]);
      for (int c = 0; c < D; ++c) {
        CHECK(bits(g.r_ij[c]) == bits(e.r_ij[c]));
        CHECK(bits(g.gradW_ij[c]) == bits(e.gradW_ij[c]));
      }
      CHECK(bits(g.d_ij) == bits(e.d_ij));
      CHECK(bits(g.h_ij) == bits(e.h_ij));
      CHECK(bits(g.W_ij) == bits(e.W_ij));
      CHECK(bits(g.inv_rho_sum) == bits(e.inv_rho_sum));
      CHECK(bits(g.inv_r2_eta2) == bits(e.inv_r2_eta2));
    }
  };
  const Index* first = js.data();
  const auto m = std::ptrdiff_t(js.size());
  check("two lanes", [&](auto& inside) { return inside_support_lanes<D, 2>(0, first, m, kernel, f, inside); });
  check("four lanes, SSE2", [&](auto& inside) { return inside_support_lanes<D, 4>(0, first, m, kernel, f, inside); });
  check("the dispatched width", [&](auto& inside) { return inside_support<D>(0, first, m, kernel, f, inside); });
#if defined(__x86_64__)
  if (has_avx2())
    check("four lanes, AVX2", [&](auto& inside) { return inside_support_avx2<D>(0, first, m, kernel, f, inside); });
  else
    WARN("this processor has no AVX2: its four-lane code was not run");
#endif
}
}  // namespace

TEST_CASE("the pair geometry in two and four lanes is the scalar one bit for bit", "[kernel]") {
  check_pair_geometry<2, UniformSmoothing<CubicSpline<2>>>();
  check_pair_geometry<2, PairMeanSmoothing<2, CubicSpline<2>>>();
  check_pair_geometry<3, UniformSmoothing<CubicSpline<3>>>();
  check_pair_geometry<3, PairMeanSmoothing<3, CubicSpline<3>>>();
}
