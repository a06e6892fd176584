#include "integrators/arkode_imex.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>
#include <arkode/arkode_butcher_erk.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "integrators/arkode_state.hpp"
#include "integrators/arkode_stepping.hpp"
#include "integrators/arkode_newton_krylov.hpp"
#include "integrators/threaded_nvector.hpp"

namespace sphfsi {

const std::vector<ArkodeImex::Pair>& ArkodeImex::pairs() {
  // The additive Runge-Kutta pairs of SUNDIALS 6.4 (Kennedy & Carpenter 2003, 2019).
  static const std::vector<Pair> list = {
      {"ark324", "ARKODE_ARK324L2SA_ERK_4_2_3", "ARKODE_ARK324L2SA_DIRK_4_2_3"},
      {"ark436", "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_ARK436L2SA_DIRK_6_3_4"},
      {"ark437", "ARKODE_ARK437L2SA_ERK_7_3_4", "ARKODE_ARK437L2SA_DIRK_7_3_4"},
      {"ark548", "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_ARK548L2SA_DIRK_8_4_5"},
      {"ark548b", "ARKODE_ARK548L2SAb_ERK_8_4_5", "ARKODE_ARK548L2SAb_DIRK_8_4_5"}};
  return list;
}

namespace {
const SteppingApi ark_step{&ARKStepSetStopTime,         &ARKStepEvolve,         &ARKStepGetNumSteps,
                           &ARKStepGetCurrentTime,      &ARKStepSetStabilityFn, &ARKStepSetCFLFraction,
                           &ARKStepSetInitStep,         &ARKStepGetCurrentStep, &ARKStepGetNumStepAttempts,
                           &ARKStepGetNumErrTestFails,  &ARKStepGetNumExpSteps, &ARKStepGetNumAccSteps,
                           &ARKStepGetLastStep};
}  // namespace

struct ArkodeImex::Impl : ArkodeState {
  N_Vector atol = nullptr;
  SUNLinearSolver linear = nullptr;
  void* mem = nullptr;
  OdeSystem* system = nullptr;

  static Impl& of(void* data) { return *static_cast<Impl*>(data); }
  static int explicit_rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    Impl& m = of(data);
    return m.call([&] { m.system->rhs_explicit(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  static int implicit_rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
    Impl& m = of(data);
    return m.call([&] { m.system->rhs_implicit(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  ~Impl() {
    if (mem) ARKStepFree(&mem);
    if (linear) SUNLinSolFree(linear);
    if (atol) N_VDestroy(atol);
  }
};

ArkodeImex::ArkodeImex(const std::string& pair_name, const IntegratorSettings& settings) : settings_(settings) {
  const auto plus = pair_name.find('+');
  const std::string first = pair_name.substr(0, plus), second = plus == std::string::npos ? "" : pair_name.substr(plus + 1);
  for (const Pair& p : pairs())
    if (plus == std::string::npos ? p.short_name == pair_name : p.explicit_table == first && p.implicit_table == second) {
      short_name_ = p.short_name;
      explicit_table_ = p.explicit_table;
      implicit_table_ = p.implicit_table;
    }
  if (short_name_.empty()) {
    std::ostringstream msg;
    msg << "'" << pair_name << "' is not an additive pair of ARKode (ark:SHORT or ark:ERK_TABLE+DIRK_TABLE of one pair:";
    const char* separator = " ";
    for (const Pair& p : pairs()) {
      msg << separator << p.short_name << " = " << p.explicit_table << '+' << p.implicit_table;
      separator = "; ";
    }
    msg << ')';
    throw InputError(msg.str());
  }
  ARKodeButcherTable table = ARKodeButcherTable_LoadERKByName(explicit_table_.c_str());
  order_ = table->q;
  ARKodeButcherTable_Free(table);
}

ArkodeImex::~ArkodeImex() = default;

std::string ArkodeImex::notes() const {
  return "ImEx: " + explicit_table_ + " on f_E, " + implicit_table_ + " on f_I (Newton, SPGMR on f_I's Jacobian-times-vector)";
}

void ArkodeImex::initialize(OdeSystem& system, double t0, Real* y) {
  impl_.reset();  // the previous run's ARKode memory and context first
  impl_ = std::make_unique<Impl>();
  Impl& m = *impl_;
  m.system = &system;
  t_ = t0;
  m.wrap(y, system.size());
  m.mem = ARKStepCreate(&Impl::explicit_rhs, &Impl::implicit_rhs, t0, m.y, m.context);
  if (!m.mem) throw std::runtime_error("ARKStepCreate failed");
  m.check(ARKStepSetErrHandlerFn(m.mem, &ArkodeErrors::error_handler, static_cast<ArkodeErrors*>(&m)), "SetErrHandlerFn");
  m.check(ARKStepSetUserData(m.mem, &m), "SetUserData");
  if (system.finishes_stages()) {
    m.check(ARKStepSetPostprocessStageFn(m.mem, &finish_stage<Impl>), "SetPostprocessStageFn");
    m.check(ARKStepSetPostprocessStepFn(m.mem, &finish_stage<Impl>), "SetPostprocessStepFn");
  }
  m.check(ARKStepSetTableName(m.mem, implicit_table_.c_str(), explicit_table_.c_str()), "SetTableName");
  m.check(ARKStepSetMaxNumSteps(m.mem, 1000000000L), "SetMaxNumSteps");
  attach_newton_krylov(m, {&ARKStepSVtolerances, &ARKStepSetLinearSolver, &ARKStepSetJacTimes, &ARKStepSetLSetupFrequency,
                           &ARKStepSetMaxNonlinIters},
                       settings_);
  if (settings_.fixed_step > 0.0) {
    m.check(ARKStepSetFixedStep(m.mem, settings_.fixed_step), "SetFixedStep");
  } else {
    limit_steps_by_stability(m.mem, ark_step, m, t0, y,
                             [&](double t, const Real* u, Real* du) { system.rhs_explicit(t, u, du); });
  }
}

bool ArkodeImex::advance_to(double t_out, const StopRequest& stop) {
  return advance_stepper(impl_->mem, ark_step, *impl_, impl_->y, t_, t_out, stop, name(), resumed_stats_.steps);
}

IntegratorState ArkodeImex::save() const { return saved_stepper_state(impl_ ? impl_->mem : nullptr, ark_step, t_, stats()); }

void ArkodeImex::restore(OdeSystem& system, const IntegratorState& s, const IntegratorVectors&, Real* y) {
  initialize(system, s.at("t"), y);
  resumed_stats_ = restore_stats(s);
  resume_next_step(impl_->mem, ark_step, *impl_, settings_, s);
}

IntegratorStats ArkodeImex::stats() const {
  void* mem = impl_ ? impl_->mem : nullptr;
  IntegratorStats s = stepper_stats(mem, ark_step, resumed_stats_);
  long fe = 0, fi = 0;
  if (mem) ARKStepGetNumRhsEvals(mem, &fe, &fi);
  s.rhs_evaluations += fe;  // of f_E, the whole sweep; f_I's evaluations cost its few pairs
  return s;
}

}  // namespace sphfsi
