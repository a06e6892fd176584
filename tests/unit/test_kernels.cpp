// Kernels: normalisation, compact support and the derivative against a finite difference.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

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
