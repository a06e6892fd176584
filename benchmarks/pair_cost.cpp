// The cost of the fluid's pair loop in states that differ only in how ordered they are: a block
// of fluid with the dam break's terms on its lattice at rest (what the 200-step benchmarks of
// run_benchmarks.py mostly time), with its positions jittered, with random velocities, both,
// and both with the storage shuffled. A whole run's mixed flow is the disordered kind, so this
// is a quick (seconds), low-noise way to time what long runs pay per pair (docs/performance.md).
//
//   pair_cost [--dim 2|3] [--per-side N] [--evaluations K]
// prints, per state: listed pairs, ns per listed pair and right-hand-side evaluation, and
// million pair evaluations per second, on the OpenMP threads it is given.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <numeric>
#include <random>

#include "rhs/sph_rhs.hpp"
#include "src/scene/geometry.hpp"

using namespace sphfsi;

namespace {

struct State {
  const char* name;
  double jitter;    // of each coordinate, uniform in +-jitter dx
  double velocity;  // of each component, uniform in +-velocity [m/s]
  bool shuffled;    // storage order shuffled
};

/// The dam break's fluid (dx = 1 mm, c0 = 44.7 m/s, alpha 0.1, XSPH, laminar viscosity,
/// gravity), no walls: N^D particles, densities at rest.
template <int D> Scene<D> fluid_block(int per_side, const State& state) {
  Scene<D> s;
  s.case_name = "pair-cost";
  s.bodies = {"water"};
  const Real dx = 0.001, rho0 = 1000.0;
  s.spacing = dx;
  s.fluid = {rho0, std::sqrt(2e6 / rho0), 1e-3};
  s.options.smoothing_length = 1.3 * dx;
  s.options.alpha = 0.1;
  s.options.neighbor_skin = 0.1 * 2.0 * s.options.smoothing_length;  // the cases' default skin
  s.gravity[up_axis<D>] = -9.81;
  s.terms = {Term::continuity, Term::pressure_force, Term::laminar_viscosity, Term::artificial_viscosity,
             Term::xsph, Term::free_surface, Term::gravity};
  auto& P = s.particles;
  add_block<D>(P, Vec<D>::Zero(), Vec<D>::Constant(per_side * dx), dx, rho0 * std::pow(dx, D),
               [&](const Vec<D>&) { return rho0; }, Kind::fluid, 0);
  std::mt19937 gen(1);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  for (auto& x : P.position)
    for (int d = 0; d < D; ++d) x[d] += state.jitter * dx * u(gen);
  for (auto& v : P.velocity)
    for (int d = 0; d < D; ++d) v[d] = state.velocity * u(gen);
  if (state.shuffled) {
    std::vector<std::size_t> order(std::size_t(P.size()));
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::shuffle(order.begin(), order.end(), gen);
    const auto position = P.position, velocity = P.velocity;
    for (std::size_t k = 0; k < order.size(); ++k) P.position[k] = position[order[k]], P.velocity[k] = velocity[order[k]];
  }
  s.n_moving = s.solid_begin = s.clamp_begin = P.size();
  s.domain_min = Vec<D>::Constant(-2.0 * dx);
  s.domain_max = Vec<D>::Constant((per_side + 2) * dx);
  return s;
}

template <int D> void run(int per_side, int evaluations) {
  const State states[] = {{"lattice at rest", 0.0, 0.0, false},
                          {"jittered 0.2 dx", 0.2, 0.0, false},
                          {"random velocities 0.1 m/s", 0.0, 0.1, false},
                          {"jittered and random velocities", 0.2, 0.1, false},
                          {"both, storage shuffled", 0.2, 0.1, true}};
  std::printf("%dD, %d particles, %d threads, %d evaluations per state\n", D,
              int(fluid_block<D>(per_side, states[0]).particles.size()), omp_get_max_threads(), evaluations);
  std::printf("%-32s %10s %12s %14s\n", "state", "pairs", "ns/pair", "M pairs/s");
  for (const State& state : states) {
    const Scene<D> scene = fluid_block<D>(per_side, state);
    SphRhs<D> rhs(scene);
    std::vector<Real> y(rhs.size()), rate(rhs.size());
    rhs.initial_state(y.data());
    rhs.rhs(0.0, y.data(), rate.data());  // builds the list: not timed
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < evaluations; ++k) rhs.rhs(0.0, y.data(), rate.data());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double pair_evaluations = double(evaluations) * double(rhs.neighbor_pairs());
    std::printf("%-32s %10zu %12.2f %14.1f\n", state.name, rhs.neighbor_pairs(), seconds / pair_evaluations * 1e9,
                pair_evaluations / seconds * 1e-6);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ns per neighbour pair of the fluid's right-hand side, ordered against disordered states"};
  int dim = 2, per_side = 0, evaluations = 30;
  app.add_option("--dim", dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  app.add_option("--per-side", per_side, "lattice cells along each side, N + 1 particles (default 200 in 2D, 34 in 3D: about 40 000 particles)")
      ->check(CLI::Range(4, 4000));
  app.add_option("--evaluations", evaluations, "timed right-hand-side evaluations per state")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (dim == 2)
    run<2>(per_side ? per_side : 200, evaluations);
  else
    run<3>(per_side ? per_side : 34, evaluations);
}
