#pragma once
// The run loop the single-rate ARKode adapters (ERKStep's tables, ARKStep's ImEx pairs) share.
#include <nvector/nvector_serial.h>

#include <sstream>
#include <string>

#include "integrators/arkode_errors.hpp"
#include "integrators/integrator.hpp"

namespace sphfsi {

/// The stepper's own functions (ERKStep's or ARKStep's).
struct SteppingApi {
  int (*set_stop_time)(void*, realtype);
  int (*evolve)(void*, realtype, N_Vector, realtype*, int);
  int (*num_steps)(void*, long*);
  int (*current_time)(void*, realtype*);
};

/// Advances t to exactly t_out, one step per call so that a stop request is seen between steps
/// (with the stop time set ARKode lands on t_out exactly, as in its normal mode). Returns false
/// if `stop` ended it early; throws DivergenceError naming the step (counting `steps_before`, a
/// resumed run's) and the time when ARKode fails.
inline bool advance_stepper(void* mem, const SteppingApi& api, const ArkodeErrors& errors, N_Vector y, double& t,
                            double t_out, const StopRequest& stop, const std::string& name, long steps_before) {
  errors.check(api.set_stop_time(mem, t_out), "SetStopTime");
  while (t < t_out) {
    realtype t_reached = t;
    const int flag = api.evolve(mem, t_out, y, &t_reached, ARK_ONE_STEP);
    if (flag < 0) {
      long steps = 0;
      api.num_steps(mem, &steps);
      realtype t_cur = t_reached;
      api.current_time(mem, &t_cur);
      std::ostringstream msg;
      msg << errors.what_failed() << " (" << name << " step " << steps_before + steps + 1 << ", t = " << t_cur << " s)";
      throw DivergenceError(msg.str());
    }
    t = flag == ARK_TSTOP_RETURN ? t_out : t_reached;
    if (t < t_out && stop && stop()) return false;
  }
  return true;
}

}  // namespace sphfsi
