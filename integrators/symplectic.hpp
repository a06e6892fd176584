#pragma once
#include <optional>
#include <string>
#include <vector>

#include "integrators/integrator.hpp"
#include "integrators/stepping_rules.hpp"

namespace sphfsi {

/// The schemes SPH codes run, over the positions q and the rest p of y (velocities v,
/// densities rho, stresses S; OdeSystem::kinematics). f_q is a position's rate: its velocity
/// plus what the system adds (XSPH), written s = f_q - v below.
///
/// kdk: leapfrog kick-drift-kick (velocity Verlet), one evaluation a step:
///   p_{n+1/2} = p_n + dt/2 f_p(n);   q_{n+1} = q_n + dt (v_{n+1/2} + s(n));
///   f(n+1) = f(q_{n+1}, p_{n+1/2});  p_{n+1} = p_{n+1/2} + dt/2 f_p(n+1).
/// The rate of step n+1 is taken at the half-kicked p and reused by the next step's first kick.
/// Second order, symplectic and stable on the imaginary axis up to |lambda dt| < 2 where rates
/// depend on positions alone; first order in the terms that depend on velocities or densities
/// (viscosity, XSPH, the continuity equation, the stress rate), which it lags by half a step.
///
/// kdk2: the two-evaluation form of the leapfrog, partitioned as the waves of SPH need it: the
/// velocities v are kicked, everything else Q (positions, densities, stresses) drifts with its
/// rate taken at the half-kicked velocities:
///   v_{n+1/2} = v_n + dt/2 f_v(n);   Q_{n+1} = Q_n + dt f_Q(Q_n, v_{n+1/2});
///   f(n+1) = f(Q_{n+1}, v_{n+1/2});  v_{n+1} = v_{n+1/2} + dt/2 f_v(n+1).
/// The acoustic and elastic waves of a weakly compressible fluid and a hypoelastic solid run
/// between v and (rho, S), so kdk, which kicks rho and S with v, is not symplectic for them and
/// kdk2 is (Stormer-Verlet: stable up to |lambda dt| < 2 on them). The forces' dependence on
/// velocities is lagged as in kdk; the drifted fields' rates are taken at Q_n, first order in
/// their dependence on Q (the continuity equation's on positions).
///
/// symplectic: DualSPHysics' symplectic position Verlet, two evaluations a step:
///   q_{n+1/2} = q_n + dt/2 f_q(n);   p_{n+1/2} = p_n + dt/2 f_p(n);
///   v_{n+1} = v_n + dt f_v(n+1/2), and the stresses alike;
///   q_{n+1} = q_{n+1/2} + dt/2 (v_{n+1} + s(n+1/2));
///   rho_{n+1} = rho_n (2 - e) / (2 + e),   e = -dt f_rho(n+1/2) / rho_{n+1/2}.
/// Second order.
///
/// verlet: DualSPHysics' Verlet scheme, one evaluation a step, three time levels:
///   q_{n+1} = q_n + dt f_q(n) + dt^2/2 f_v(n);   p_{n+1} = p_{n-1} + 2 dt f_p(n),
/// and every verlet_steps-th step (the first one included) p_{n+1} = p_n + dt f_p(n), which
/// keeps the two interleaved levels from drifting apart. That step errs by O(dt^2) on the level
/// it starts; at an even verlet_steps the next one discards that level (second order), at an
/// odd one it carries on and the errors add up (first order). Where the step changes (dt = auto, a
/// step shortened to an output time), 2 dt is the last step plus this one (DualSPHysics takes
/// twice the present step).
///
/// dual: dual-criteria time stepping (Zhang, Rezavand & Hu 2020, SPHinXsys): advection steps
/// of advection_cfl times the system's advection step (h over the flow's speed, at least its
/// reference speed, OdeSystem::max_advection_step), over each of which the system holds its
/// pair configuration (neighbours, kernel values and gradients) from the step's start; inside
/// it, acoustic steps of kdk2 at the stability limit (or the fixed dt), as many equal ones as
/// the advection step needs. The held configuration makes it an approximation of f: the pairs
/// lag the positions by up to one advection step. With a fixed dt an advection step is the
/// largest whole number of them, at least one.
///
/// Multi-rate kdk2 and dual (substeps != 1, a system with a fast part): the fast part (a
/// solid's own waves) is sub-cycled inside each step as multiple time stepping (r-RESPA) does
/// for molecular dynamics, the slow rate as impulses (SPHinXsys holds the fluid's force on its
/// solid over the sub-steps instead, which errs where that force depends on the solid's
/// positions: docs/integrators.md). The slow rate f_s kicks every velocity
/// by dt/2 at both ends of the step; in between the slow part's other components drift with
/// f_s at the half-kicked velocities, and the fast part takes m kdk2 sub-steps of h = dt/m with
/// its own rate f_f plus that slow drift rate (the coupling's density rate on a solid):
///   v += dt/2 f_s(n);  Q_s += dt f_s(Q_n, v);  m times: v_f += h/2 f_f, Q_f += h (f_f + f_s), v_f += h/2 f_f;
///   v += dt/2 f_s(n+1),
/// each f_f of the sub-step's own state, the last of them and f_s(n+1) at the same point. With
/// m = 1 it is kdk2 on f_s + f_f. m = substeps, or (substeps = 0) as many as the fast part's
/// limit needs (OdeSystem::max_fast_step) at a step from the slow part's
/// (OdeSystem::max_multirate_step: with m fixed, at most m stable steps).
///
/// Each takes a fixed dt or the system's stability limit at each step's start. The stresses
/// follow the system's increment (METHOD Eq. 28 where pc uses it), with D and W of the rate the
/// kick uses. ImEx (implicit = true): the stiff part f_I (velocities alone, its coefficients
/// from positions) is taken as in pc. kdk: the first kick explicitly with f_I(q_n, v_n), the
/// last by backward Euler, so a damping f_I = -lambda v multiplies v by
/// (1 - lambda dt/2) / (1 + lambda dt/2) a step, as in pc; symplectic: as pc, backward Euler over
/// the predictor, f_I at the midpoint in the corrector; verlet: backward Euler over the kick
/// from p_{n-1} (2 dt) or p_n (dt).
class SymplecticScheme final : public Integrator {
 public:
  enum class Kind { kdk, kdk2, symplectic, verlet, dual };
  SymplecticScheme(Kind kind, const IntegratorSettings& settings);
  /// The scheme an integrator name means ("kdk", "kdk2", "symplectic", "verlet", "dual"), if any.
  static std::optional<Kind> kind_named(const std::string& name);

