#include "integrators/arkode_erk.hpp"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "integrators/arkode_state.hpp"
#include "integrators/arkode_stepping.hpp"
#include "integrators/low_storage_tables.hpp"
#include "integrators/threaded_nvector.hpp"

namespace sphfsi {

const std::vector<std::string>& ArkodeErk::table_names() {
  // The ERK tables of SUNDIALS 6.4 (arkode_butcher_erk.h); ARKode offers no list of names.
  static const std::vector<std::string> names = {
      "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
      "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
      "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
      "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8",
      "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5",
      // Built here from their low-storage coefficients (low_storage_tables.hpp).
      "CarpenterKennedy2N54",        "RDPK3SpFSAL35"};
  return names;
}

namespace {

ARKodeButcherTable load_table(const std::string& name) {
  if (ARKodeButcherTable t = load_low_storage_table(name)) return t;
  return ARKodeButcherTable_LoadERKByName(name.c_str());
}

/// SUNDIALS before 6.6 (LLNL/sundials issue #311, fixed by PR #324) treats every table with
/// c_s = 1 as first-same-as-last and reuses its last stage as f(y_{n+1}), which is wrong where
/// the last row of A is not b: Heun-Euler, the ARK*_ERK tables and Verner 8-5-6 lose their
/// order (Verner falls to order 3). Such a table gets one more stage with A row = b, b = d = 0:
/// the method is unchanged, the stage is exactly f(y_{n+1}), the reuse becomes right, and the
/// cost is the one evaluation a correct non-FSAL step needs anyway.
bool needs_fsal_stage(ARKodeButcherTable t) {
#if SUNDIALS_VERSION_MAJOR > 6 || (SUNDIALS_VERSION_MAJOR == 6 && SUNDIALS_VERSION_MINOR >= 6)
  (void)t;
  return false;
#else
  const int s = t->stages;
  if (t->c[s - 1] != 1.0) return false;
  for (int j = 0; j < s; ++j)
    if (t->A[s - 1][j] != t->b[j]) return true;
  return false;
#endif
}

ARKodeButcherTable with_fsal_stage(ARKodeButcherTable t) {
  const int s = t->stages;
  ARKodeButcherTable u = ARKodeButcherTable_Alloc(s + 1, t->d != nullptr);
  u->q = t->q;
  u->p = t->p;
  for (int i = 0; i < s; ++i) {
    u->c[i] = t->c[i];
    u->b[i] = t->b[i];
    if (t->d) u->d[i] = t->d[i];
    for (int j = 0; j < s; ++j) u->A[i][j] = t->A[i][j];
  }
  u->c[s] = 1.0;
  u->b[s] = 0.0;
  if (t->d) u->d[s] = 0.0;
  for (int j = 0; j < s; ++j) u->A[s][j] = t->b[j];
  return u;
}

}  // namespace

namespace {
const SteppingApi erk_step{&ERKStepSetStopTime,         &ERKStepEvolve,         &ERKStepGetNumSteps,
                           &ERKStepGetCurrentTime,      &ERKStepSetStabilityFn, &ERKStepSetCFLFraction,
                           &ERKStepSetInitStep,         &ERKStepGetCurrentStep, &ERKStepGetNumStepAttempts,
                           &ERKStepGetNumErrTestFails,  &ERKStepGetNumExpSteps, &ERKStepGetNumAccSteps,
                           &ERKStepGetLastStep};
}  // namespace

struct ArkodeErk::Impl : ArkodeState {
  N_Vector atol = nullptr;
  void* mem = nullptr;
  OdeSystem* system = nullptr;

  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    Impl& m = *static_cast<Impl*>(data);
    return m.call([&] { m.system->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  ~Impl() {
    if (mem) ERKStepFree(&mem);
    if (atol) N_VDestroy(atol);
  }
};

ArkodeErk::ArkodeErk(const std::string& table_name, const IntegratorSettings& settings)
    : table_(table_name), settings_(settings) {
  const auto& names = table_names();
  if (std::find(names.begin(), names.end(), table_name) == names.end()) {
    std::ostringstream msg;
    msg << "unknown Butcher table '" << table_name << "' (explicit tables:";
    for (const auto& n : names) msg << ' ' << n;
    msg << ')';
    throw InputError(msg.str());
  }
  ARKodeButcherTable table = load_table(table_name);
  order_ = table->q;
  fsal_stage_added_ = needs_fsal_stage(table);
  const bool embedded = table->d != nullptr;
  ARKodeButcherTable_Free(table);
  if (!embedded && settings.fixed_step <= 0.0)
    throw InputError("Butcher table " + table_name + " has no embedded method for adaptive steps: give a fixed dt");
}

ArkodeErk::~ArkodeErk() = default;

void ArkodeErk::initialize(OdeSystem& system, double t0, Real* y) {
  impl_.reset();  // the previous run's ARKode memory and context first
  impl_ = std::make_unique<Impl>();
  Impl& m = *impl_;
  m.system = &system;
  t_ = t0;
  m.wrap(y, system.size());
  m.mem = ERKStepCreate(&Impl::rhs, t0, m.y, m.context);
  if (!m.mem) throw std::runtime_error("ERKStepCreate failed");
  m.check(ERKStepSetErrHandlerFn(m.mem, &ArkodeErrors::error_handler, static_cast<ArkodeErrors*>(&m)), "SetErrHandlerFn");
  m.check(ERKStepSetUserData(m.mem, &m), "SetUserData");
  if (system.finishes_stages()) {
    m.check(ERKStepSetPostprocessStageFn(m.mem, &finish_stage<Impl>), "SetPostprocessStageFn");
    m.check(ERKStepSetPostprocessStepFn(m.mem, &finish_stage<Impl>), "SetPostprocessStepFn");
  }
  ARKodeButcherTable table = load_table(table_);
  if (fsal_stage_added_) {
    ARKodeButcherTable completed = with_fsal_stage(table);
    ARKodeButcherTable_Free(table);
    table = completed;
  }
  const int flag = ERKStepSetTable(m.mem, table);  // ERKStep keeps its own copy
  ARKodeButcherTable_Free(table);
  m.check(flag, "SetTable");
  m.check(ERKStepSetMaxNumSteps(m.mem, 1000000000L), "SetMaxNumSteps");
  if (settings_.fixed_step > 0.0) {
    m.check(ERKStepSetFixedStep(m.mem, settings_.fixed_step), "SetFixedStep");
  } else {
    m.atol = N_VNew_Serial(sunindextype(system.size()), m.context);
    use_threaded_operations(m.atol);
    system.component_scales(N_VGetArrayPointer(m.atol));
    N_VScale(settings_.atol, m.atol, m.atol);
    m.check(ERKStepSVtolerances(m.mem, settings_.rtol, m.atol), "SVtolerances");
    limit_steps_by_stability(m.mem, erk_step, m, t0, y, [&](double t, const Real* u, Real* du) { system.rhs(t, u, du); });
  }
}

bool ArkodeErk::advance_to(double t_out, const StopRequest& stop) {
  return advance_stepper(impl_->mem, erk_step, *impl_, impl_->y, t_, t_out, stop, name(), resumed_stats_.steps);
}

IntegratorState ArkodeErk::save() const { return saved_stepper_state(impl_ ? impl_->mem : nullptr, erk_step, t_, stats()); }

void ArkodeErk::restore(OdeSystem& system, const IntegratorState& s, const IntegratorVectors&, Real* y) {
  initialize(system, s.at("t"), y);
  resumed_stats_ = restore_stats(s);
  resume_next_step(impl_->mem, erk_step, *impl_, settings_, s);
}

IntegratorStats ArkodeErk::stats() const {
  void* mem = impl_ ? impl_->mem : nullptr;
  IntegratorStats s = stepper_stats(mem, erk_step, resumed_stats_);
  long evaluations = 0;
  if (mem) ERKStepGetNumRhsEvals(mem, &evaluations);
  s.rhs_evaluations += evaluations;
  return s;
}

}  // namespace sphfsi
