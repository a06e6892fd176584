#include "integrators/arkode_mri.hpp"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_mristep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "integrators/arkode_state.hpp"
#include "integrators/arkode_newton_krylov.hpp"
#include "integrators/threaded_nvector.hpp"

namespace sphfsi {

namespace {

/// The couplings of SUNDIALS 6.4 and an inner explicit table of the same order for each:
/// Knoth-Wolke 3 (three stages), and for order 4 Zonneveld 5-3-4, classical RK4 with a fifth
/// stage for its embedding, which the fixed fast steps leave out. The ImEx couplings take the
/// slow part's implicit part (OdeSystem::rhs_implicit) implicitly.
struct Coupling {
  const char* name;
  const char* inner_table;
  bool imex;
};
constexpr Coupling couplings[] = {{"ARKODE_MIS_KW3", "ARKODE_KNOTH_WOLKE_3_3", false},
                                  {"ARKODE_MRI_GARK_ERK33a", "ARKODE_KNOTH_WOLKE_3_3", false},
                                  {"ARKODE_MRI_GARK_ERK45a", "ARKODE_ZONNEVELD_5_3_4", false},
                                  {"ARKODE_IMEX_MRI_GARK3a", "ARKODE_KNOTH_WOLKE_3_3", true},
                                  {"ARKODE_IMEX_MRI_GARK3b", "ARKODE_KNOTH_WOLKE_3_3", true},
                                  {"ARKODE_IMEX_MRI_GARK4", "ARKODE_ZONNEVELD_5_3_4", true}};

/// An explicit Runge-Kutta method: a_ij, b_i, c_i, without the trailing stages of zero weight.
struct ExplicitTable {
  std::vector<std::vector<Real>> a;
  std::vector<Real> b, c;
  int order = 0;
  explicit ExplicitTable(const char* name) {
    ARKodeButcherTable t = ARKodeButcherTable_LoadERKByName(name);
    int stages = t->stages;
    while (stages > 1 && t->b[stages - 1] == 0.0) --stages;  // the embedding's own stages
    for (int i = 0; i < stages; ++i) {
      a.emplace_back(t->A[i], t->A[i] + i);
      b.push_back(t->b[i]);
      c.push_back(t->c[i]);
    }
    order = t->q;
    ARKodeButcherTable_Free(t);
  }
  int stages() const { return int(b.size()); }
};

}  // namespace

const std::vector<std::string>& ArkodeMri::coupling_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Coupling& c : couplings) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

struct ArkodeMri::Impl : ArkodeState {
  explicit Impl(const char* inner_table) : inner(inner_table) {}
  MRIStepInnerStepper inner_stepper = nullptr;
  void* mem = nullptr;  // MRIStep
  OdeSystem* system = nullptr;
  ComponentRanges fast, slow_only;     // the fast part's components, and the others
  ExplicitTable inner;                 // the fast part's method
  std::vector<std::vector<Real>> stage_rates;
  std::vector<Real> stage;             // a stage's state (only the fast part's components are read)
  std::vector<const Real*> r;          // MRIStep's forcing polynomial's coefficients
  std::vector<Real> weight;            // their integrals over a stage interval
  int substeps = 0;                    // fast steps per stage interval; 0: from fast_limit
  double fast_limit = 0.0;             // the fast part's step limit, set at each slow step
  long fast_evaluations = 0;           // of this run part
  long steps_taken = 0;                // of this run part (t = t0 + k H on the lattice)
  double t0 = 0.0;

