#pragma once
// The SPH semi-discretisation as an ODE right-hand side, METHOD.md §5a: f(t, y) -> y' over
// y = (positions, velocities, densities). The scene's list of terms decides which passes exist;
// each pass is one fused neighbour sweep (pair_loop.hpp).
#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "rhs/artificial_viscosity.hpp"
#include "rhs/continuity.hpp"
#include "rhs/density_summation.hpp"
#include "rhs/dummy_walls.hpp"
#include "rhs/equation_of_state.hpp"
#include "rhs/free_surface.hpp"
#include "rhs/gravity.hpp"
#include "rhs/laminar_viscosity.hpp"
#include "rhs/pair_loop.hpp"
#include "rhs/pressure_force.hpp"
#include "rhs/step_limits.hpp"
#include "rhs/xsph.hpp"
#include "src/core/ode_system.hpp"
#include "src/core/state_layout.hpp"
#include "src/kernels/cubic_spline.hpp"
#include "src/kernels/wendland_c2.hpp"
#include "src/scene/scene.hpp"

namespace sphfsi {

/// Where a pass writes its rates in this evaluation (set before each sweep).
template <int D> struct RateTarget {
  Real* drdt = nullptr;    // D * n_moving
  Real* dvdt = nullptr;    // D * n_moving
  Real* drhodt = nullptr;  // n_total
};

/// Stores rates of a moving particle: dr/dt = XSPH velocity, dv/dt, drho/dt.
template <int D> struct StoreMovingRates {
  const RateTarget<D>* target;
  void operator()(Index i, const ParticleFields<D>& f, const RateAccumulator<D>& acc) const {
    StateLayout<D>::vec(target->drdt, i) = f.v[i] + acc.xsph_shift;
    StateLayout<D>::vec(target->dvdt, i) = acc.dvdt;
    target->drhodt[i] = acc.drhodt;
  }
};
/// Stores a density rate only (walls), or a density itself (summation).
template <int D> struct StoreDensityRate {
  const RateTarget<D>* target;
  void operator()(Index i, const ParticleFields<D>&, const RateAccumulator<D>& acc) const {
    target->drhodt[i] = acc.drhodt;
  }
};

template <int D> class SphRhs final : public OdeSystem {
 public:
  explicit SphRhs(const Scene<D>& scene)
      : scene_(scene),
        layout_{scene.n_moving, scene.particles.size()},
        neighbors_(scene.domain_min, scene.domain_max, 2.0 * scene.options.smoothing_length,
                   scene.options.neighbor_skin),
        eos_{scene.fluid.rest_density, scene.fluid.sound_speed},
        free_surface_{scene.options.free_surface_threshold * scene.fluid.rest_density} {
    const auto& P = scene.particles;
    const Index n = P.size();
    position_ = P.position;
    velocity_.assign(std::size_t(n), Vec<D>::Zero());
    pressure_.assign(std::size_t(n), 0.0);
    volume_.assign(std::size_t(n), 0.0);
    p_over_rho2_.assign(std::size_t(n), 0.0);
    fields_ = {position_.data(), velocity_.data(), nullptr,          pressure_.data(),
               P.mass.data(),    P.kind.data(),     volume_.data(), p_over_rho2_.data()};
    limits_.cfl = scene.options.cfl;
    if (scene.options.kernel == KernelKind::wendland_c2)
      build_passes(WendlandC2<D>(scene.options.smoothing_length));
    else
      build_passes(CubicSpline<D>(scene.options.smoothing_length));
  }

  std::size_t size() const override { return layout_.size(); }
  const StateLayout<D>& layout() const { return layout_; }
  const Scene<D>& scene() const { return scene_; }

  void initial_state(Real* y) const {
    const auto& P = scene_.particles;
    for (Index i = 0; i < layout_.n_moving; ++i) {
      layout_.position(y, i) = P.position[i];
      layout_.velocity(y, i) = P.velocity[i];
    }
    for (Index i = 0; i < layout_.n_total; ++i) layout_.density(y, i) = P.density[i];
  }

  /// Fills positions, velocities and pressures of all particles from y (probes and frames read
  /// them through the accessors below).
  void unpack(const Real* y) {
    const Index M = layout_.n_moving;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < M; ++i) {
      position_[i] = layout_.position(y, i);
      velocity_[i] = layout_.velocity(y, i);
    }
    fields_.rho = y + layout_.density_offset();
    compute_pressure(fields_.rho);
    const Real* rho = fields_.rho;
    const Real* m = scene_.particles.mass.data();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < layout_.n_total; ++i) {
      volume_[i] = m[i] / rho[i];
      p_over_rho2_[i] = pressure_[i] / (rho[i] * rho[i]);
    }
  }
  const std::vector<Vec<D>>& positions() const { return position_; }
  const std::vector<Vec<D>>& velocities() const { return velocity_; }
  const std::vector<Real>& pressures() const { return pressure_; }

  void rhs(Real, const Real* y, Real* ydot) override {
    const auto start = std::chrono::steady_clock::now();
    unpack(y);
    neighbors_.update(position_, layout_.n_moving);
    target_ = {ydot + layout_.position_offset(), ydot + layout_.velocity_offset(),
               ydot + layout_.density_offset()};
    for (const auto& pass : passes_) pass->run(neighbors_, fields_);
    check_rates(ydot);
    ++evaluations_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  Real max_stable_step(Real, const Real* y) override {
    Real v_max = 0.0;
    const Index M = layout_.n_moving;
#pragma omp parallel for schedule(static) reduction(max : v_max)
    for (Index i = 0; i < M; ++i) v_max = std::max(v_max, layout_.velocity(y, i).norm());
    return limits_.max_step(scene_.options.smoothing_length, scene_.fluid.sound_speed, v_max, a_max_,
                            scene_.fluid.dynamic_viscosity / scene_.fluid.rest_density);
  }

  void component_scales(Real* scale) const override {
    const std::size_t nr = std::size_t(D * layout_.n_moving);
    std::fill(scale, scale + nr, scene_.spacing);
    std::fill(scale + nr, scale + 2 * nr, scene_.velocity_scale);
    std::fill(scale + 2 * nr, scale + size(), scene_.fluid.rest_density);
  }

  void finish_stage(Real, Real* y) override {
    if (!summation_pass_) return;
    unpack(y);
    neighbors_.update(position_, layout_.n_moving);
    target_.drhodt = y + layout_.density_offset();
    summation_pass_->run(neighbors_, fields_);
  }

  long evaluations() const { return evaluations_; }
  double seconds() const { return seconds_; }
  long neighbor_builds() const { return neighbors_.builds(); }
  std::size_t neighbor_pairs() const { return neighbors_.total_pairs(); }

 private:
  template <class Kernel> void build_passes(const Kernel& kernel) {
    const auto& s = scene_;
    const Real h = s.options.smoothing_length;
    const Index M = layout_.n_moving, N = layout_.n_total;
    auto when = [&](Term t, auto term) { return s.has(t) ? std::optional(term) : std::nullopt; };
    passes_.push_back(make_pass<D>(
        0, M, kernel, StoreMovingRates<D>{&target_}, std::tuple<PressureForce<D>>{},
        when(Term::continuity, Continuity<D>{}),
        when(Term::laminar_viscosity, LaminarViscosity<D>{s.fluid.dynamic_viscosity}),
        when(Term::artificial_viscosity, ArtificialViscosity<D>{s.options.alpha, s.fluid.sound_speed, h}),
        when(Term::xsph, Xsph<D>{s.options.xsph_epsilon, Kind::fluid}),
        when(Term::gravity, Gravity<D>{s.gravity})));
    if (N > M) passes_.push_back(make_pass<D>(M, N, kernel, StoreDensityRate<D>{&target_},
                                              std::tuple<Continuity<D>>{}));
    if (s.has(Term::density_summation))
      summation_pass_ = make_pass<D>(0, M, kernel, StoreDensityRate<D>{&target_},
                                     std::tuple<DensitySummation<D>>{{kernel.value(0.0)}});
  }

  void compute_pressure(const Real* rho) {
    const auto& P = scene_.particles;
    const Index M = layout_.n_moving, N = layout_.n_total;
    const bool free_surface = scene_.has(Term::free_surface);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < M; ++i) {
      const Real p = eos_.pressure(rho[i]);
      pressure_[i] = free_surface ? free_surface_.pressure(rho[i], p) : p;
    }
#pragma omp parallel for schedule(static)
    for (Index i = M; i < N; ++i)
      if (P.pressure_source[i] == i) pressure_[i] = DummyWalls::wall_pressure(eos_.pressure(rho[i]));
#pragma omp parallel for schedule(static)
    for (Index i = M; i < N; ++i)
      if (P.pressure_source[i] != i) pressure_[i] = pressure_[P.pressure_source[i]];
  }

  /// Finds the largest acceleration (for the force step limit) and stops a diverging run.
  void check_rates(const Real* ydot) {
    Real a_max = 0.0;
    bool finite = true;
    const Index M = layout_.n_moving;
#pragma omp parallel for schedule(static) reduction(max : a_max) reduction(&& : finite)
    for (Index i = 0; i < M; ++i) {
      const Real a = layout_.velocity(ydot, i).norm();
      finite = finite && std::isfinite(a) && std::isfinite(ydot[layout_.density_offset() + i]);
      a_max = std::max(a_max, a);
    }
    if (!finite) throw DivergenceError("non-finite acceleration or density rate");
    a_max_ = a_max;
  }

  const Scene<D>& scene_;
  StateLayout<D> layout_;
  NeighborList<D> neighbors_;
  EquationOfState eos_;
  FreeSurface free_surface_;
  StepLimits limits_;
  std::vector<Vec<D>> position_, velocity_;
  std::vector<Real> pressure_, volume_, p_over_rho2_;
  ParticleFields<D> fields_;
  RateTarget<D> target_;
  std::vector<std::unique_ptr<PairPass<D>>> passes_;
  std::unique_ptr<PairPass<D>> summation_pass_;
  Real a_max_ = 0.0;
  long evaluations_ = 0;
  double seconds_ = 0.0;
};

}  // namespace sphfsi
