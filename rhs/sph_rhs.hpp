#pragma once
// The SPH semi-discretisation as an ODE right-hand side, METHOD.md §5a: f(t, y) -> y' over
// y = (positions, velocities, densities). The scene's list of terms decides which passes exist;
// each pass is one fused neighbour sweep (pair_loop.hpp).
#include <algorithm>
#include <array>
#include <chrono>
#include <initializer_list>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "rhs/artificial_stress.hpp"
#include "rhs/artificial_viscosity.hpp"
#include "rhs/barrier_force.hpp"
#include "rhs/continuity.hpp"
#include "rhs/density_summation.hpp"
#include "rhs/dummy_walls.hpp"
#include "rhs/equation_of_state.hpp"
#include "rhs/free_surface.hpp"
#include "rhs/gravity.hpp"
#include "rhs/implicit_barrier.hpp"
#include "rhs/interface_normal.hpp"
#include "rhs/laminar_viscosity.hpp"
#include "rhs/jaumann_stress_rate.hpp"
#include "rhs/kernel_correction.hpp"
#include "rhs/pair_loop.hpp"
#include "rhs/pressure_force.hpp"
#include "rhs/semi_implicit_stress.hpp"
#include "rhs/solid_stress_force.hpp"
#include "rhs/step_limits.hpp"
#include "rhs/symmetric_pair_loop.hpp"
#include "rhs/total_lagrangian_solid.hpp"
#include "rhs/velocity_gradient.hpp"
#include "rhs/xsph.hpp"
#include "src/core/ode_system.hpp"
#include "src/core/state_layout.hpp"
#include "src/kernels/cubic_spline.hpp"
#include "src/kernels/wendland_c2.hpp"
#include "src/scene/scene.hpp"

