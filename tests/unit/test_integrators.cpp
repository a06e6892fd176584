// Integrators reach their order of accuracy on an ODE with a known solution.
#include <catch2/catch.hpp>
#include <nvector/nvector_serial.h>
#include <omp.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <utility>

#include "integrators/arkode_erk.hpp"
#include "integrators/integrator.hpp"
#include "integrators/threaded_nvector.hpp"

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
  Kinematics kinematics() const override { return {{{0, 1}}, {{1, 2}}, {}}; }
  std::vector<Real> start() const { return {1.0, 0.0}; }
  double energy(const Real* y) const { return y[0] * y[0] + y[1] * y[1] / (w * w); }
};

double final_error(const std::string& spec, double dt, double t_end, int verlet_steps = 40) {
  Oscillator ode;
  IntegratorSettings s;
  s.spec = spec;
  s.fixed_step = dt;
  s.verlet_steps = verlet_steps;
  auto integrator = make_integrator(s);
  std::vector<Real> y = {1.0, 0.0};
  integrator->initialize(ode, 0.0, y.data());
  // Several output times, one of them off the step lattice.
  for (double t : {0.3 * t_end, 0.5 * t_end + 0.37 * dt, t_end}) integrator->advance_to(t);
  REQUIRE(integrator->time() == t_end);
  return std::hypot(y[0] - std::cos(ode.w * t_end), (y[1] + ode.w * std::sin(ode.w * t_end)) / ode.w);
}

double observed_order(const std::string& spec, double dt, int verlet_steps = 40) {
  const double e1 = final_error(spec, dt, 2.0, verlet_steps), e2 = final_error(spec, dt / 2, 2.0, verlet_steps);
  return std::log2(e1 / e2);
}

/// Two oscillators, a fast stiff one (w_fast) and a slow one (w_slow), coupled by a weak spring
/// k: the fast part is the stiff oscillator's own spring, the slow part the rest. Exact solution
/// from a reference run at a tiny single-rate step.
struct SplitOscillators final : OdeSystem {
  double w_fast = 50.0, w_slow = 1.0, k = 0.5;
  bool declares_fast_components = false;  // else the default: all of y sub-stepped
  bool declares_kinematics = false;       // which components are positions and velocities
  std::size_t size() const override { return 4; }  // (x_fast, v_fast, x_slow, v_slow)
  Kinematics kinematics() const override {
    if (!declares_kinematics) return {};
    return {{{0, 1}, {2, 3}}, {{1, 2}, {3, 4}}, {}};
  }
  ComponentRanges fast_components() const override {
    return declares_fast_components ? ComponentRanges{{0, 2}} : all_components();
  }
  void rhs(Real t, const Real* y, Real* ydot) override {
    Real f[4], s[4];
    rhs_fast(t, y, f);
    rhs_slow(t, y, s);
    for (int c = 0; c < 4; ++c) ydot[c] = f[c] + s[c];
  }
  bool has_fast_part() const override { return true; }
  void rhs_fast(Real, const Real* y, Real* ydot) override {
    ydot[0] = y[1], ydot[1] = -w_fast * w_fast * y[0], ydot[2] = 0.0, ydot[3] = 0.0;
  }
  void rhs_slow(Real, const Real* y, Real* ydot) override {
    ydot[0] = 0.0, ydot[1] = -k * (y[0] - y[2]), ydot[2] = y[3], ydot[3] = -w_slow * w_slow * y[2] - k * (y[2] - y[0]);
  }
  Real max_stable_step(Real, const Real*) override { return 0.5 / w_fast; }
  Real max_slow_step(Real, const Real*) override { return 0.5 / w_slow; }
  // The sub-step limit differs from the whole system's, so a test can tell which one counts.
  Real max_fast_step(Real, const Real*) override { return 0.4 / w_fast; }
  void component_scales(Real* s) const override { s[0] = s[2] = 1.0, s[1] = w_fast, s[3] = w_slow; }
};

std::vector<Real> split_run(double dt, int substeps, double t_end = 1.0, bool declares_fast_components = false,
                            const std::string& spec = "pc", IntegratorStats* stats = nullptr) {
  SplitOscillators ode;
  ode.declares_fast_components = declares_fast_components;
  ode.declares_kinematics = spec == "kdk2";
  auto integrator = make_integrator({spec, dt, substeps});
  std::vector<Real> y = {0.0, 0.0, 1.0, 0.0};
  integrator->initialize(ode, 0.0, y.data());
  integrator->advance_to(t_end);
  if (stats) *stats = integrator->stats();
  return y;
}

double distance(const std::vector<Real>& a, const std::vector<Real>& b) {
  double d = 0.0;
  for (std::size_t c = 0; c < a.size(); ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

}  // namespace

TEST_CASE("multi-rate pc: stable beyond the fast limit, second order in the slow step", "[integrator]") {
  const auto exact = split_run(1e-5, 1);
  // dt = 0.1 is 5 times the fast part's stability limit (2 / w_fast): single-rate blows up ...
  CHECK(!(distance(split_run(0.1, 1), exact) < 1.0));
  // ... sub-cycled it is stable, and its error falls as dt^2 (sub-steps of 1e-3 keep the fast
  // part's own error out of the way).
  const double e1 = distance(split_run(0.1, 100), exact), e2 = distance(split_run(0.05, 50), exact);
  CHECK(e1 < 1e-2);
  CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.3));
  // substeps = 0: as many as the fast part's sub-step limit needs (ceil(0.1 / 0.008) = 13, not
  // the whole system's ceil(0.1 / 0.01) = 10), the same answer.
  CHECK(distance(split_run(0.1, 0), split_run(0.1, 13)) == 0.0);
  CHECK(distance(split_run(0.1, 0), split_run(0.1, 10)) > 0.0);
  // Sub-stepping only the fast part's components, the slow oscillator taking the held slow
  // rate's increments alone, is the same computation to the last bit.
  CHECK(split_run(0.1, 10, 1.0, true) == split_run(0.1, 10, 1.0, false));
  CHECK(split_run(0.05, 3, 1.0, true) == split_run(0.05, 3, 1.0, false));
}

