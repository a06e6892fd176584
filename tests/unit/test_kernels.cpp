#include <catch2/catch.hpp>
#include "src/kernels/cubic_spline.hpp"
TEST_CASE("placeholder compile") { REQUIRE(sphfsi::CubicSpline<2>(1.0).value(3.0) == 0.0); }
