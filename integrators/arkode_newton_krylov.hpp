#pragma once
// What the ImEx adapters (ARKStep's additive pairs, MRIStep's ImEx couplings) give ARKode for
// their implicit stages: the Newton iteration's per-field weights and SUNDIALS' SPGMR on the
// system's Jacobian-times-vector of its implicit part f_I.
#include <arkode/arkode_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <stdexcept>

#include "integrators/integrator.hpp"
#include "integrators/threaded_nvector.hpp"

namespace sphfsi {

/// The stepper's own function for each setting (ARKStep's or MRIStep's).
struct NewtonKrylovApi {
  int (*tolerances)(void*, realtype, N_Vector);
  int (*linear_solver)(void*, SUNLinearSolver, SUNMatrix);
  int (*jacobian_times)(void*, ARKLsJacTimesSetupFn, ARKLsJacTimesVecFn);
  int (*setup_frequency)(void*, int);
  int (*max_iterations)(void*, int);
};

/// Sets up the Newton-Krylov solve of an adapter's Impl m (ArkodeErrors with `context`, `y`,
/// `mem` whose user data is &m, `system`, and `atol`, `linear`, which it frees before its context).
template <class Impl> void attach_newton_krylov(Impl& m, const NewtonKrylovApi& api, const IntegratorSettings& settings) {
  struct Callbacks {
    static int setup(realtype t, N_Vector y, N_Vector, void* data) {
      Impl& s = *static_cast<Impl*>(data);
      return s.call([&] { s.system->prepare_implicit_jacobian(t, N_VGetArrayPointer(y)); });
    }
    static int times(N_Vector v, N_Vector jv, realtype, N_Vector, N_Vector, void* data, N_Vector) {
      Impl& s = *static_cast<Impl*>(data);
      return s.call([&] { s.system->implicit_jacobian_times(N_VGetArrayPointer(v), N_VGetArrayPointer(jv)); });
    }
  };
  // The Newton iteration's convergence test weighs each component by the tolerances, also at
  // fixed steps.
  m.atol = N_VNew_Serial(N_VGetLength(m.y), m.context);
  use_threaded_operations(m.atol);
  m.system->component_scales(N_VGetArrayPointer(m.atol));
  N_VScale(settings.atol, m.atol, m.atol);
  m.check(api.tolerances(m.mem, settings.rtol, m.atol), "SVtolerances");
  // f_I is piecewise linear in the velocities: its Jacobian is exact for a fixed set of acting
  // pairs, so GMRES without a preconditioner suffices.
  m.linear = SUNLinSol_SPGMR(m.y, SUN_PREC_NONE, 30, m.context);
  if (!m.linear) throw std::runtime_error("SUNLinSol_SPGMR failed");
  m.check(api.linear_solver(m.mem, m.linear, nullptr), "SetLinearSolver");
  m.check(api.jacobian_times(m.mem, &Callbacks::setup, &Callbacks::times), "SetJacTimes");
  // Newton's iterations may change which pairs act: a fresh Jacobian each step and more
  // iterations than the default 3 (with them MRIStep's ImEx coupling failed to converge on the gate).
  m.check(api.setup_frequency(m.mem, 1), "SetLSetupFrequency");
  m.check(api.max_iterations(m.mem, 10), "SetMaxNonlinIters");
}

}  // namespace sphfsi