TEST_CASE("multi-rate with a fixed number of sub-steps: no sub-step beyond the stable step", "[integrator]") {
  // The slow limit (0.5) is 50 stable steps (0.01): two sub-steps of a step at the slow limit
  // would leave the fast oscillator's limit and grow. At dt = auto the step is at most two
  // stable steps, and the fast oscillator stays bounded; substeps = 0 takes as many as needed.
  for (const char* spec : {"pc", "kdk2"}) {  // dual sub-steps as kdk2 does (it needs a scene with fluid)
    INFO(spec);
    IntegratorStats stats;
    const auto y = split_run(0.0, 2, 1.0, false, spec, &stats);
    CHECK(stats.steps >= 50);
    CHECK(stats.last_step <= 2 * 0.01 * (1.0 + 1e-12));
    CHECK(std::abs(y[0]) < 1.0);
    CHECK(std::abs(y[2]) <= 1.0 + 1e-6);
  }
  IntegratorStats automatic;
  split_run(0.0, 0, 1.0, false, "pc", &automatic);
  CHECK(automatic.steps == 2);  // 0.5 a step, ceil(0.5 / 0.008) = 63 sub-steps each
}

TEST_CASE("MRI: stable beyond the fast limit, its coupling's order in the slow step", "[integrator]") {
  const auto exact = split_run(1e-5, 1);
  for (const auto& [coupling, q] : {std::pair{"ARKODE_MIS_KW3", 3}, {"ARKODE_MRI_GARK_ERK33a", 3}, {"ARKODE_MRI_GARK_ERK45a", 4}}) {
    INFO(coupling);
    const std::string spec = std::string("mri:") + coupling;
    // A slow step of 0.1, 5 times the fast part's stability limit (2 / w_fast), is stable, and
    // from 0.05 to 0.025 the error falls as dt^q, the slow part's order (the fast steps a fixed
    // fraction of the slow one: 10 per stage interval).
    IntegratorStats st;
    CHECK(distance(split_run(0.1, 10, 1.0, true, spec, &st), exact) < 1e-3);
    const double e1 = distance(split_run(0.05, 10, 1.0, true, spec), exact);
    const double e2 = distance(split_run(0.025, 10, 1.0, true, spec), exact);
    CHECK(std::log2(e1 / e2) == Approx(q).margin(0.2));
    // The fast part's evaluations: 10 fast steps in each of the coupling's stage intervals, a
    // stage per evaluation, and at most one more a slow step and one at the start: MRIStep's
    // rate of the whole system at a step's start (ARK_FULLRHS_START).
    const long intervals = q == 3 ? 3 : 5, inner_stages = q == 3 ? 3 : 4;  // Zonneveld's fifth stage left out
    CHECK(st.steps == 10);
    CHECK(st.fast_evaluations >= st.steps * intervals * 10 * inner_stages);
    CHECK(st.fast_evaluations <= st.steps * (intervals * 10 * inner_stages + 1) + 1);
    // The same whether the fast part's rate is zero off its components by itself (all of y
    // declared fast) or the integrator sets it so (its components declared).
    CHECK(distance(split_run(0.1, 10, 1.0, true, spec), split_run(0.1, 10, 1.0, false, spec)) < 1e-13);
  }
  // substeps = 0: per stage interval (0.1 / 3) as many fast steps as the sub-step limit 0.008
  // needs, ceil(4.17) = 5.
  const std::string erk33 = "mri:ARKODE_MRI_GARK_ERK33a";
  CHECK(split_run(0.1, 0, 1.0, true, erk33) == split_run(0.1, 5, 1.0, true, erk33));
  CHECK(split_run(0.1, 0, 1.0, true, erk33) != split_run(0.1, 4, 1.0, true, erk33));
  // Output times off the slow step's lattice: a shortened step to each, then back on the lattice.
  SplitOscillators ode;
  auto mri = make_integrator({erk33, 0.1, 5});
  std::vector<Real> y = {0.0, 0.0, 1.0, 0.0};
  mri->initialize(ode, 0.0, y.data());
  for (double t : {0.25, 0.5, 1.0}) mri->advance_to(t);
  CHECK(mri->time() == 1.0);
  CHECK(mri->stats().steps == 11);  // 0.1, 0.2, 0.25 | 0.3, 0.4, 0.5 | 0.6, ..., 1.0
  CHECK(distance(y, split_run(0.1, 5, 1.0, true, erk33)) < 1e-3);
}