  void initialize(OdeSystem& system, double t0, Real* y) override;
  bool advance_to(double t_out, const StopRequest& stop = nullptr) override;
  IntegratorState save() const override;
  IntegratorVectors save_vectors() const override;
  void restore(OdeSystem& system, const IntegratorState& state, const IntegratorVectors& vectors, Real* y) override;
  double time() const override { return t_; }
  IntegratorStats stats() const override { return stats_; }
  std::string name() const override;
  int order() const override { return kind_ == Kind::verlet && verlet_steps_ % 2 == 1 ? 1 : 2; }
  std::string notes() const override;

 private:
  void start(OdeSystem& system, double t0, Real* y);  // initialize() without evaluating
  /// One step toward t_out (dual: one advection step); DivergenceError names the step and time.
  void step_to(double t_out);
  /// One acoustic step toward t_end; known_limit > 0: the stability limit at y_, already asked.
  void acoustic_step(double t_end, double known_limit = 0.0);
  /// dual: holds the system's configuration at y_ (kept for a checkpoint in configuration_).
  void hold_configuration();
  void kdk_step(double dt);
  /// kdk2's step with the fast part sub-cycled m times (above).
  void multirate_kdk_step(double dt, int m);
  bool multirate() const { return substeps_ != 1; }
  /// The stability limit of a step: the slow part's when multi-rate.
  double stable_step();
  void symplectic_step(double dt);
  void verlet_step(double dt);
  /// f or f_E (ImEx) at (t, y) into rate_.
  void evaluate(double t, const Real* y);
  /// Multi-rate: the slow rate (f_s, or its f_E) at (t, y) into slow_; the fast one into fast_.
  void evaluate_slow(double t, const Real* y);
  void evaluate_fast(double t, const Real* y);
  /// rate_ (multi-rate: slow_) += f_I kept from the last implicit stage (ImEx).
  void add_implicit_rate();
  /// f(kq, kv) for every position component kq and the component kv of its velocity.
  template <class F> void for_each_position(F f) const;

  Kind kind_;
  bool implicit_;
  int verlet_steps_;
  double advection_cfl_;
  int substeps_;  // 1: single-rate; 0: from the limits
  StepLattice lattice_;
  OdeSystem* system_ = nullptr;
  Real* y_ = nullptr;
  double t_ = 0.0;
  OdeSystem::Kinematics kinematics_;
  // The components the kicks change: kdk, verlet: all but the positions; kdk2: the velocities;
  // symplectic: all but positions and densities. kdk2's drift changes the others.
  ComponentRanges kicked_, drifted_;
  // Multi-rate: the fast part's kicked and drifted components, and the slow part's drifted ones.
  ComponentRanges fast_kicked_, fast_drifted_, slow_drifted_;
  std::vector<Real> slow_, fast_;  // multi-rate: the last slow and fast rates
  std::vector<Real> rate_, implicit_rate_;
  // kdk: the point the kick's rate was taken at; symplectic: the midpoint; verlet: p_{n-1}.
  std::vector<Real> point_, scratch_;
  std::vector<Real> configuration_;  // dual: the state the configuration is held at
  IntegratorStats stats_;
};

}  // namespace sphfsi
