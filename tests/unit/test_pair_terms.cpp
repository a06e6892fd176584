// Each pair term of the fluid against its formula in METHOD.md, on two particles: the rates
// the right-hand side gives with that term alone are recomputed here from the equation, with
// the cubic spline of Eq. 12 written out again. A wrong sign, a factor 2 or a wrong pair mean
// in any of them fails its check. The fluid's pass always has the pressure force; the other
// terms' accelerations are what is left beside it.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "rhs/sph_rhs.hpp"

using namespace sphfsi;

namespace {

constexpr double DX = 0.01, H = 1.3 * DX, RHO0 = 1000.0, C0 = 20.0, MU = 1e-3, ALPHA = 0.3, EPS = 0.5;
const Vec<2> RI(0.0, 0.0), RJ(0.6 * DX, 0.8 * DX);  // |r_ij| = dx, q = 0.77
constexpr double RHOI = 1010.0, RHOJ = 1003.0, M = RHO0 * DX * DX;

/// The cubic spline of Eq. 12 in 2D and its radial derivative.
double spline(double r) {
  const double q = r / H, sigma = 10.0 / (7.0 * std::numbers::pi * H * H);
  return q < 1.0 ? sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q) : q < 2.0 ? sigma * 0.25 * std::pow(2.0 - q, 3) : 0.0;
}
double spline_derivative(double r) {
  const double q = r / H, sigma = 10.0 / (7.0 * std::numbers::pi * H * H);
  return q < 1.0 ? sigma / H * (-3.0 * q + 2.25 * q * q) : q < 2.0 ? -sigma / H * 0.75 * std::pow(2.0 - q, 2) : 0.0;
}

struct Rates {
  Vec<2> position_rate, acceleration;
  double density_rate;
  double pressure_i, pressure_j;
};

/// The rates of particle i with one term on, the particles moving at v_i and v_j; j a fluid
/// particle or, with kind_j = wall, a wall particle (at rest), the walls' viscosity wall_alpha.
Rates rates_with(Term term, const Vec<2>& vi, const Vec<2>& vj, Kind kind_j = Kind::fluid, double wall_alpha = ALPHA) {
  Scene<2> s;
  s.case_name = "two particles";
  s.bodies = {"water"};
  s.spacing = DX;
  s.fluid = {RHO0, C0, MU};
  s.options.smoothing_length = H;
  s.options.alpha = ALPHA;
  s.options.wall_alpha = wall_alpha;
  s.options.xsph_epsilon = EPS;
  s.options.neighbor_skin = 0.1 * DX;
  s.terms = {term};
  s.particles.add(RI, M, RHOI, Kind::fluid, 0);
  s.particles.add(RJ, M, RHOJ, kind_j, 0);
  s.particles.velocity = {vi, vj};
  s.n_moving = s.solid_begin = s.clamp_begin = kind_j == Kind::fluid ? 2 : 1;
  s.domain_min = Vec<2>(-5 * DX, -5 * DX);
  s.domain_max = Vec<2>(5 * DX, 5 * DX);
  SphRhs<2> rhs(s);
  std::vector<Real> y(rhs.size()), ydot(rhs.size());
  rhs.initial_state(y.data());
  rhs.rhs(0.0, y.data(), ydot.data());
  const auto& L = rhs.layout();
  return {L.position(ydot.data(), 0), L.velocity(ydot.data(), 0), L.density(ydot.data(), 0), rhs.pressures()[0], rhs.pressures()[1]};
}

const Vec<2> R_IJ = RI - RJ;
const double R = R_IJ.norm();
const Vec<2> GRAD_W = spline_derivative(R) / R * R_IJ;  // grad_i W(r_i - r_j)
// v_i - v_j . r_ij < 0: the pair approaches.
const Vec<2> VI(0.3, 0.4), VJ(-0.2, -0.1);

/// Eq. 19's first sum with Eq. 20's pressures.
Vec<2> pressure_acceleration() {
  const double Pi = C0 * C0 * (RHOI - RHO0), Pj = C0 * C0 * (RHOJ - RHO0);
  return -M * (Pi / (RHOI * RHOI) + Pj / (RHOJ * RHOJ)) * GRAD_W;
}
/// What a term adds to particle i's acceleration beside the pressure force.
Vec<2> beside_pressure(const Rates& r) { return r.acceleration - pressure_acceleration(); }

}  // namespace