TEST_CASE("MRI: bad settings are input errors", "[integrator]") {
  CHECK_THROWS_AS(make_integrator({"mri:ARKODE_MRI_GARK_IRK21a", 0.1, 1}), InputError);  // implicit
  CHECK_THROWS_AS(make_integrator({"mri:ARKODE_MRI_GARK_ERK33a", 0.0, 1}), InputError);  // needs a fixed slow step
  Oscillator single;  // no fast part
  std::vector<Real> y = {1.0, 0.0};
  auto mri = make_integrator({"mri:ARKODE_MRI_GARK_ERK33a", 0.1, 1});
  CHECK_THROWS_AS(mri->initialize(single, 0.0, y.data()), InputError);
}

/// The oscillator with a copy c of its position as a third field, which the stage hook
/// recomputes (as density summation recomputes densities) and the acceleration reads:
/// v' = -w^2 c, c' = 0. With the hook at every stage and step, an integrator follows the plain
/// oscillator to the bit; without it c keeps x(0) and the motion is another.
struct RecomputedCopy final : OdeSystem {
  double w = 2.0;
  long finished = 0;
  std::size_t size() const override { return 3; }
  void rhs(Real, const Real* y, Real* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -w * w * y[2];
    ydot[2] = 0.0;
  }
  Real max_stable_step(Real, const Real*) override { return 0.5 / w; }
  void component_scales(Real* s) const override { s[0] = s[2] = 1.0, s[1] = w; }
  Kinematics kinematics() const override { return {{{0, 1}}, {{1, 2}}, {}}; }
  bool finishes_stages() const override { return true; }
  void finish_stage(Real, Real* y) override {
    y[2] = y[0];
    ++finished;
  }
};

TEST_CASE("the stage hook: every integrator recomputes a field at each stage and step before f reads it", "[integrator]") {
  for (const char* spec : {"pc", "kdk2", "symplectic", "erk:ARKODE_HEUN_EULER_2_1_2", "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3",
                           "erk:RDPK3SpFSAL35"}) {
    INFO(spec);
    IntegratorSettings s;
    s.spec = spec;
    s.fixed_step = 0.05;
    Oscillator plain;
    RecomputedCopy copy;
    std::vector<Real> a = {1.0, 0.0}, b = {1.0, 0.0, 1.0};
    auto ia = make_integrator(s), ib = make_integrator(s);
    ia->initialize(plain, 0.0, a.data());
    ib->initialize(copy, 0.0, b.data());
    ia->advance_to(1.0);
    ib->advance_to(1.0);
    CHECK((b[0] == a[0] && b[1] == a[1] && b[2] == b[0]));
    CHECK(copy.finished >= 20);  // at least once a step
  }
  // Adaptive: other norms, so other steps than the plain oscillator's; the hook's field still
  // follows the position, and the solution its accuracy.
  IntegratorSettings s;
  s.spec = "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3";
  s.rtol = 1e-8;
  s.atol = 1e-10;
  RecomputedCopy copy;
  std::vector<Real> y = {1.0, 0.0, 1.0};
  auto integrator = make_integrator(s);
  integrator->initialize(copy, 0.0, y.data());
  integrator->advance_to(1.0);
  CHECK(y[2] == y[0]);
  CHECK(std::abs(y[0] - std::cos(2.0)) < 1e-6);
}

TEST_CASE("predictor-corrector is second order", "[integrator]") {
  CHECK(observed_order("pc", 0.01) == Approx(2.0).margin(0.1));
}

TEST_CASE("ERK tables reach their order at fixed steps", "[integrator]") {
  const std::pair<const char*, int> tables[] = {{"ARKODE_HEUN_EULER_2_1_2", 2},
                                                {"ARKODE_BOGACKI_SHAMPINE_4_2_3", 3},
                                                {"ARKODE_ARK436L2SA_ERK_6_3_4", 4},
                                                {"ARKODE_DORMAND_PRINCE_7_4_5", 5},
                                                {"ARKODE_VERNER_8_5_6", 6},
                                                // Built from their low-storage coefficients.
                                                {"CarpenterKennedy2N54", 4},
                                                {"RDPK3SpFSAL35", 3}};
  for (const auto& [name, q] : tables) {
    INFO(name);
    const double dt = q >= 5 ? 0.05 : 0.02;
    CHECK(observed_order(std::string("erk:") + name, dt) == Approx(q).margin(0.25));
  }
}

TEST_CASE("adaptive ERK meets its tolerance", "[integrator]") {
  // RDPK3SpFSAL35: catches an embedding built wrong from its low-storage weights (the error
  // estimate would not shrink with the step, and the tolerance would not be met).
  for (const auto& [table, rtol] : std::vector<std::pair<std::string, double>>{
           {"ARKODE_DORMAND_PRINCE_7_4_5", 1e-5}, {"ARKODE_DORMAND_PRINCE_7_4_5", 1e-8}, {"RDPK3SpFSAL35", 1e-6}}) {
    INFO(table << " " << rtol);
    Oscillator ode;
    IntegratorSettings s;
    s.spec = "erk:" + table;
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
    CHECK(st.rhs_evaluations >= 5 * st.steps);
  }
}

TEST_CASE("unknown integrators and tables are input errors", "[integrator]") {
  IntegratorSettings s;
  s.spec = "rk4";
  CHECK_THROWS_AS(make_integrator(s), InputError);
  s.spec = "erk:ARKODE_NO_SUCH_TABLE";
  CHECK_THROWS_AS(make_integrator(s), InputError);
  s.spec = "erk:CarpenterKennedy2N54";  // no embedded method: fixed steps only
  CHECK_THROWS_WITH(make_integrator(s), Catch::Contains("CarpenterKennedy2N54") && Catch::Contains("fixed dt"));
  s.spec = "verlet";
  s.verlet_steps = 0;
  CHECK_THROWS_WITH(make_integrator(s), Catch::Contains("verlet_steps = 0"));
}

