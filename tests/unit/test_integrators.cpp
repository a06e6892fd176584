// Integrators reach their order of accuracy on an ODE with a known solution.
#include <catch2/catch.hpp>
#include <cmath>

#include "integrators/arkode_erk.hpp"
#include "integrators/integrator.hpp"

using namespace sphfsi;

namespace {

/// Harmonic oscillator x'' = -w^2 x, y = (x, v): x = cos(w t), v = -w sin(w t).
struct Oscillator final : OdeSystem {
  double w = 2.0;
  std::size_t size() const override { return 2; }
  void rhs(Real, const Real* y, Real* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -w * w * y[0];
  }
  Real max_stable_step(Real, const Real*) override { return 0.5 / w; }
  void component_scales(Real* s) const override { s[0] = 1.0, s[1] = w; }
};

double final_error(const std::string& spec, double dt, double t_end) {
  Oscillator ode;
  IntegratorSettings s;
  s.spec = spec;
  s.fixed_step = dt;
  auto integrator = make_integrator(s);
  std::vector<Real> y = {1.0, 0.0};
  integrator->initialize(ode, 0.0, y.data());
  // Several output times, one of them off the step lattice.
  for (double t : {0.3 * t_end, 0.5 * t_end + 0.37 * dt, t_end}) integrator->advance_to(t);
  REQUIRE(integrator->time() == t_end);
  return std::hypot(y[0] - std::cos(ode.w * t_end), (y[1] + ode.w * std::sin(ode.w * t_end)) / ode.w);
}

double observed_order(const std::string& spec, double dt) {
  const double e1 = final_error(spec, dt, 2.0), e2 = final_error(spec, dt / 2, 2.0);
  return std::log2(e1 / e2);
}

}  // namespace

TEST_CASE("predictor-corrector is second order", "[integrator]") {
  CHECK(observed_order("pc", 0.01) == Approx(2.0).margin(0.1));
}

TEST_CASE("ERK tables reach their order at fixed steps", "[integrator]") {
  const std::pair<const char*, int> tables[] = {{"ARKODE_HEUN_EULER_2_1_2", 2},
                                                {"ARKODE_BOGACKI_SHAMPINE_4_2_3", 3},
                                                {"ARKODE_ARK436L2SA_ERK_6_3_4", 4},
                                                {"ARKODE_DORMAND_PRINCE_7_4_5", 5},
                                                {"ARKODE_VERNER_8_5_6", 6}};
  for (const auto& [name, q] : tables) {
    INFO(name);
    const double dt = q >= 5 ? 0.05 : 0.02;
    CHECK(observed_order(std::string("erk:") + name, dt) == Approx(q).margin(0.25));
  }
}

TEST_CASE("adaptive ERK meets its tolerance", "[integrator]") {
  for (double rtol : {1e-5, 1e-8}) {
    Oscillator ode;
    IntegratorSettings s;
    s.spec = "erk:ARKODE_DORMAND_PRINCE_7_4_5";
    s.rtol = rtol;
    s.atol = rtol;
    auto integrator = make_integrator(s);
    std::vector<Real> y = {1.0, 0.0};
    integrator->initialize(ode, 0.0, y.data());
    integrator->advance_to(2.0);
    const double err = std::abs(y[0] - std::cos(4.0));
    CHECK(err < 100 * rtol);
    const IntegratorStats st = integrator->stats();
    CHECK(st.steps > 0);
    CHECK(st.rhs_evaluations >= 6 * st.steps);
  }
}

TEST_CASE("unknown integrators and tables are input errors", "[integrator]") {
  IntegratorSettings s;
  s.spec = "rk4";
  CHECK_THROWS_AS(make_integrator(s), InputError);
  s.spec = "erk:ARKODE_NO_SUCH_TABLE";
  CHECK_THROWS_AS(make_integrator(s), InputError);
}