TEST_CASE("two particles: the equation of state (Eq. 20) and the pressure force (Eq. 19)", "[sph][terms]") {
  const Rates r = rates_with(Term::pressure_force, VI, VJ);
  CHECK(r.pressure_i == Approx(C0 * C0 * (RHOI - RHO0)));
  CHECK(r.pressure_j == Approx(C0 * C0 * (RHOJ - RHO0)));
  const Vec<2> expected = pressure_acceleration();
  CHECK(expected.dot(R_IJ) > 0.0);  // both compressed: they push apart
  CHECK((r.acceleration - expected).norm() == Approx(0.0).margin(1e-12 * expected.norm()));
  CHECK(r.position_rate == VI);  // no XSPH: particles move with their velocity
}

TEST_CASE("two particles: continuity (Eq. 18)", "[sph][terms]") {
  const Rates r = rates_with(Term::continuity, VI, VJ);
  const double expected = RHOI * M / RHOJ * (VI - VJ).dot(GRAD_W);
  CHECK(expected > 0.0);  // approaching: the density rises
  CHECK(r.density_rate == Approx(expected).epsilon(1e-12));
  CHECK(beside_pressure(r).norm() == Approx(0.0).margin(1e-12 * r.acceleration.norm()));
}

TEST_CASE("two particles: laminar viscosity (Eq. 19, second sum)", "[sph][terms]") {
  const Rates r = rates_with(Term::laminar_viscosity, VI, VJ);
  const double eta2 = 0.01 * H * H;
  const Vec<2> expected = 4.0 * M * (MU + MU) * R_IJ.dot(GRAD_W) / (std::pow(RHOI + RHOJ, 2) * (R * R + eta2)) * (VI - VJ);
  CHECK(expected.dot(VI - VJ) < 0.0);  // it slows the relative motion
  CHECK((beside_pressure(r) - expected).norm() == Approx(0.0).margin(1e-9 * expected.norm()));
}

TEST_CASE("two particles: Monaghan's artificial viscosity (Eq. 22), approaching pairs only", "[sph][terms]") {
  const double eta2 = 0.01 * H * H, rho_bar = 0.5 * (RHOI + RHOJ);
  const double mu_ij = H * (VI - VJ).dot(R_IJ) / (R * R + eta2);
  REQUIRE(mu_ij < 0.0);
  const double Pi = -ALPHA * C0 * mu_ij / rho_bar;
  const Vec<2> expected = -M * Pi * GRAD_W;
  const Rates approaching = rates_with(Term::artificial_viscosity, VI, VJ);
  CHECK((beside_pressure(approaching) - expected).norm() == Approx(0.0).margin(1e-9 * expected.norm()));
  CHECK(expected.dot(VI - VJ) < 0.0);  // it slows the approach
  const Rates receding = rates_with(Term::artificial_viscosity, VJ, VI);
  CHECK(beside_pressure(receding).norm() == Approx(0.0).margin(1e-12 * receding.acceleration.norm()));
}

TEST_CASE("a fluid-wall pair's artificial viscosity takes wall_alpha", "[sph][terms]") {
  // The wall particle at rest: its Pi_ij with alpha replaced by wall_alpha (the paper's default
  // is alpha; 0 lets the fluid slip). A fluid pair is not affected by wall_alpha.
  const Vec<2> rest = Vec<2>::Zero();
  const double eta2 = 0.01 * H * H, rho_bar = 0.5 * (RHOI + RHOJ);
  const double mu_ij = H * VI.dot(R_IJ) / (R * R + eta2);
  REQUIRE(mu_ij < 0.0);
  const Vec<2> pressure_only = rates_with(Term::pressure_force, VI, rest, Kind::wall).acceleration;
  for (const double wall_alpha : {ALPHA, 0.5 * ALPHA, 0.0}) {
    INFO(wall_alpha);
    const Vec<2> expected = M * wall_alpha * C0 * mu_ij / rho_bar * GRAD_W;
    const Vec<2> viscous = rates_with(Term::artificial_viscosity, VI, rest, Kind::wall, wall_alpha).acceleration - pressure_only;
    CHECK((viscous - expected).norm() == Approx(0.0).margin(1e-9 * std::abs(ALPHA * C0 * mu_ij / rho_bar * M) * GRAD_W.norm()));
  }
  const Rates fluid_pair = rates_with(Term::artificial_viscosity, VI, VJ, Kind::fluid, 0.0);
  const Rates fluid_pair_alpha = rates_with(Term::artificial_viscosity, VI, VJ, Kind::fluid, ALPHA);
  CHECK(fluid_pair.acceleration == fluid_pair_alpha.acceleration);
}

TEST_CASE("two particles: XSPH (Eq. 41)", "[sph][terms]") {
  const Rates r = rates_with(Term::xsph, VI, VJ);
  const Vec<2> expected = VI - EPS * M / (0.5 * (RHOI + RHOJ)) * spline(R) * (VI - VJ);
  CHECK((r.position_rate - expected).norm() == Approx(0.0).margin(1e-12 * VI.norm()));
  CHECK(r.position_rate != VI);
}