namespace sphfsi {

/// The sets of terms the cases run with their defaults: the fluid's (hydrostatic tank, dam break,
/// gate flow), the plate's without and with gravity, and the elastic gate's. A pass is compiled
/// for each; a scene with another combination of options runs the same passes with their
/// optional terms checked pair by pair (make_pass_of): the same sums, somewhat slower
/// (docs/performance.md, "Optional terms"). A test checks that every case's default is here.
inline constexpr std::array compiled_term_sets{
    term_set({Term::continuity, Term::laminar_viscosity, Term::artificial_viscosity, Term::xsph, Term::gravity}),
    term_set({Term::continuity, Term::artificial_viscosity, Term::xsph, Term::artificial_stress}),
    term_set({Term::continuity, Term::artificial_viscosity, Term::xsph, Term::artificial_stress, Term::gravity}),
    term_set({Term::continuity, Term::laminar_viscosity, Term::artificial_viscosity, Term::xsph, Term::gravity,
              Term::artificial_stress, Term::barrier_force}),
};

/// Where a pass writes its rates in this evaluation (set before each sweep).
template <int D> struct RateTarget {
  Real* drdt = nullptr;    // D * n_moving
  Real* dvdt = nullptr;    // D * n_moving
  Real* drhodt = nullptr;  // n_total
  Real* dSdt = nullptr;    // packed stresses of the solid particles, from solid_begin on
  Index solid_begin = 0;
  Mat<D>* strain_term = nullptr;  // per solid particle, kept for Eq. 28
  Mat<D>* spin = nullptr;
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
/// Stores the rates of a solid particle: those of a moving particle plus dS/dt.
template <int D> struct StoreSolidRates {
  const RateTarget<D>* target;
  void operator()(Index i, const ParticleFields<D>& f, const RateAccumulator<D>& acc) const {
    StoreMovingRates<D>{target}(i, f, acc);
    const Index k = i - target->solid_begin;
    pack_symmetric<D>(acc.dSdt, target->dSdt + sym_components<D> * k);
    target->strain_term[k] = acc.strain_term;
    target->spin[k] = acc.spin;
  }
};
/// Adds the solid's coupling to the fluid (and its body force) to the rates its own sweep stored.
template <int D> struct AddSolidCouplingRates {
  const RateTarget<D>* target;
  void operator()(Index i, const ParticleFields<D>&, const RateAccumulator<D>& acc) const {
    StateLayout<D>::vec(target->dvdt, i) += acc.dvdt;
    target->drhodt[i] += acc.drhodt;
  }
};
/// Stores a density rate only (walls).
template <int D> struct StoreDensityRate {
  const RateTarget<D>* target;
  void operator()(Index i, const ParticleFields<D>&, const RateAccumulator<D>& acc) const {
    target->drhodt[i] = acc.drhodt;
  }
};
/// Stores a density itself (summation, which sums it where the others sum drho/dt) into the
/// densities *density points at.
template <int D> struct StoreDensity {
  Real* const* density;
  void operator()(Index i, const ParticleFields<D>&, const RateAccumulator<D>& acc) const {
    (*density)[i] = acc.drhodt;
  }
};

template <int D> class SphRhs final : public OdeSystem {
 public:
  // Defined after the class and compiled once per dimension (sph_rhs_2d.cpp, sph_rhs_3d.cpp).
  explicit SphRhs(const Scene<D>& scene);

  std::size_t size() const override { return layout_.size(); }
  const StateLayout<D>& layout() const { return layout_; }
  const Scene<D>& scene() const { return scene_; }
  /// Whether a pass checks its optional terms pair by pair: the scene's are not one of
  /// compiled_term_sets.
  bool checks_options() const {
    return std::any_of(plan_.begin(), plan_.end(), [](const Sweep& s) { return s.pass->checks_options; });
  }

  void initial_state(Real* y) const {
    const auto& P = scene_.particles;
    for (Index i = 0; i < layout_.n_moving; ++i) {
      layout_.position(y, i) = P.position[i];
      layout_.velocity(y, i) = P.velocity[i];
    }
    for (Index i = 0; i < layout_.n_total; ++i) layout_.density(y, i) = P.density[i];
    for (Index i = layout_.solid_begin; i < layout_.n_moving; ++i)
      std::fill(layout_.stress(y, i), layout_.stress(y, i) + sym_components<D>, 0.0);
  }

  /// Fills positions, velocities and pressures of all particles from y (probes and frames read
  /// them through the accessors below).
  void unpack(const Real* y) { unpack(y, 0, layout_.n_total); }
  const std::vector<Mat<D>>& deviatoric_stresses() const { return deviatoric_; }
  const std::vector<Vec<D>>& positions() const { return position_; }
  const std::vector<Vec<D>>& velocities() const { return velocity_; }
  const std::vector<Real>& pressures() const { return pressure_; }
  const std::vector<Vec<D>>& normals() const { return normal_; }

  /// A free solid particle with no particle of its own body within `distance` (times the
  /// solid's spacing) at y's positions has broken away from its body. How many there are, the
  /// first of them and its nearest particle of its body, in spacings. Candidates come from the
  /// neighbour list's solid stretch (every pair within the kernel's support when it was
  /// checked); a particle with none there is checked against its whole body, so a list a step
  /// old cannot report a separation that is not there.
  struct Separation {
    Index count = 0;
    Index particle = -1;
    Real nearest = 0.0;
  };
  Separation separated_solid(const Real* y, Real distance) const {
    const auto& P = scene_.particles;
    const Real spacing = scene_.solid_options.particle_spacing > 0.0 ? scene_.solid_options.particle_spacing : scene_.spacing;
    const Real d2 = sq(distance * spacing);
    auto at = [&](Index j) -> Vec<D> { return j < layout_.n_moving ? Vec<D>(layout_.position(y, j)) : P.position[j]; };
    Separation s;
    for (Index i = scene_.solid_begin; i < scene_.clamp_begin; ++i) {
      const Vec<D> ri = at(i);
      auto near = [&](Index j) { return j != i && P.body[j] == P.body[i] && (at(j) - ri).squaredNorm() <= d2; };
      const Index* solid = std::lower_bound(neighbors_.begin(i), neighbors_.end(i), scene_.solid_begin);
      if (std::any_of(solid, neighbors_.end(i), near)) continue;
      Real nearest2 = std::numeric_limits<Real>::infinity();
      for (Index j = scene_.solid_begin; j < layout_.n_moving; ++j)
        if (j != i && P.body[j] == P.body[i]) nearest2 = std::min(nearest2, (at(j) - ri).squaredNorm());
      if (nearest2 <= d2) continue;
      if (s.count++ == 0) s.particle = i, s.nearest = std::sqrt(nearest2) / spacing;
    }
    return s;
  }

  void rhs(Real, const Real* y, Real* ydot) override {
    const auto start = begin_evaluation(y, ydot);
    run_plan({Part::slow, Part::fast});
    end_evaluation(ydot, start);
  }

  /// The multi-rate split: the fast part is the solid's own stress waves (its solid-solid
  /// sums), the slow part everything else (the fluid, the walls, the solid's coupling to the
  /// fluid, gravity). rhs = rhs_slow + rhs_fast up to rounding, where rhs_fast writes the
  /// solid's rates alone (fast_components(); the others are zero).
  bool has_fast_part() const override {
    return scene_.has_fluid() && std::any_of(plan_.begin(), plan_.end(), [](const Sweep& s) { return s.part == Part::fast; });
  }
  void rhs_fast(Real, const Real* y, Real* ydot) override {
    const auto start = begin_evaluation(y, ydot, true);
    run_plan({Part::fast});
    end_evaluation(ydot, start, layout_.solid_begin);
  }
  /// The solid's positions, velocities, densities and stresses.
  ComponentRanges fast_components() const override {
    const auto F = std::size_t(layout_.solid_begin), M = std::size_t(layout_.n_moving);
    return {{D * F, D * M},
            {layout_.velocity_offset() + D * F, layout_.velocity_offset() + D * M},
            {layout_.density_offset() + F, layout_.density_offset() + M},
            {layout_.stress_offset(), size()}};
  }
  void rhs_slow(Real, const Real* y, Real* ydot) override {
    const auto start = begin_evaluation(y, ydot);
    run_plan({Part::slow});
    end_evaluation(ydot, start);
  }
  /// The moving particles' positions and velocities, and every particle's density.
  Kinematics kinematics() const override {
    const std::size_t v = layout_.velocity_offset(), rho = layout_.density_offset();
    return {{{layout_.position_offset(), v}}, {{v, rho}}, {{rho, layout_.stress_offset()}}};
  }
  /// The ImEx split: f_I is the barrier force (on the fluid and its reaction on the gate), f_E
  /// the same passes with the barrier's 1/dt_b set to zero.
  bool has_implicit_part() const override { return scene_.has(Term::barrier_force); }
  void rhs_explicit(Real t, const Real* y, Real* ydot) override {
    BarrierOff off(inv_barrier_dt_);
    rhs(t, y, ydot);
  }
  void rhs_slow_explicit(Real t, const Real* y, Real* ydot) override {
    BarrierOff off(inv_barrier_dt_);
    rhs_slow(t, y, ydot);
  }
  void rhs_implicit(Real, const Real* y, Real* ydot) override {
    std::fill(ydot, ydot + size(), 0.0);
    collect_barrier_pairs(y);
    barrier_.add_accelerations(layout_, y, ydot);
  }
  void prepare_implicit_jacobian(Real, const Real* y) override {
    collect_barrier_pairs(y);
    barrier_.linearize(layout_, y);
  }
  void implicit_jacobian_times(const Real* w, Real* jw) override {
    std::fill(jw, jw + size(), 0.0);
    barrier_.add_jacobian_times(layout_, w, jw);
  }
  /// The barrier's stage equation, by implicit_barrier.hpp's active-set solve over the
  /// interface pairs at z's positions.
  void solve_implicit(Real, Real gamma, Real* z) override {
    if (!has_implicit_part()) return;
    collect_barrier_pairs(z);
    implicit_iterations_ += barrier_.solve(layout_, gamma, z);
    ++implicit_solves_;
  }
  long implicit_solves() const { return implicit_solves_; }
  long implicit_iterations() const { return implicit_iterations_; }

  /// The configuration of dual-criteria time stepping: the fluid's, the walls' and the solid's
  /// coupling sweeps take the pairs held at y's positions. The solid's own sweep (and its
  /// kernel correction), the interface normals, the barrier and density summation follow the
  /// positions: an updated-Lagrangian solid held over an advection step lost gate particles
  /// through the floor at t = 0.04 s (docs/integrators.md). Held for scenes with fluid, whose
  /// speed sets the advection step.
  bool can_hold_configuration() const override { return scene_.has_fluid(); }
  void hold_configuration(const Real* y) override {
    release_configuration();
    unpack(y);
    if (neighbors_.update(position_, layout_.n_moving)) check_clumping();
    for_each_sweep([&](PairPass<D>& pass) { pass.hold(neighbors_, fields_); });
    configuration_held_ = true;
  }
  void release_configuration() override {
    for_each_sweep([](PairPass<D>& pass) { pass.release(); });
    configuration_held_ = false;
  }
  /// StepLimits::advection_step at the fastest particle, with the scene's velocity scale as the
  /// reference speed.
  Real max_advection_step(Real, const Real* y) override {
    return StepLimits::advection_step(min_smoothing_length_, max_speed(y), scene_.velocity_scale, kinematic_viscosity());
  }

  /// The slow part's limit: the fluid's sound speed in place of the solid's waves.
  Real max_slow_step(Real, const Real* y) override { return counted(max_step(y, slow_speed(), limits_, &bound_)); }
  /// As OdeSystem's, the limit that sets the step counted once.
  Real max_multirate_step(Real, const Real* y, int substeps) override {
    const Real slow = max_step(y, slow_speed(), limits_, &bound_);
    if (substeps <= 0) return counted(slow);
    StepLimits::Bound stable_bound{};
    const Real stable = substeps * max_step(y, signal_speed(), limits_, &stable_bound);
    if (!(stable < slow)) return counted(slow);
    bound_ = stable_bound;
    return counted(stable);
  }

  Real max_stable_step(Real, const Real* y) override { return counted(max_step(y, signal_speed(), limits_, &bound_)); }
  /// How often each limit set the step asked for (max_stable_step and max_slow_step: once per
  /// step of a CFL-limited pc run, once per step attempt of an adaptive ARKode run), by
  /// StepLimits::Bound.
  const std::array<long, 3>& step_bounds() const { return step_bounds_; }
  /// The solid's sub-step, at its own CFL number (the fluid's forces are held over it).
  Real max_fast_step(Real, const Real* y) override { return max_step(y, signal_speed(), substep_limits_); }

  /// The slow part's fastest wave: the fluid's sound speed where there is fluid.
  Real slow_speed() const { return scene_.has_fluid() ? scene_.fluid.sound_speed : signal_speed(); }
  /// The fastest wave of the scene: the fluid's sound speed or the solid's P wave.
  Real signal_speed() const {
    return std::max(scene_.has_fluid() ? scene_.fluid.sound_speed : 0.0, scene_.has_solid() ? scene_.solid.wave_speed() : 0.0);
  }
  /// The step of CFL number 1 for particles at rest, h_min / c: fixed steps are quoted as
  /// multiples of it (the integrator studies' "CFL number").
  Real unit_cfl_step() const { return min_smoothing_length_ / signal_speed(); }

  void component_scales(Real* scale) const override {
    const std::size_t nr = std::size_t(D * layout_.n_moving);
    std::fill(scale, scale + nr, scene_.spacing);
    std::fill(scale + nr, scale + 2 * nr, scene_.velocity_scale);
    const Real rho_scale = scene_.has_fluid() ? scene_.fluid.rest_density : scene_.solid.rest_density;
    std::fill(scale + 2 * nr, scale + layout_.stress_offset(), rho_scale);
    std::fill(scale + layout_.stress_offset(), scale + size(), scene_.stress_scale);
  }

  /// The predictor-corrector's update: explicit for every field but the solid stress, which
  /// follows Eq. 28 (semi-implicit in the rotation) with D and W of the rate just evaluated.
  /// y0 and y_out may be the same vector: each particle's stress is read before it is written.
  /// A part has the stress block whole or not at all.
  void increment(const Real* y0, Real dt, const Real* rate, Real* y_out, const ComponentRanges& part) override {
    if (!scene_.has_solid() || !scene_.solid_options.semi_implicit_stress) {
      OdeSystem::increment(y0, dt, rate, y_out, part);
      return;
    }
    const std::size_t explicit_end = layout_.stress_offset();
    bool stress = false;
    for (const ComponentRange& range : part) {
      if (range.end <= explicit_end) continue;
      if (range.begin > explicit_end || range.end != size())
        throw std::logic_error("an increment takes the solid's stresses whole or not at all");
      stress = true;
    }
    const Index begin = layout_.solid_begin, end = stress ? layout_.n_moving : begin;
    // One region for all loops (they write disjoint parts of y_out; docs/performance.md, "Fewer
    // parallel regions"). Eq. 28 costs tens of operations a particle: worth a team for any solid.
#pragma omp parallel if (stress || worth_a_team(component_count(part)))
    {
      for (const ComponentRange& range : part) {
#pragma omp for schedule(static) nowait
        for (std::size_t k = range.begin; k < std::min(range.end, explicit_end); ++k) y_out[k] = y0[k] + dt * rate[k];
      }
#pragma omp for schedule(static)
      for (Index i = begin; i < end; ++i) {
        const Index k = i - begin;
        const Mat<D> S = semi_implicit_stress<D>(unpack_symmetric<D>(layout_.stress(y0, i)), strain_term_[k], spin_[k], dt);
        pack_symmetric<D>(S, layout_.stress(y_out, i));
      }
    }
  }

  bool finishes_stages() const override { return bool(summation_pass_); }
  void finish_stage(Real, Real* y) override {
    if (!summation_pass_) return;
    unpack(y);
    if (neighbors_.update(position_, layout_.n_moving)) check_clumping();
    summed_density_ = y + layout_.density_offset();
    summation_pass_->run(neighbors_, fields_);
  }

  long evaluations() const { return evaluations_; }
  double seconds() const { return seconds_; }
  long neighbor_builds() const { return neighbors_.builds(); }
  std::size_t neighbor_pairs() const { return neighbors_.total_pairs(); }

 private:
  /// f's evaluation plan (plan_, built by build_passes): its sweeps in the order they run, each
  /// writing the rates of its particles [begin, end), or a field of theirs that the sweeps after
  /// it read. The fast part of a multi-rate step runs the fast sweeps, the slow part the slow
  /// ones, both the `every` ones; an `add` sweep adds to the rates a `store` sweep of its
  /// particles stored before it in the same evaluation, or to zero where none ran. Before the
  /// sweeps, every evaluation unpacks y's fields (with the terms' initialize), updates the
  /// neighbour list and the interface normals (begin_evaluation).
  enum class Part { slow, fast, every };
  enum class Writes { store, add, fields };
  struct Sweep {
    std::unique_ptr<PairPass<D>> pass;
    Index begin, end;         // the particles it writes for
    NeighborRange neighbors;  // the neighbours it sums over: all, or one kind (the solid's own, the fluid)
    Part part;
    Writes writes;
    bool held;  // takes the pairs hold_configuration() holds; false: follows the positions
  };
  void add_sweep(Sweep sweep) {
    sweep.pass->neighbors = sweep.neighbors;
    plan_.push_back(std::move(sweep));
  }

  /// What every evaluation does first: the fields of y, the neighbour list, the normals. The
  /// fast part reads the solid's fields alone and needs no normals. (The list is checked against
  /// the positions it was built at, so one rebuilt with stale fluid positions during the fast
  /// part's sub-steps is still rebuilt as soon as the fluid has moved too far from them.)
  std::chrono::steady_clock::time_point begin_evaluation(const Real* y, Real* ydot, bool fast_part = false) {
    const auto start = std::chrono::steady_clock::now();
    // Only the solid has moved since the last evaluation when this one is the fast part's.
    const Index moved_begin = fast_part ? layout_.solid_begin : 0;
    unpack(y, moved_begin, fast_part ? layout_.n_moving : layout_.n_total);
    // A held configuration's sweeps do not read the list; the colour normals do.
    if ((!configuration_held_ || normal_pass_) && neighbors_.update(position_, layout_.n_moving, moved_begin))
      check_clumping();
    target_.drdt = ydot + layout_.position_offset();
    target_.dvdt = ydot + layout_.velocity_offset();
    target_.drhodt = ydot + layout_.density_offset();
    target_.dSdt = ydot + layout_.stress_offset();
    if (!fast_part) update_normals();
    return start;
  }
  /// Rates of particles [rates_begin, n_moving) were written (the fast part's: the solid's).
  void end_evaluation(Real* ydot, std::chrono::steady_clock::time_point start, Index rates_begin = 0) {
    hold_clamped(ydot);
    check_rates(ydot, rates_begin);
    ++evaluations_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  /// Sets the barrier's 1/dt_b to zero for one evaluation (f_E of the ImEx split).
  struct BarrierOff {
    Real& inv_step;
    Real kept;
    explicit BarrierOff(Real& s) : inv_step(s), kept(s) { inv_step = 0.0; }
    ~BarrierOff() { inv_step = kept; }
  };

  /// The barrier's pairs at y's positions: the moving particles' fields, the neighbour list
  /// (rebuilt if they moved beyond its skin) and the interface normals of y.
  void collect_barrier_pairs(const Real* y) {
    unpack(y, 0, layout_.n_moving);
    if (neighbors_.update(position_, layout_.n_moving)) check_clumping();
    update_normals();
    barrier_.collect(neighbors_, interface_, position_.data(), normal_.data(), smoothing_length_.data(),
                     scene_.particles.mass.data(), layout_.solid_begin, scene_.clamp_begin, inv_barrier_dt_,
                     scene_.solid_options.barrier_pair_masses);
  }

  Real counted(Real step) {
    ++step_bounds_[std::size_t(bound_)];
    return step;
  }

  /// The explicit limits (METHOD §5a) for waves of speed c, from the rates of the last evaluation.
  Real max_step(const Real* y, Real c, const StepLimits& limits, StepLimits::Bound* bound = nullptr) const {
    return limits.max_step(min_smoothing_length_, c, max_speed(y), a_max_, kinematic_viscosity(), bound);
  }
  Real max_speed(const Real* y) const {
    Real v_max = 0.0;
    const Index M = layout_.n_moving;
#pragma omp parallel for schedule(static) reduction(max : v_max) if (worth_a_team(std::size_t(D * M)))
    for (Index i = 0; i < M; ++i) v_max = std::max(v_max, layout_.velocity(y, i).norm());
    return v_max;
  }
  Real kinematic_viscosity() const {
    return scene_.has_fluid() ? scene_.fluid.dynamic_viscosity / scene_.fluid.rest_density : 0.0;
  }
  /// f(pass) for every sweep a held configuration holds (Sweep::held).
  template <class F> void for_each_sweep(F f) {
    for (const Sweep& s : plan_)
      if (s.held) f(*s.pass);
  }

  /// Runs the plan's sweeps of `parts`, in the plan's order. An `add` sweep with no `store`
  /// sweep of its particles before it among them starts from zero rates.
  void run_plan(std::initializer_list<Part> parts) {
    auto runs = [&](const Sweep& s) {
      return s.part == Part::every || std::find(parts.begin(), parts.end(), s.part) != parts.end();
    };
    for (auto s = plan_.begin(); s != plan_.end(); ++s) {
      if (!runs(*s)) continue;
      const bool stored = std::any_of(plan_.begin(), s, [&](const Sweep& e) {
        return runs(e) && e.writes == Writes::store && e.begin == s->begin && e.end == s->end;
      });
      if (s->writes == Writes::add && !stored) zero_rates(s->begin, s->end);
      s->pass->run(neighbors_, fields_);
    }
  }
  /// Zero rates for particles [begin, end) (positions and velocities of the moving ones, densities,
  /// the solid's stresses).
  void zero_rates(Index begin, Index end) {
    const Index F = layout_.solid_begin, M = layout_.n_moving;
    const Index moving_end = std::min(end, M), solid_begin = std::max(begin, F);
    if (moving_end > begin) {
      std::fill(target_.drdt + D * begin, target_.drdt + D * moving_end, 0.0);
      std::fill(target_.dvdt + D * begin, target_.dvdt + D * moving_end, 0.0);
    }
    std::fill(target_.drhodt + begin, target_.drhodt + end, 0.0);
    if (moving_end > solid_begin)
      std::fill(target_.dSdt + sym_components<D> * (solid_begin - F), target_.dSdt + sym_components<D> * (moving_end - F), 0.0);
  }

  /// The scene's term `name` as an optional term of a pass: held when the scene has it.
  template <Term name, class T> OptionalTerm<name, T> when(T term) const {
    return {{}, scene_.has(name) ? std::optional(term) : std::nullopt};
  }

  template <class Kernel> void choose_smoothing() {
    if (scene_.variable_spacing()) {
      build_passes<Kernel>(PairMeanSmoothing<D, Kernel>{smoothing_length_.data()});
    } else
      build_passes<Kernel>(UniformSmoothing<Kernel>{Kernel(scene_.options.smoothing_length)});
  }

  template <class Kernel, class Smoothing> void build_passes(const Smoothing& kernel) {
    const auto& s = scene_;
    const Index M = layout_.n_moving, N = layout_.n_total, F = layout_.solid_begin;
    inv_barrier_dt_ = s.has(Term::barrier_force) ? 1.0 / s.solid_options.barrier_dt : 0.0;
    if (s.has(Term::barrier_force) && !(s.solid_options.barrier_dt > 0.0))
      throw std::logic_error("the barrier force needs a characteristic step");
    const Real* inv_barrier_dt = &inv_barrier_dt_;
    const Real solid_c = s.has_solid() ? s.solid.sound_speed() : 0.0;
    const NeighborRange all_neighbors{}, fluid_neighbors{0, F}, solid_neighbors{F, M};
    // The fluid's pairs with each other evaluated once for both particles (half the work;
    // docs/performance.md, "Symmetric sweeps"), those with walls and solid from the fluid's side.
    if (s.has_fluid()) add_sweep({make_pass_of<SymmetricTermsPass, D, compiled_term_sets>(
        0, F, kernel, StoreMovingRates<D>{&target_}, std::tuple<PressureForce<D>>{},
        when<Term::continuity>(Continuity<D>{}),
        when<Term::laminar_viscosity>(LaminarViscosity<D>{s.fluid.dynamic_viscosity}),
        when<Term::artificial_viscosity>(ArtificialViscosity<D>{s.options.alpha, s.fluid.sound_speed, solid_c, s.options.wall_alpha}),
        when<Term::xsph>(Xsph<D>{s.options.xsph_epsilon, Kind::fluid}),
        when<Term::barrier_force>(BarrierOnFluid<D>{inv_barrier_dt, s.solid_options.barrier_pair_masses}),
        when<Term::gravity>(Gravity<D>{s.gravity})), 0, F, all_neighbors, Part::slow, Writes::store, true});
    // The walls' density rates (dummy_walls.hpp) from every neighbour.
    if (N > M) add_sweep({make_pass<D>(M, N, kernel, StoreDensityRate<D>{&target_}, std::tuple<Continuity<D>>{}), M, N,
                          all_neighbors, Part::slow, Writes::store, true});
    if (M > F) {
      // The solid in two sweeps: its own stress waves from its solid neighbours (the fast part
      // of a multi-rate step), then the coupling to the fluid (slow). Fluid and solid see each
      // other in the continuity and momentum sums (METHOD §4); the solid's strain rate and
      // artificial stress come from the solid alone (a fluid slipping past must not shear it).
      // Walls do not act on the solid.
      const Real l0 = s.solid_options.particle_spacing > 0.0 ? s.solid_options.particle_spacing : s.spacing;
      const Real W_l0 = Kernel(s.smoothing_length_of(F)).value(l0);
      const ArtificialViscosity<D> viscosity{s.options.alpha, s.fluid.sound_speed, solid_c};
      const bool corrected = s.has(Term::kernel_correction);
      if (corrected && !s.has(Term::continuity))
        throw std::logic_error("the kernel correction corrects the continuity sum: it needs density by continuity");
      const auto xsph = when<Term::xsph>(Xsph<D>{s.options.xsph_epsilon, Kind::solid});
      if (corrected) {
        // C_i at the current positions, and sigma_i C_i / rho_i^2 for the solid's stress force in
        // both parts (its own sweep and the coupling): a field, ahead of the sweeps that read it.
        add_sweep({make_pass<D>(F, M, kernel, StoreKernelCorrection<D>{kernel_correction_.data(), stress_over_rho2_.data()},
                                std::tuple<KernelMoment<D>>{}),
                   F, M, solid_neighbors, Part::every, Writes::fields, false});
      }
      std::unique_ptr<PairPass<D>> solid;
      if (s.has(Term::total_lagrangian)) {
        NeighborList<D> initial(s.domain_min, s.domain_max, 2.0 * s.options.smoothing_length, 0.0);
        if (s.variable_spacing()) initial.use_pair_cutoffs(smoothing_length_);
        solid = std::make_unique<TotalLagrangianSolid<D, Smoothing, StoreSolidRates<D>>>(
            F, M, kernel, StoreSolidRates<D>{&target_}, s.particles.position, s.particles.mass.data(),
            s.particles.density.data(), std::move(initial), JaumannStressRate<D>{s.solid.shear_modulus},
            when<Term::artificial_viscosity>(viscosity).term, xsph.term,
            s.solid_options.hourglass_control > 0.0
                ? std::optional(HourglassControl<D>{s.solid_options.hourglass_control * s.solid.youngs_modulus()})
                : std::nullopt);
      } else {
        // Each solid pair evaluated once, as the fluid's (the stress force, the artificial stress
        // and viscosity are equal and opposite, the velocity gradient's pair part is the same).
        solid = make_pass_of<SymmetricTermsPass, D, compiled_term_sets>(
            F, M, kernel, StoreSolidRates<D>{&target_},
            std::tuple<SolidStressForce<D>, VelocityGradient<D>, JaumannStressRate<D>>{{}, {}, {s.solid.shear_modulus}},
            when<Term::continuity>(Continuity<D>{}),
            when<Term::artificial_stress>(ArtificialStress<D>(1.0 / W_l0, s.solid_options.artificial_stress_n,
                                                             s.solid_options.artificial_stress_e, N)),
            when<Term::artificial_viscosity>(viscosity), xsph);
        // Two held particles (the clamp, which starts at rest and never moves) add only to their
        // accelerations and XSPH shifts, which hold_clamped() discards; their velocity gradient,
        // density and stress rates are sums of their relative velocity, zero. So their pairs are
        // skipped, the same bits: half the gate's solid pairs, a quarter of the plate's.
        solid->held_from = s.clamp_begin;
      }
      // Follows the positions (not held): an updated-Lagrangian solid held over an advection
      // step lost gate particles (hold_configuration).
      add_sweep({std::move(solid), F, M, solid_neighbors, Part::fast, Writes::store, false});
      if (s.has_fluid() || s.has(Term::gravity)) {
        auto coupling = make_pass<D, compiled_term_sets>(
            F, M, kernel, AddSolidCouplingRates<D>{&target_}, std::tuple<SolidStressForce<D>>{},
            when<Term::continuity>(Continuity<D>{}), when<Term::artificial_viscosity>(viscosity),
            when<Term::laminar_viscosity>(LaminarViscosity<D>{s.fluid.dynamic_viscosity}),  // the reaction to the fluid's drag
            when<Term::barrier_force>(BarrierReaction<D>{inv_barrier_dt, s.solid_options.barrier_pair_masses}), when<Term::gravity>(Gravity<D>{s.gravity}));
        add_sweep({std::move(coupling), F, M, fluid_neighbors, Part::slow, Writes::add, true});
      }
      if (s.has(Term::barrier_force) && s.solid_options.normals == InterfaceNormals::colour)
        normal_pass_ = make_pass<D>(F, M, kernel, StoreColourNormal<D>{&on_interface_, normal_.data()},
                                    std::tuple<ColourGradient<D>>{});
    }
    if (s.has(Term::density_summation)) {
      Real unit_self_weight, unused;
      Kernel(1.0).evaluate(0.0, unit_self_weight, unused);
      const Real solid_mass_factor = s.has_solid() ? s.fluid.rest_density / s.solid.rest_density : 1.0;
      summation_pass_ = make_pass<D>(0, F, kernel, StoreDensity<D>{&summed_density_},
                                     std::tuple<DensitySummation<D>>{{unit_self_weight, solid_mass_factor}});
    }
  }

  /// Interface normals from the current positions: Eq. 39-40 along the interface chains, or the
  /// colour gradient.
  void update_normals() {
    if (!scene_.has(Term::barrier_force)) return;
    if (normal_pass_) {
      normal_pass_->run(neighbors_, fields_);
    } else if constexpr (D == 2) {
      ordered_normals(scene_.interface_chains, position_.data(), normal_.data());
    } else {
      throw std::logic_error("ordered interface normals (Eq. 39-40) are 2D; use the colour normals in 3D");
    }
  }

  /// unpack() of particles [begin, end) only (the fast part reads the solid alone), then the
  /// terms' initialize for them. One parallel region whose loops meet at barriers: a region
  /// costs a few microseconds to start and join, as much as a small scene's work in it
  /// (docs/performance.md, "Fewer parallel regions").
  void unpack(const Real* y, Index begin, Index end) {
    const Index F = layout_.solid_begin, M = layout_.n_moving;
    fields_.rho = y + layout_.density_offset();
    const Real* rho = fields_.rho;
    const Real* m = scene_.particles.mass.data();
#pragma omp parallel
    {
#pragma omp for schedule(static) nowait
      for (Index i = begin; i < std::min(end, M); ++i) {
        position_[i] = layout_.position(y, i);
        velocity_[i] = layout_.velocity(y, i);
      }
      compute_pressure(rho, begin, end);
#pragma omp for schedule(static) nowait
      for (Index i = begin; i < end; ++i) {
        volume_[i] = m[i] / rho[i];
        p_over_rho2_[i] = pressure_[i] / (rho[i] * rho[i]);
      }
#pragma omp for schedule(static)
      for (Index i = std::max(begin, F); i < std::min(end, M); ++i) {
        deviatoric_[i] = unpack_symmetric<D>(layout_.stress(y, i));
        const Mat<D> sigma = deviatoric_[i] - pressure_[i] * Mat<D>::Identity();
        stress_over_rho2_[i] = sigma / (rho[i] * rho[i]);
      }
      for (const Sweep& s : plan_) s.pass->initialize(fields_, begin, end);
    }
  }

  /// Pressures of particles [begin, end); walls (all of them, as they copy fluid pressures) when
  /// the range reaches them. Called inside unpack()'s parallel region: its loops share the work
  /// of that region's threads and end at barriers.
  void compute_pressure(const Real* rho, Index begin, Index end) {
    const auto& P = scene_.particles;
    const Index M = layout_.n_moving, N = layout_.n_total, F = layout_.solid_begin;
    const bool free_surface = scene_.has(Term::free_surface);
#pragma omp for schedule(static) nowait
    for (Index i = begin; i < std::min(end, F); ++i) {
      const Real p = eos_.pressure(rho[i]);
      pressure_[i] = free_surface ? free_surface_.pressure(rho[i], p) : p;
    }
#pragma omp for schedule(static)
    for (Index i = std::max(begin, F); i < std::min(end, M); ++i) pressure_[i] = solid_eos_.pressure(rho[i]);
    if (end <= M) return;
#pragma omp for schedule(static)
    for (Index i = M; i < N; ++i)
      if (P.pressure_source[i] == i) pressure_[i] = DummyWalls::wall_pressure(eos_.pressure(rho[i]));
#pragma omp for schedule(static)
    for (Index i = M; i < N; ++i)
      if (P.pressure_source[i] != i) pressure_[i] = pressure_[P.pressure_source[i]];
  }

  /// Clamped solid particles are held in place: zero position and velocity rates. Their density
  /// and stress still evolve from the motion around them, so the clamp carries the bending
  /// moment at the root (as SPHinXsys and PySPH constrain only the motion of a clamped part).
  void hold_clamped(Real* ydot) const {
    for (Index i = scene_.clamp_begin; i < layout_.n_moving; ++i) {
      layout_.position(ydot, i).setZero();
      layout_.velocity(ydot, i).setZero();
    }
  }

  /// A weakly compressible fluid or an elastic solid keeps its density within a few per cent, so
  /// its number of neighbour pairs cannot grow several-fold: when it does, particles have
  /// clumped (a numerical instability). Stopped here, before the pair loops turn quadratic.
  void check_clumping() {
    const std::size_t pairs = neighbors_.total_pairs();
    if (first_pairs_ == 0) first_pairs_ = pairs;
    if (pairs > 4 * first_pairs_)
      throw DivergenceError("particles clumped: " + std::to_string(pairs) + " neighbour pairs, over 4 times the " +
                            std::to_string(first_pairs_) + " of the first list");
  }

  /// Finds the largest acceleration (for the force step limit) and stops a diverging run.
  void check_rates(const Real* ydot, Index begin) {
    Real a_max = 0.0;
    bool finite = true;
    const Index M = layout_.n_moving;
    // A square root and two finiteness tests a particle: a team from half the usual count of
    // values (docs/performance.md, "Fewer parallel regions").
#pragma omp parallel for schedule(static) reduction(max : a_max) reduction(&& : finite) \
    if (worth_a_team(2 * std::size_t((D + 1) * (M - begin))))
    for (Index i = begin; i < M; ++i) {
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
  std::vector<Real> smoothing_length_;  // per particle
  Real min_smoothing_length_ = 0.0;
  std::size_t first_pairs_ = 0;  // neighbour pairs of the first list this run built
  std::vector<Vec<D>> normal_;          // interface normals (zero elsewhere)
  std::vector<char> on_interface_;
  EquationOfState eos_, solid_eos_;
  FreeSurface free_surface_;
  StepLimits limits_, substep_limits_;
  std::vector<Vec<D>> position_, velocity_;
  std::vector<Real> pressure_, volume_, p_over_rho2_;
  std::vector<Mat<D>> deviatoric_, stress_over_rho2_;
  std::vector<Mat<D>> strain_term_, spin_;  // per solid particle, from the last evaluation
  std::vector<Mat<D>> kernel_correction_;   // C_i (kernel_correction.hpp); empty unless the option is on
  ParticleFields<D> fields_;
  RateTarget<D> target_;
  std::vector<Sweep> plan_;
  std::unique_ptr<PairPass<D>> summation_pass_, normal_pass_;
  Real* summed_density_ = nullptr;  // where summation_pass_ stores: the densities of the state finish_stage finishes
  Real a_max_ = 0.0;
  StepLimits::Bound bound_ = StepLimits::Bound::sound_speed;  // of the last step asked for
  std::array<long, 3> step_bounds_{};
  bool configuration_held_ = false;  // hold_configuration()
  Real inv_barrier_dt_ = 0.0;  // 1 / dt_b, read by the barrier's terms; 0 while f_E is evaluated
  std::vector<Index> interface_;  // the interface particles, sorted
  ImplicitBarrier<D> barrier_;
  long implicit_solves_ = 0, implicit_iterations_ = 0;
  long evaluations_ = 0;
  double seconds_ = 0.0;
};

template <int D>
SphRhs<D>::SphRhs(const Scene<D>& scene)
    : scene_(scene),
      layout_{scene.n_moving, scene.particles.size(), scene.solid_begin},
      neighbors_(scene.domain_min, scene.domain_max, 2.0 * scene.options.smoothing_length,
                 scene.options.neighbor_skin),
      smoothing_length_(std::size_t(scene.particles.size()), scene.options.smoothing_length),
      eos_{scene.fluid.rest_density, scene.fluid.sound_speed},
      solid_eos_{scene.solid.rest_density, scene.has_solid() ? scene.solid.sound_speed() : 0.0},
      free_surface_{scene.options.free_surface_threshold * scene.fluid.rest_density} {
  const auto& P = scene.particles;
  const Index n = P.size();
  if (!(scene.solid_begin >= 0 && scene.solid_begin <= scene.clamp_begin && scene.clamp_begin <= scene.n_moving &&
        scene.n_moving <= n))
    throw std::logic_error("scene particle ranges are inconsistent");
  for (Index i = 0; i < n; ++i)  // the passes pick neighbours of a kind by index range
    if (P.kind[i] != (i < scene.solid_begin ? Kind::fluid : i < scene.n_moving ? Kind::solid : Kind::wall))
      throw std::logic_error("particles must be stored by kind: fluid, then solid, then walls");
  for (Index i = scene.clamp_begin; i < scene.n_moving; ++i)  // held in place (hold_clamped)
    if (P.velocity[i] != Vec<D>::Zero()) throw std::logic_error("clamped particles must start at rest");
  if (scene.has_solid() && !(scene.solid.rest_density > 0.0))
    throw std::logic_error("scene has solid particles but no solid material (set solid_begin = n_moving for fluid only)");
  if (scene.variable_spacing()) {
    if (P.smoothing_length.size() != std::size_t(n)) throw std::logic_error("one smoothing length per particle");
    smoothing_length_ = P.smoothing_length;
    neighbors_.use_pair_cutoffs(smoothing_length_);
  }
  min_smoothing_length_ = *std::min_element(smoothing_length_.begin(), smoothing_length_.end());
  if (*std::max_element(smoothing_length_.begin(), smoothing_length_.end()) > scene.options.smoothing_length)
    throw std::logic_error("SphOptions::smoothing_length must be the largest smoothing length");
  normal_.assign(std::size_t(n), Vec<D>::Zero());
  on_interface_.assign(std::size_t(n), 0);
  for (const auto& chain : scene.interface_chains)
    for (Index i : chain) {
      if (i < scene.solid_begin || i >= scene.n_moving) throw std::logic_error("interface particles must be solid");
      on_interface_[i] = 1;
    }
  for (Index i = 0; i < n; ++i)
    if (on_interface_[i]) interface_.push_back(i);
  position_ = P.position;
  velocity_.assign(std::size_t(n), Vec<D>::Zero());
  pressure_.assign(std::size_t(n), 0.0);
  volume_.assign(std::size_t(n), 0.0);
  p_over_rho2_.assign(std::size_t(n), 0.0);
  deviatoric_.assign(std::size_t(n), Mat<D>::Zero());
  stress_over_rho2_.assign(std::size_t(n), Mat<D>::Zero());
  if (scene.has(Term::kernel_correction)) kernel_correction_.assign(std::size_t(n), Mat<D>::Identity());
  strain_term_.assign(std::size_t(layout_.n_solid()), Mat<D>::Zero());
  spin_.assign(std::size_t(layout_.n_solid()), Mat<D>::Zero());
  fields_ = {position_.data(),         velocity_.data(),          nullptr,
             pressure_.data(),         P.mass.data(),             smoothing_length_.data(),
             P.kind.data(),            volume_.data(),            p_over_rho2_.data(),
             deviatoric_.data(),       stress_over_rho2_.data(),  normal_.data(),
             kernel_correction_.empty() ? nullptr : kernel_correction_.data()};
  target_.solid_begin = layout_.solid_begin;
  target_.strain_term = strain_term_.data();
  target_.spin = spin_.data();
  limits_.cfl = scene.options.cfl;
  substep_limits_ = limits_;  // the same limits but for the CFL number
  substep_limits_.cfl = scene.options.substep_cfl;
  if (scene.options.kernel == KernelKind::wendland_c2)
    choose_smoothing<WendlandC2<D>>();
  else
    choose_smoothing<CubicSpline<D>>();
}

extern template class SphRhs<2>;
extern template class SphRhs<3>;

}  // namespace sphfsi