TEST_CASE("threaded vector operations: as the serial ones compute them, whatever the thread count", "[integrator]") {
  // Lengths below and above the parallel threshold, and not a multiple of the sum's blocks.
  for (sunindextype n : {sunindextype(7), sunindextype(100003)}) {
    INFO("length " << n);
    SUNContext context = nullptr;
    REQUIRE(SUNContext_Create(nullptr, &context) == 0);
    std::mt19937 gen{static_cast<unsigned>(n)};
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    N_Vector serial[2], threaded[2];
    for (int v = 0; v < 2; ++v) {
      serial[v] = N_VNew_Serial(n, context);
      for (sunindextype k = 0; k < n; ++k) NV_Ith_S(serial[v], k) = u(gen);
      threaded[v] = N_VClone(serial[v]);
      use_threaded_operations(threaded[v]);
      N_VScale(1.0, serial[v], threaded[v]);  // the same numbers
    }
    N_Vector out_s = N_VClone(serial[0]), out_t = N_VClone(threaded[0]);  // the clone keeps the operations
    auto same = [&] {
      for (sunindextype k = 0; k < n; ++k)
        if (NV_Ith_S(out_s, k) != NV_Ith_S(out_t, k)) return false;
      return true;
    };
    // Each of linear_sum's cases (the serial code factors a (x +- y) out where a = +-b).
    for (auto [a, b] : {std::pair{1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {0.3, 1.0}, {1.0, 0.3},
                        {-1.0, 0.3}, {0.3, -1.0}, {0.3, 0.3}, {0.3, -0.3}, {0.3, 0.7}}) {
      N_VLinearSum(a, serial[0], b, serial[1], out_s);
      N_VLinearSum(a, threaded[0], b, threaded[1], out_t);
      CHECK(same());
    }
    // In place (z = y, the axpy cases).
    N_VScale(1.0, serial[1], out_s), N_VScale(1.0, threaded[1], out_t);
    N_VLinearSum(0.3, serial[0], 1.0, out_s, out_s), N_VLinearSum(0.3, threaded[0], 1.0, out_t, out_t);
    CHECK(same());
    N_VScale(-0.7, serial[0], out_s), N_VScale(-0.7, threaded[0], out_t);
    CHECK(same());
    N_VProd(serial[0], serial[1], out_s), N_VProd(threaded[0], threaded[1], out_t);
    CHECK(same());
    N_VDiv(serial[0], serial[1], out_s), N_VDiv(threaded[0], threaded[1], out_t);
    CHECK(same());
    N_VAbs(serial[0], out_s), N_VAbs(threaded[0], out_t);
    CHECK(same());
    N_VInv(serial[0], out_s), N_VInv(threaded[0], out_t);
    CHECK(same());
    N_VAddConst(serial[0], 0.25, out_s), N_VAddConst(threaded[0], 0.25, out_t);
    CHECK(same());
    N_VConst(0.125, out_s), N_VConst(0.125, out_t);
    CHECK(same());
    // Linear combinations in one pass, rounded as the serial vector's fallback (a scale, then a
    // linear sum per further vector): three vectors, out of place, in place as the first and as a
    // later vector, and more vectors than one pass takes.
    N_Vector three_s[3] = {serial[0], serial[1], serial[0]}, three_t[3] = {threaded[0], threaded[1], threaded[0]};
    realtype c[3] = {0.3, -1.0, 1.0};
    N_VLinearCombination(3, c, three_s, out_s), N_VLinearCombination(3, c, three_t, out_t);
    CHECK(same());
    three_s[0] = out_s, three_t[0] = out_t;
    N_VLinearCombination(3, c, three_s, out_s), N_VLinearCombination(3, c, three_t, out_t);
    CHECK(same());
    three_s[0] = serial[1], three_t[0] = threaded[1], three_s[2] = out_s, three_t[2] = out_t;
    N_VLinearCombination(3, c, three_s, out_s), N_VLinearCombination(3, c, three_t, out_t);
    CHECK(same());
    std::vector<N_Vector> many_s(20), many_t(20);
    std::vector<realtype> weights(20);
    for (int v = 0; v < 20; ++v) many_s[v] = serial[v % 2], many_t[v] = threaded[v % 2], weights[v] = 0.1 * v - 0.7;
    N_VLinearCombination(20, weights.data(), many_s.data(), out_s), N_VLinearCombination(20, weights.data(), many_t.data(), out_t);
    CHECK(same());
    // Order-free reductions are exact; the weighted norm is summed in another order, so it
    // agrees within the serial sum's own rounding bound, n eps of the (positive) sum.
    CHECK(N_VMaxNorm(threaded[0]) == N_VMaxNorm(serial[0]));
    CHECK(N_VMin(threaded[0]) == N_VMin(serial[0]));
    const double bound = double(n) * std::numeric_limits<double>::epsilon();
    const double norm = N_VWrmsNorm(threaded[0], threaded[1]);
    CHECK(norm == Approx(N_VWrmsNorm(serial[0], serial[1])).epsilon(bound));
    CHECK(N_VWSqrSumLocal(threaded[0], threaded[1]) == Approx(N_VWSqrSumLocal(serial[0], serial[1])).epsilon(bound));
    const int before = omp_get_max_threads();
    for (int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      CHECK(N_VWrmsNorm(threaded[0], threaded[1]) == norm);
    }
    omp_set_num_threads(before);
    for (N_Vector v : {serial[0], serial[1], threaded[0], threaded[1], out_s, out_t}) N_VDestroy(v);
    SUNContext_Free(&context);
  }
}

namespace {

/// A damped oscillator x'' = -w^2 x - lambda x', the damping stiff: f_E = (v, -w^2 x), f_I =
/// (0, -lambda v), as the barrier force is a stiff damping of velocities alone.
struct StiffDamping final : OdeSystem {
  double w = 2.0, lambda = 20.0;
  std::size_t size() const override { return 2; }
  void rhs(Real, const Real* y, Real* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -w * w * y[0] - lambda * y[1];
  }
  bool has_implicit_part() const override { return true; }
  void rhs_explicit(Real, const Real* y, Real* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -w * w * y[0];
  }
  void rhs_implicit(Real, const Real* y, Real* ydot) override {
    ydot[0] = 0.0;
    ydot[1] = -lambda * y[1];
  }
  void solve_implicit(Real, Real gamma, Real* z) override { z[1] /= 1.0 + gamma * lambda; }
  void implicit_jacobian_times(const Real* v, Real* jv) override {
    jv[0] = 0.0;
    jv[1] = -lambda * v[1];
  }
  Real max_stable_step(Real, const Real*) override { return 0.5 / w; }
  void component_scales(Real* s) const override { s[0] = 1.0, s[1] = w; }
  Kinematics kinematics() const override { return {{{0, 1}}, {{1, 2}}, {}}; }
  /// x(t) from x(0) = 1, v(0) = 0 (overdamped: two real roots).
  std::pair<double, double> exact(double t) const {
    const double d = std::sqrt(lambda * lambda - 4.0 * w * w), r1 = 0.5 * (-lambda + d), r2 = 0.5 * (-lambda - d);
    const double c1 = r2 / (r2 - r1), c2 = -r1 / (r2 - r1);
    return {c1 * std::exp(r1 * t) + c2 * std::exp(r2 * t), c1 * r1 * std::exp(r1 * t) + c2 * r2 * std::exp(r2 * t)};
  }
};

double stiff_error(IntegratorSettings s, double dt, double lambda, double t_end = 1.0) {
  StiffDamping ode;
  ode.lambda = lambda;
  s.fixed_step = dt;
  auto integrator = make_integrator(s);
  std::vector<Real> y = {1.0, 0.0};
  integrator->initialize(ode, 0.0, y.data());
  integrator->advance_to(t_end);
  const auto [x, v] = ode.exact(t_end);
  return std::hypot(y[0] - x, (y[1] - v) / ode.w);
}

}  // namespace

TEST_CASE("ImEx: ARKStep's additive pairs and the ImEx pc reach their orders", "[integrator][imex]") {
  // Catches: the pair's halves swapped or mismatched, f_I left out of the stages, a wrong
  // Jacobian (Newton would not converge at these steps), the pc's midpoint without f_I.
  IntegratorSettings ark;
  ark.rtol = ark.atol = 1e-10;  // the Newton iterations' tolerance at fixed steps
  for (const auto& [name, order] : std::vector<std::pair<std::string, double>>{{"ark:ark324", 3.0}, {"ark:ark436", 4.0}}) {
    INFO(name);
    ark.spec = name;
    const double e1 = stiff_error(ark, 0.02, 20.0), e2 = stiff_error(ark, 0.01, 20.0);
    CHECK(std::log2(e1 / e2) > order - 0.5);
  }
  IntegratorSettings pc;
  pc.implicit = true;
  const double e1 = stiff_error(pc, 0.02, 20.0), e2 = stiff_error(pc, 0.01, 20.0);
  CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.25));
}

