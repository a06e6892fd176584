// Kernels: normalisation, compact support, the derivative against a finite difference, and the
// pair loop's two-lane evaluation against the scalar one.
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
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

// The pair loop evaluates two neighbours at once (rhs/pair_loop.hpp); its results are the
// scalar ones only if every lane is rounded as the scalar code rounds it.
TEMPLATE_TEST_CASE("kernels in two lanes give the scalar values bit for bit", "[kernel]", CubicSpline<2>,
                   CubicSpline<3>, WendlandC2<2>, WendlandC2<3>) {
  const TestType k(0.0026);
  for (double R = 0.0; R < 2.3; R += 0.0137) {
    const Array2 r(R * k.h, (2.3 - R) * k.h);
    Array2 W, dW;
    k.evaluate(r, W, dW);
    for (int l = 0; l < 2; ++l) {
      double w, dw;
      k.evaluate(r[l], w, dw);
      CHECK(bits(W[l]) == bits(w));
      CHECK(bits(dW[l]) == bits(dw));
    }
  }
}

TEST_CASE("the pair loop's smoothing in two lanes gives the pairwise values bit for bit", "[kernel]") {
  // Three spacings as a variable-spacing scene has them, and a uniform one.
  const std::vector<Real> h = {1.3e-3, 2.6e-3, 1.3e-3, 1.625e-3};
  const PairMeanSmoothing<2, CubicSpline<2>> variable{h.data()};
  const UniformSmoothing<CubicSpline<2>> uniform{CubicSpline<2>(1.3e-3)};
  auto check = [](const auto& smoothing, Index i, Index j0, Index j1, Real r0, Real r1) {
    const Index js[2] = {j0, j1};
    const Array2 h_ij = smoothing.pair_h(i, js), r(r0, r1);
    Array2 W, dW;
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
