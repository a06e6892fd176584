#pragma once
// What the ARKode adapters share: a divergence thrown in a right-hand side handed back through
// ARKode's C code as a failed call, and ARKode's own messages kept for the error raised after it.
#include <optional>
#include <stdexcept>
#include <string>

#include "src/core/types.hpp"

namespace sphfsi {

struct ArkodeErrors {
  std::optional<std::string> failure;  // what the RHS threw, handed back through ARKode
  std::string last_error;              // ARKode's own message

  /// f() as an ARKode callback's return value: 0, or -1 (unrecoverable: ARKode stops and
  /// reports) when it threw a DivergenceError, which must not cross ARKode's C frames.
  template <class F> int call(F f) {
    try {
      f();
      return 0;
    } catch (const DivergenceError& e) {
      failure = e.what();
      return -1;
    }
  }
  /// ARKode's error handler; `data` is the ArkodeErrors.
  static void error_handler(int, const char* module, const char* function, char* msg, void* data) {
    static_cast<ArkodeErrors*>(data)->last_error = std::string(module) + "." + function + ": " + msg;
  }
  void check(int flag, const char* call) const {
    if (flag < 0) throw std::runtime_error(std::string("ARKode ") + call + " failed: " + last_error);
  }
  /// The message of the step that failed: the RHS's own, else ARKode's.
  const std::string& what_failed() const { return failure ? *failure : last_error; }
};

}  // namespace sphfsi