TEST_CASE("ImEx: stable where the explicit form of the stiff part is not", "[integrator][imex]") {
  // lambda dt = 100: an explicit step multiplies the velocity by about 1 - 100 each step.
  IntegratorSettings pc;
  CHECK_FALSE(stiff_error(pc, 0.1, 1000.0, 2.0) < 1.0);  // the explicit pc blows up
  pc.implicit = true;
  CHECK(stiff_error(pc, 0.1, 1000.0, 2.0) < 0.05);
  IntegratorSettings ark;
  ark.spec = "ark:ARKODE_ARK324L2SA_ERK_4_2_3+ARKODE_ARK324L2SA_DIRK_4_2_3";  // the same pair by its tables
  CHECK(stiff_error(ark, 0.1, 1000.0, 2.0) < 0.05);
}

TEST_CASE("ImEx: a name that is not an additive pair is an input error naming it", "[integrator][imex]") {
  for (const char* bad : {"ark:ark999", "ark:ARKODE_ARK324L2SA_ERK_4_2_3+ARKODE_ARK436L2SA_DIRK_6_3_4",
                          "ark:ARKODE_ARK324L2SA_ERK_4_2_3", "ark:ARKODE_BOGACKI_SHAMPINE_4_2_3+ARKODE_SDIRK_2_1_2"}) {
    IntegratorSettings s;
    s.spec = bad;
    CHECK_THROWS_WITH(make_integrator(s), Catch::Contains(std::string(bad).substr(4)) && Catch::Contains("not an additive pair"));
  }
}

