#pragma once
// What every ARKode adapter hands ARKode: a SUNDIALS context and the caller's state wrapped as a
// serial N_Vector (no copy) with the threaded vector operations; freed after the stepper's own
// memory, which the adapter's destructor frees first.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstddef>
#include <stdexcept>

#include "integrators/arkode_errors.hpp"
#include "integrators/threaded_nvector.hpp"

namespace sphfsi {

struct ArkodeState : ArkodeErrors {
  SUNContext context = nullptr;
  N_Vector y = nullptr;

  /// Call before the stepper's Create, which clones y: the clones inherit the operations.
  void wrap(Real* state, std::size_t size) {
    if (SUNContext_Create(nullptr, &context) != 0) throw std::runtime_error("SUNContext_Create failed");
    y = N_VMake_Serial(sunindextype(size), state, context);
    use_threaded_operations(y);
  }
  ArkodeState() = default;
  ArkodeState(const ArkodeState&) = delete;
  ArkodeState& operator=(const ArkodeState&) = delete;
  ~ArkodeState() {
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

/// The system's stage hook (OdeSystem::finish_stage) as ARKode's stage and step
/// postprocessing function, for an adapter's Impl (user data) with an OdeSystem* system.
template <class Impl> int finish_stage(realtype t, N_Vector y, void* data) {
  Impl& m = *static_cast<Impl*>(data);
  return m.call([&] { m.system->finish_stage(t, N_VGetArrayPointer(y)); });
}

}  // namespace sphfsi