  static Impl& of(MRIStepInnerStepper stepper) {
    void* content = nullptr;
    MRIStepInnerStepper_GetContent(stepper, &content);
    return *static_cast<Impl*>(content);
  }
  static int slow_rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    Impl& m = *static_cast<Impl*>(data);
    return m.call([&] { m.system->rhs_slow(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  // ImEx couplings: the slow part less its implicit part, and the implicit part.
  static int slow_explicit_rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    Impl& m = *static_cast<Impl*>(data);
    return m.call([&] { m.system->rhs_slow_explicit(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  static int slow_implicit_rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    Impl& m = *static_cast<Impl*>(data);
    return m.call([&] { m.system->rhs_implicit(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  /// The fast part's rate on all of y: it writes its own components; on the others it is zero
  /// by definition (MRIStep asks for it at the start of each slow step).
  static int fast_rhs(MRIStepInnerStepper stepper, realtype t, N_Vector y, N_Vector f, int) {
    Impl& m = of(stepper);
    return m.call([&] {
      Real* rate = N_VGetArrayPointer(f);
      m.evaluate_fast(t, N_VGetArrayPointer(y), rate);
      for_each_component(m.slow_only, [&](std::size_t k) { rate[k] = 0.0; });
    });
  }
  static int evolve(MRIStepInnerStepper stepper, realtype t0, realtype t_out, N_Vector y) {
    Impl& m = of(stepper);
    return m.call([&] { m.fast_steps(stepper, t0, t_out, N_VGetArrayPointer(y)); });
  }
  static int reset(MRIStepInnerStepper, realtype, N_Vector) { return 0; }  // keeps no history

  void evaluate_fast(Real t, const Real* y, Real* rate) {
    system->rhs_fast(t, y, rate);
    ++fast_evaluations;
  }

  /// z' = f_fast(z) + r(t) from t0 to t_out, r MRIStep's forcing polynomial: fixed steps of the
  /// inner table on the fast part's components alone. The other components have z' = r(t) and
  /// take its exact integral, one pass for the interval. Stage by stage, the inner table would
  /// integrate r exactly up to its own order: for the third-order couplings' quadratic r the same
  /// up to rounding.
  void fast_steps(MRIStepInnerStepper stepper, double t0, double t_out, Real* y) {
    realtype t_shift = 0.0, t_scale = 1.0;
    N_Vector* forcing = nullptr;
    int n_forcing = 0;
    MRIStepInnerStepper_GetForcingData(stepper, &t_shift, &t_scale, &forcing, &n_forcing);
    r.resize(std::size_t(n_forcing));  // grows once, then reused
    for (int p = 0; p < n_forcing; ++p) r[p] = N_VGetArrayPointer(forcing[p]);
    auto forcing_at = [&](std::size_t k, double tau) {  // r(t)_k by Horner's rule, tau = (t - t_shift) / t_scale
      Real v = 0.0;
      for (int p = n_forcing - 1; p >= 0; --p) v = v * tau + r[p][k];
      return v;
    };
    const int steps = substeps > 0 ? substeps : std::max(1, int(std::ceil((t_out - t0) / fast_limit - 1e-9)));
    const double h = (t_out - t0) / steps;
    const int s = inner.stages();
    // A stage's rate is completed with the forcing at its time in the pass that next reads it
    // (the next stage's state, or the step's update): one pass over the fast part per stage, not
    // two (bit-identical; docs/performance.md, "MRIStep's own inner stepper"). Each pass sums several
    // values per component, so the gate's few thousand are worth a team (`terms`).
    double tau_last = 0.0;  // the forcing's time of the stage last evaluated
    for (int n = 0; n < steps; ++n) {
      const double t = t0 + n * h;
      for (int i = 0; i < s; ++i) {
        const Real* z = y;
        if (i > 0) {
          Real* last = stage_rates[i - 1].data();
          for_each_component(fast, [&](std::size_t k) {
            last[k] += forcing_at(k, tau_last);
            Real sum = 0.0;
            for (int j = 0; j < i; ++j) sum += inner.a[i][j] * stage_rates[j][k];
            stage[k] = y[k] + h * sum;
          }, std::size_t(n_forcing + i));
          z = stage.data();
        }
        const double t_stage = t + inner.c[i] * h;
        tau_last = (t_stage - t_shift) / t_scale;
        evaluate_fast(t_stage, z, stage_rates[i].data());
      }
      Real* last = stage_rates[s - 1].data();
      for_each_component(fast, [&](std::size_t k) {
        last[k] += forcing_at(k, tau_last);
        Real sum = 0.0;
        for (int i = 0; i < s; ++i) sum += inner.b[i] * stage_rates[i][k];
        y[k] += h * sum;
      }, std::size_t(n_forcing + s));
    }
    // The integral of r from t0 to t_out: t_scale sum_p r_p (tau_1^(p+1) - tau_0^(p+1)) / (p + 1).
    const double tau0 = (t0 - t_shift) / t_scale, tau1 = (t_out - t_shift) / t_scale;
    weight.resize(std::size_t(n_forcing));
    for (int p = 0; p < n_forcing; ++p) weight[p] = t_scale * (std::pow(tau1, p + 1) - std::pow(tau0, p + 1)) / (p + 1);
    for_each_component(slow_only, [&](std::size_t k) {
      Real sum = 0.0;
      for (int p = 0; p < n_forcing; ++p) sum += weight[p] * r[p][k];
      y[k] += sum;
    }, std::size_t(n_forcing));
  }

  N_Vector atol = nullptr;           // ImEx: the Newton iteration's weights
  SUNLinearSolver linear = nullptr;  // ImEx: SPGMR on f_I's Jacobian-times-vector

  ~Impl() {
    if (mem) MRIStepFree(&mem);
    if (linear) SUNLinSolFree(linear);
    if (atol) N_VDestroy(atol);
    if (inner_stepper) MRIStepInnerStepper_Free(&inner_stepper);
  }
};

ArkodeMri::ArkodeMri(const std::string& coupling_name, const IntegratorSettings& settings)
    : coupling_(coupling_name), settings_(settings) {
  const auto* found = std::find_if(std::begin(couplings), std::end(couplings),
                                   [&](const Coupling& c) { return coupling_name == c.name; });
  if (found == std::end(couplings)) {
    std::ostringstream msg;
    msg << "unknown MRI coupling '" << coupling_name << "' (couplings:";
    for (const auto& n : coupling_names()) msg << ' ' << n;
    msg << ')';
    throw InputError(msg.str());
  }
  if (!(settings.fixed_step > 0.0)) throw InputError("the mri integrators take a fixed slow step: set dt");
  if (settings.substeps < 0) throw InputError("substeps must not be negative");
  inner_table_ = found->inner_table;
  imex_ = found->imex;
  MRIStepCoupling c = MRIStepCoupling_LoadTableByName(coupling_name.c_str());
  order_ = c->q;
  MRIStepCoupling_Free(c);
}

ArkodeMri::~ArkodeMri() = default;

bool ArkodeMri::is_imex(const std::string& coupling_name) {
  return std::any_of(std::begin(couplings), std::end(couplings),
                     [&](const Coupling& c) { return c.imex && coupling_name == c.name; });
}

void ArkodeMri::initialize(OdeSystem& system, double t0, Real* y) {
  if (!system.has_fast_part()) throw InputError("the mri integrators need a system with a fast part (fluid and solid)");
  impl_.reset();  // the previous run's ARKode memory and context first
  impl_ = std::make_unique<Impl>(inner_table_.c_str());
  Impl& m = *impl_;
  m.system = &system;
  m.fast = system.fast_components();
  m.slow_only = complement(m.fast, system.size());
  m.stage_rates.assign(std::size_t(m.inner.stages()), std::vector<Real>(system.size(), 0.0));
  m.stage.assign(y, y + system.size());
  m.substeps = settings_.substeps;
  m.t0 = t_ = t0;
  m.wrap(y, system.size());

  m.check(MRIStepInnerStepper_Create(m.context, &m.inner_stepper), "MRIStepInnerStepper_Create");
  m.check(MRIStepInnerStepper_SetContent(m.inner_stepper, &m), "MRIStepInnerStepper_SetContent");
  m.check(MRIStepInnerStepper_SetEvolveFn(m.inner_stepper, &Impl::evolve), "MRIStepInnerStepper_SetEvolveFn");
  m.check(MRIStepInnerStepper_SetFullRhsFn(m.inner_stepper, &Impl::fast_rhs), "MRIStepInnerStepper_SetFullRhsFn");
  m.check(MRIStepInnerStepper_SetResetFn(m.inner_stepper, &Impl::reset), "MRIStepInnerStepper_SetResetFn");

  m.mem = imex_ ? MRIStepCreate(&Impl::slow_explicit_rhs, &Impl::slow_implicit_rhs, t0, m.y, m.inner_stepper, m.context)
                : MRIStepCreate(&Impl::slow_rhs, nullptr, t0, m.y, m.inner_stepper, m.context);
  if (!m.mem) throw std::runtime_error("MRIStepCreate failed");
  m.check(MRIStepSetErrHandlerFn(m.mem, &ArkodeErrors::error_handler, static_cast<ArkodeErrors*>(&m)), "MRIStepSetErrHandlerFn");
  m.check(MRIStepSetUserData(m.mem, &m), "MRIStepSetUserData");
  if (system.finishes_stages()) {
    m.check(MRIStepSetPostprocessStageFn(m.mem, &finish_stage<Impl>), "SetPostprocessStageFn");
    m.check(MRIStepSetPostprocessStepFn(m.mem, &finish_stage<Impl>), "SetPostprocessStepFn");
  }
  if (imex_)
    attach_newton_krylov(m, {&MRIStepSVtolerances, &MRIStepSetLinearSolver, &MRIStepSetJacTimes, &MRIStepSetLSetupFrequency,
                             &MRIStepSetMaxNonlinIters},
                         settings_);
  MRIStepCoupling coupling = MRIStepCoupling_LoadTableByName(coupling_.c_str());
  const int set = MRIStepSetCoupling(m.mem, coupling);  // MRIStep keeps a copy
  MRIStepCoupling_Free(coupling);
  m.check(set, "MRIStepSetCoupling");
  m.check(MRIStepSetMaxNumSteps(m.mem, 1000000000L), "MRIStepSetMaxNumSteps");
  // Lagrange interpolation keeps past states only; the default Hermite one would evaluate rates
  // at the end of steps, and nothing here interpolates.
  m.check(MRIStepSetInterpolantType(m.mem, ARK_INTERP_LAGRANGE), "MRIStepSetInterpolantType");
  m.check(MRIStepSetFixedStep(m.mem, settings_.fixed_step), "MRIStepSetFixedStep");
}

bool ArkodeMri::advance_to(double t_out, const StopRequest& stop) {
  Impl& m = *impl_;
  const double H = settings_.fixed_step;
  constexpr double land = 1e-9;  // steps that land within this fraction of a step of t_out land on it
  while (t_ < t_out) {
    // Steps on the lattice t0 + k H (no drift); an output time between two of them gets a
    // shortened step to it, and the next step goes on to the lattice point (as pc does).
    const double lattice = m.t0 + double(m.steps_taken + 1) * H;
    const bool on_lattice = lattice <= t_out + land * H;
    double t_next = on_lattice ? lattice : t_out;
    if (std::abs(t_next - t_out) <= land * H) t_next = t_out;
    const double h = t_next - t_;
    if (settings_.substeps == 0) m.fast_limit = m.system->max_fast_step(t_, N_VGetArrayPointer(m.y));
    m.check(MRIStepSetFixedStep(m.mem, h), "MRIStepSetFixedStep");
    m.check(MRIStepSetStopTime(m.mem, t_next), "MRIStepSetStopTime");
    realtype t_reached = t_;
    const int flag = MRIStepEvolve(m.mem, t_next, m.y, &t_reached, ARK_ONE_STEP);
    if (flag < 0) {
      std::ostringstream msg;
      msg << m.what_failed() << " (" << name() << " step " << stats().steps + 1
          << ", t = " << t_ << " s)";
      throw DivergenceError(msg.str());
    }
    if (on_lattice) ++m.steps_taken;
    t_ = t_next;
    if (t_ < t_out && stop && stop()) return false;
  }
  return true;
}

IntegratorState ArkodeMri::save() const {
  IntegratorState s{{"t", t_}, {"t0", impl_ ? impl_->t0 : t_}, {"fixed_steps_taken", impl_ ? double(impl_->steps_taken) : 0.0}};
  save_stats(stats(), s);
  return s;
}

void ArkodeMri::restore(OdeSystem& system, const IntegratorState& s, const IntegratorVectors&, Real* y) {
  initialize(system, s.at("t"), y);
  impl_->t0 = s.at("t0");
  impl_->steps_taken = long(s.at("fixed_steps_taken"));
  resumed_stats_ = restore_stats(s);
}

IntegratorStats ArkodeMri::stats() const {
  IntegratorStats s = resumed_stats_;
  if (!impl_ || !impl_->mem) return s;
  long steps = 0, slow = 0, unused = 0;
  MRIStepGetNumSteps(impl_->mem, &steps);
  MRIStepGetNumRhsEvals(impl_->mem, &slow, &unused);
  realtype h = 0.0;
  MRIStepGetLastStep(impl_->mem, &h);
  s.steps += steps;
  s.attempts += steps;  // fixed steps: every attempt is accepted
  s.rhs_evaluations += slow;
  s.fast_evaluations += impl_->fast_evaluations;
  s.last_step = h;
  return s;
}

}  // namespace sphfsi