namespace {

/// An acoustic wave as SPH carries it: the velocity and the density are the wave's partners
/// (v' = -w rho, rho' = w v), the position only follows (x' = v).
struct DensityWave final : OdeSystem {
  double w = 2.0;
  std::size_t size() const override { return 3; }  // (x, v, rho)
  void rhs(Real, const Real* y, Real* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -w * y[2];
    ydot[2] = w * y[1];
  }
  Real max_stable_step(Real, const Real*) override { return 0.5 / w; }
  void component_scales(Real* s) const override { s[0] = s[1] = s[2] = 1.0; }
  Kinematics kinematics() const override { return {{{0, 1}}, {{1, 2}}, {{2, 3}}}; }
  std::vector<Real> start() const { return {0.0, 1.0, 0.0}; }
  double energy(const Real* y) const { return y[1] * y[1] + y[2] * y[2]; }
};

/// The energy of an oscillating system relative to its start after `periods` periods at
/// w dt = wdt (infinite where the run diverged).
template <class Ode> double energy_ratio(const std::string& spec, double wdt, int periods) {
  Ode ode;
  IntegratorSettings s;
  s.spec = spec;
  s.fixed_step = wdt / ode.w;
  auto integrator = make_integrator(s);
  std::vector<Real> y = ode.start();
  integrator->initialize(ode, 0.0, y.data());
  try {
    integrator->advance_to(periods * 2.0 * M_PI / ode.w);
  } catch (const DivergenceError&) {
    return std::numeric_limits<double>::infinity();
  }
  const double e = ode.energy(y.data());
  return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
}

}  // namespace

TEST_CASE("SPH schemes: kdk, kdk2, symplectic and verlet at an even verlet_steps are second order", "[integrator][symplectic]") {
  // Catches: a kick or drift of the wrong length, the drift with the old velocity, the reused
  // rate not the one of the last drift, a stale level in the verlet scheme.
  CHECK(observed_order("kdk", 0.01) == Approx(2.0).margin(0.1));
  CHECK(observed_order("kdk2", 0.01) == Approx(2.0).margin(0.1));
  CHECK(observed_order("symplectic", 0.01) == Approx(2.0).margin(0.1));
  // Verlet's forward-Euler step errs by O(dt^2) on the level it starts; at an even verlet_steps
  // the next forward-Euler step discards that level, at an odd one it keeps it, and the errors
  // add up to first order.
  CHECK(observed_order("verlet", 0.002) == Approx(2.0).margin(0.2));
  CHECK(observed_order("verlet", 0.002, 7) == Approx(1.0).margin(0.2));
}

TEST_CASE("SPH schemes: the leapfrog schemes keep an undamped wave's energy up to w dt < 2", "[integrator][symplectic]") {
  // The property the issue asks of them at low artificial viscosity: |R(i w dt)| = 1 for
  // w dt < 2, where pc's stability function grows (|R|^2 = 1 + (w dt)^4 / 4).
  for (const char* spec : {"kdk", "kdk2", "symplectic"}) {
    INFO(spec);
    // At w dt = 1.5 the energy oscillates within (1 - (w dt)^2 / 4)^{+-1} of its start.
    const double e = energy_ratio<Oscillator>(spec, 1.5, 200);
    CHECK(e > 0.2);
    CHECK(e < 5.0);
    CHECK_FALSE(energy_ratio<Oscillator>(spec, 2.1, 200) < 1e3);  // beyond the limit it grows
  }
  CHECK_FALSE(energy_ratio<Oscillator>("pc", 1.0, 200) < 1e3);
}



TEST_CASE("SPH schemes: kdk2 keeps a density wave's energy where kdk and pc do not", "[integrator][symplectic]") {
  // The plate's and the dam break's finding in miniature (docs/integrators.md): the leapfrog is
  // symplectic for SPH's waves only if it drifts the density with the position. Catches kdk2
  // kicking densities with the velocities, or drifting them with a rate of the wrong velocity.
  const double e = energy_ratio<DensityWave>("kdk2", 1.5, 200);
  CHECK(e > 0.2);
  CHECK(e < 5.0);
  CHECK_FALSE(energy_ratio<DensityWave>("kdk2", 2.1, 200) < 1e3);
  CHECK_FALSE(energy_ratio<DensityWave>("kdk", 1.0, 200) < 1e3);
  CHECK_FALSE(energy_ratio<DensityWave>("pc", 1.0, 200) < 1e3);
}

TEST_CASE("SPH schemes: ImEx reaches second order (kdk, kdk2, symplectic) and is stable at lambda dt = 100", "[integrator][symplectic][imex]") {
  // Catches: f_I left out of the first kick, the implicit stage at the wrong length or skipped.
  for (const char* spec : {"kdk", "kdk2", "symplectic"}) {
    INFO(spec);
    IntegratorSettings s;
    s.spec = spec;
    s.implicit = true;
    const double e1 = stiff_error(s, 0.02, 20.0), e2 = stiff_error(s, 0.01, 20.0);
    CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.25));
    CHECK(stiff_error(s, 0.1, 1000.0, 2.0) < 0.05);
  }
  IntegratorSettings verlet;
  verlet.spec = "verlet";
  verlet.implicit = true;
  CHECK(stiff_error(verlet, 0.1, 1000.0, 2.0) < 0.05);
  verlet.implicit = false;
  CHECK_FALSE(stiff_error(verlet, 0.1, 1000.0, 2.0) < 1.0);  // explicit: it blows up
}

