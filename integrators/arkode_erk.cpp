#include "integrators/arkode_erk.hpp"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <optional>
#include <sstream>

namespace sphfsi {

const std::vector<std::string>& ArkodeErk::table_names() {
  // The ERK tables of SUNDIALS 6.4 (arkode_butcher_erk.h); ARKode offers no list of names.
  static const std::vector<std::string> names = {
      "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
      "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
      "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
      "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8",
      "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5"};
  return names;
}

struct ArkodeErk::Impl {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  void* mem = nullptr;
  OdeSystem* system = nullptr;
  std::optional<std::string> failure;  // what the RHS threw, handed back through ARKode
  std::string last_error;              // ARKode's own message

  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->system->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return 0;
    } catch (const DivergenceError& e) {
      self->failure = e.what();
      return -1;  // unrecoverable: ARKode stops and reports
    }
  }
  static int stability(N_Vector y, realtype t, realtype* hstab, void* data) {
    auto* self = static_cast<Impl*>(data);
    *hstab = self->system->max_stable_step(t, N_VGetArrayPointer(y));
    return 0;
  }
  static void error_handler(int, const char* module, const char* function, char* msg, void* data) {
    static_cast<Impl*>(data)->last_error = std::string(module) + "." + function + ": " + msg;
  }
  void check(int flag, const char* call) const {
    if (flag < 0) throw std::runtime_error(std::string("ARKode ") + call + " failed: " + last_error);
  }
  ~Impl() {
    if (mem) ERKStepFree(&mem);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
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
  ARKodeButcherTable table = ARKodeButcherTable_LoadERKByName(table_name.c_str());
  order_ = table->q;
  ARKodeButcherTable_Free(table);
}

ArkodeErk::~ArkodeErk() { delete impl_; }

void ArkodeErk::initialize(OdeSystem& system, double t0, Real* y) {
  delete impl_;
  impl_ = new Impl;
  Impl& m = *impl_;
  m.system = &system;
  t_ = t0;
  const auto n = sunindextype(system.size());
  if (SUNContext_Create(nullptr, &m.context) != 0) throw std::runtime_error("SUNContext_Create failed");
  m.y = N_VMake_Serial(n, y, m.context);  // wraps the caller's buffer, no copy
  m.mem = ERKStepCreate(&Impl::rhs, t0, m.y, m.context);
  if (!m.mem) throw std::runtime_error("ERKStepCreate failed");
  m.check(ERKStepSetErrHandlerFn(m.mem, &Impl::error_handler, &m), "SetErrHandlerFn");
  m.check(ERKStepSetUserData(m.mem, &m), "SetUserData");
  m.check(ERKStepSetTableName(m.mem, table_.c_str()), "SetTableName");
  m.check(ERKStepSetMaxNumSteps(m.mem, 1000000000L), "SetMaxNumSteps");
  if (settings_.fixed_step > 0.0) {
    m.check(ERKStepSetFixedStep(m.mem, settings_.fixed_step), "SetFixedStep");
  } else {
    m.atol = N_VNew_Serial(n, m.context);
    system.component_scales(N_VGetArrayPointer(m.atol));
    N_VScale(settings_.atol, m.atol, m.atol);
    m.check(ERKStepSVtolerances(m.mem, settings_.rtol, m.atol), "SVtolerances");
    m.check(ERKStepSetStabilityFn(m.mem, &Impl::stability, &m), "SetStabilityFn");
    // A first step inside the stability limit (ARKode's own estimate knows nothing of it).
    std::vector<Real> ydot(system.size());
    system.rhs(t0, y, ydot.data());
    m.check(ERKStepSetInitStep(m.mem, 0.5 * system.max_stable_step(t0, y)), "SetInitStep");
  }
}

void ArkodeErk::advance_to(double t_out) {
  Impl& m = *impl_;
  m.check(ERKStepSetStopTime(m.mem, t_out), "SetStopTime");
  realtype t_reached = t_;
  const int flag = ERKStepEvolve(m.mem, t_out, m.y, &t_reached, ARK_NORMAL);
  if (flag < 0) {
    long steps = 0;
    ERKStepGetNumSteps(m.mem, &steps);
    realtype t_cur = t_reached;
    ERKStepGetCurrentTime(m.mem, &t_cur);
    std::ostringstream msg;
    msg << (m.failure ? *m.failure : m.last_error) << " (" << name() << " step " << steps + 1
        << ", t = " << t_cur << " s)";
    throw DivergenceError(msg.str());
  }
  t_ = t_out;
}

IntegratorStats ArkodeErk::stats() const {
  IntegratorStats s;
  if (!impl_ || !impl_->mem) return s;
  void* mem = impl_->mem;
  ERKStepGetNumSteps(mem, &s.steps);
  ERKStepGetNumStepAttempts(mem, &s.attempts);
  ERKStepGetNumErrTestFails(mem, &s.error_failures);
  ERKStepGetNumExpSteps(mem, &s.stability_limited);
  ERKStepGetNumAccSteps(mem, &s.accuracy_limited);
  ERKStepGetNumRhsEvals(mem, &s.rhs_evaluations);
  realtype h = 0.0;
  ERKStepGetLastStep(mem, &h);
  s.last_step = h;
  return s;
}

}  // namespace sphfsi