namespace {
/// A run from y (by default (1, 0)) to t = 1, and the same run saved at 0.37 and restored into a
/// fresh system and integrator: the same bits, steps and fast evaluations. `configure` sets
/// both systems up alike.
template <class System>
void check_resumes_to_the_same_bits(const IntegratorSettings& s, std::vector<Real> y = {1.0, 0.0},
                                    void (*configure)(System&) = nullptr) {
  System ode, other;
  if (configure) configure(ode), configure(other);
  auto whole = make_integrator(s);
  whole->initialize(ode, 0.0, y.data());
  whole->advance_to(0.37);
  const IntegratorState state = whole->save();
  const IntegratorVectors vectors = whole->save_vectors();
  std::vector<Real> y_resumed = y;
  whole->advance_to(1.0);
  auto resumed = make_integrator(s);
  resumed->restore(other, state, vectors, y_resumed.data());
  resumed->advance_to(1.0);
  CHECK(y_resumed == y);
  CHECK(resumed->stats().steps == whole->stats().steps);
  CHECK(resumed->stats().fast_evaluations == whole->stats().fast_evaluations);
}
}  // namespace

TEST_CASE("SPH schemes: saved and restored between steps, they go on to the same bits", "[integrator][symplectic]") {
  // Catches a checkpoint that misses the reused rate (kdk), the earlier level (verlet), the kept
  // implicit rate or the step counter behind verlet's forward-Euler steps.
  for (const char* spec : {"kdk", "kdk2", "symplectic", "verlet"}) {
    for (double dt : {0.01, 0.0}) {
      INFO(spec << " dt " << dt);
      IntegratorSettings s;
      s.spec = spec;
      s.fixed_step = dt;
      s.implicit = true;
      s.verlet_steps = 7;
      check_resumes_to_the_same_bits<StiffDamping>(s);
    }
  }
}

TEST_CASE("multi-rate kdk2: stable beyond the fast limit, second order in the slow step, resumes to the same bits", "[integrator][symplectic]") {
  const auto exact = split_run(1e-5, 1);
  // dt = 0.1 is 5 times the fast part's limit (2 / w_fast): single-rate kdk2 blows up ...
  CHECK(!(distance(split_run(0.1, 1, 1.0, true, "kdk2"), exact) < 1.0));
  // ... sub-cycled it is stable and second order in the slow step, whether the slow oscillator
  // drifts once a step (the fast part declared) or in the sub-steps (all of y fast). Catches a
  // slow kick or drift of the wrong length, a sub-step kicking with a stale fast rate.
  for (bool declared : {true, false}) {
    INFO("fast part declared " << declared);
    CHECK(distance(split_run(0.1, 100, 1.0, declared, "kdk2"), exact) < 1e-2);
    // The order from slow steps of 0.05 and 0.025 (w_fast dt = 2.5 and 1.25; at 0.1 the error
    // is not yet dt^2's) with sub-steps of 1e-4, which keep the fast part's own error out of it.
    const double e1 = distance(split_run(0.05, 500, 1.0, declared, "kdk2"), exact);
    const double e2 = distance(split_run(0.025, 250, 1.0, declared, "kdk2"), exact);
    CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.2));
  }
  // A slow force that depends on the fast part's positions (a stiff coupling spring, k = 200):
  // still second order, where holding the slow force over the sub-steps (not kicking with it
  // at the step's ends) errs by O(1) at every one of these steps.
  auto coupled = [](double dt) {
    SplitOscillators ode;
    ode.declares_fast_components = ode.declares_kinematics = true;
    ode.k = 200.0;
    auto integrator = make_integrator({"kdk2", dt, int(dt / 1e-4 + 0.5)});
    std::vector<Real> y = {0.0, 0.0, 1.0, 0.0};
    integrator->initialize(ode, 0.0, y.data());
    integrator->advance_to(1.0);
    return y;
  };
  const auto coupled_exact = coupled(1e-5);  // one sub-step a step (substeps = 0, from the limits)
  const double c1 = distance(coupled(0.02), coupled_exact), c2 = distance(coupled(0.01), coupled_exact);
  CHECK(c1 < 1.0);
  CHECK(std::log2(c1 / c2) == Approx(2.0).margin(0.2));
  // substeps = 0: as many as the fast part's sub-step limit needs (13 at dt = 0.1).
  IntegratorStats stats;
  CHECK(distance(split_run(0.1, 0, 1.0, true, "kdk2", &stats), split_run(0.1, 13, 1.0, true, "kdk2")) == 0.0);
  CHECK(stats.fast_evaluations == 2 * 13 * stats.steps + 1);  // and the start's
  CHECK(stats.rhs_evaluations == 2 * stats.steps + 1);
  // One sub-step (dt = 0.005 is under the sub-step limit 0.008) is kdk2 on f_slow + f_fast, up
  // to rounding.
  CHECK(distance(split_run(0.005, 0, 1.0, true, "kdk2"), split_run(0.005, 1, 1.0, true, "kdk2")) < 1e-12);
  // Resumed from a checkpoint between steps: the same bits, at a fixed step and at the limits.
  for (double dt : {0.05, 0.0}) {
    INFO("dt " << dt);
    check_resumes_to_the_same_bits<SplitOscillators>({"kdk2", dt, 0}, {0.0, 0.0, 1.0, 0.0}, [](SplitOscillators& o) {
      o.declares_kinematics = o.declares_fast_components = true;
    });
  }
  // kdk, symplectic and verlet do not sub-cycle.
  for (const char* spec : {"kdk", "symplectic", "verlet"})
    CHECK_THROWS_WITH(make_integrator({spec, 0.01, 3}), Catch::Contains("only kdk2 and dual"));
}

TEST_CASE("SPH schemes: a system without positions is an input error naming the scheme", "[integrator][symplectic]") {
  SplitOscillators ode;  // declares no kinematics
  std::vector<Real> y(4, 0.0);
  IntegratorSettings s;
  s.fixed_step = 0.01;
  for (const char* spec : {"kdk", "kdk2", "symplectic", "verlet"}) {
    s.spec = spec;
    CHECK_THROWS_WITH(make_integrator(s)->initialize(ode, 0.0, y.data()), Catch::Contains(spec) && Catch::Contains("positions"));
  }
}

namespace {

/// An anharmonic oscillator x'' = -w^2 x (1 + eps c^2) whose configuration is c: x itself, or
/// the x it was held at (hold_configuration), as SPH's pairs held at their positions.
struct HeldOscillator final : OdeSystem {
  double w = 2.0, eps = 0.5, advection = 0.2;
  std::optional<double> held;
  std::size_t size() const override { return 2; }
  void rhs(Real, const Real* y, Real* ydot) override {
    const double c = held ? *held : y[0];
    ydot[0] = y[1];
    ydot[1] = -w * w * y[0] * (1.0 + eps * c * c);
  }
  Real max_stable_step(Real, const Real*) override { return 0.5 / w; }
  void component_scales(Real* s) const override { s[0] = 1.0, s[1] = w; }
  Kinematics kinematics() const override { return {{{0, 1}}, {{1, 2}}, {}}; }
  bool can_hold_configuration() const override { return true; }
  void hold_configuration(const Real* y) override { held = y[0]; }
  void release_configuration() override { held.reset(); }
  Real max_advection_step(Real, const Real*) override { return advection; }
};

std::vector<Real> held_run(const std::string& spec, double eps, double dt, double advection, double t_end,
                           IntegratorStats* stats = nullptr) {
  HeldOscillator ode;
  ode.eps = eps;
  ode.advection = advection;
  IntegratorSettings s;
  s.spec = spec;
  s.fixed_step = dt;
  auto integrator = make_integrator(s);
  std::vector<Real> y = {1.0, 0.0};
  integrator->initialize(ode, 0.0, y.data());
  for (double t : {0.3 * t_end, t_end}) integrator->advance_to(t);
  if (stats) *stats = integrator->stats();
  return y;
}

}  // namespace

TEST_CASE("dual: kdk2's acoustic steps inside advection steps, the configuration held over each", "[integrator][symplectic][dual]") {
  // Where the configuration does not matter, dual is kdk2 step for step: catches acoustic steps
  // that kick or drift otherwise than kdk2, or that miss the lattice.
  IntegratorStats stats;
  CHECK(held_run("dual", 0.0, 0.01, 0.2, 1.0, &stats) == held_run("kdk2", 0.0, 0.01, 0.2, 1.0));
  // advection_cfl 0.25 of 0.2 s: advection steps of 5 acoustic steps, 6 to the output time 0.3.
  CHECK(stats.steps == 100);
  CHECK(stats.advection_steps == 20);
  CHECK(stats.rhs_evaluations == 201);  // kdk2's two a step, and the first
  // With dt = auto, as many equal acoustic steps as the limit 0.25 s needs: one a step here.
  held_run("dual", 0.0, 0.0, 0.2, 1.0, &stats);
  CHECK(stats.steps == 20);
  // Where it does, the held configuration lags the positions by up to one advection step: first
  // order in the advection step, against the converged f (kdk2 at the same acoustic step).
  // Catches a configuration not held (second order, and the error of kdk2 alone) or held from
  // a later point than the step's start.
  const std::vector<Real> exact = held_run("kdk2", 0.5, 0.0005, 0.2, 2.0);
  auto error = [&](double advection) {
    const std::vector<Real> y = held_run("dual", 0.5, 0.0005, advection, 2.0);
    return std::hypot(y[0] - exact[0], (y[1] - exact[1]) / 2.0);
  };
  const double e1 = error(0.2), e2 = error(0.1);
  CHECK(e1 > 20.0 * error(1e-6));  // held over each acoustic step alone
  CHECK(std::log2(e1 / e2) == Approx(1.0).margin(0.3));
}

TEST_CASE("dual: saved and restored between steps, it goes on to the same bits", "[integrator][symplectic][dual]") {
  // Catches a checkpoint without the held configuration: the restored rate would be taken with
  // a configuration of the restored state.
  for (double dt : {0.01, 0.0}) {
    INFO("dt " << dt);
    IntegratorSettings s;
    s.spec = "dual";
    s.fixed_step = dt;
    check_resumes_to_the_same_bits<HeldOscillator>(s);
  }
}

TEST_CASE("dual: a system that cannot hold its configuration, or no advection step, is an input error", "[integrator][symplectic][dual]") {
  Oscillator ode;
  std::vector<Real> y = ode.start();
  IntegratorSettings s;
  s.spec = "dual";
  CHECK_THROWS_WITH(make_integrator(s)->initialize(ode, 0.0, y.data()), Catch::Contains("dual") && Catch::Contains("configuration"));
  s.advection_cfl = 0.0;
  CHECK_THROWS_WITH(make_integrator(s), Catch::Contains("advection_cfl"));
}
