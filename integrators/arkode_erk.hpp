#pragma once
#include <memory>
#include <string>

#include "integrators/integrator.hpp"

namespace sphfsi {

/// SUNDIALS ARKode ERKStep with one of its explicit Butcher tables, by name. Adaptive with a
/// per-component absolute tolerance (atol times each field's natural scale) and the system's
/// step limit as ARKode's explicit stability function; or at a fixed step.
/// The caller's state buffer is wrapped by an N_Vector without copying.
class ArkodeErk final : public Integrator {
 public:
  ArkodeErk(const std::string& table_name, const IntegratorSettings& settings);
  ~ArkodeErk() override;
  ArkodeErk(const ArkodeErk&) = delete;
  ArkodeErk& operator=(const ArkodeErk&) = delete;

  void initialize(OdeSystem& system, double t0, Real* y) override;
  bool advance_to(double t_out, const StopRequest& stop = nullptr) override;
  /// The time, the step size ARKode would try next and the statistics. Not saved (ARKode has
  /// no API for them): the error controller's history and the FSAL stage, so an adaptive run
  /// resumed from a checkpoint takes slightly different steps; a fixed-step one does not.
  IntegratorState save() const override;
  void restore(OdeSystem& system, const IntegratorState& state, const IntegratorVectors& vectors, Real* y) override;
  double time() const override { return t_; }
  IntegratorStats stats() const override;
  std::string name() const override { return "erk:" + table_; }
  int order() const override { return order_; }
  std::string notes() const override {
    return fsal_stage_added_ ? "extra FSAL stage added (SUNDIALS < 6.6 FSAL bug, LLNL/sundials#311)" : "";
  }

  /// Whether the table got an extra stage to work around the FSAL bug of SUNDIALS < 6.6.
  bool fsal_stage_added() const { return fsal_stage_added_; }

  /// The explicit Butcher tables of the installed ARKode, by name.
  static const std::vector<std::string>& table_names();

  struct Impl;

 private:
  std::string table_;
  IntegratorSettings settings_;
  int order_ = 0;
  bool fsal_stage_added_ = false;
  double t_ = 0.0;
  IntegratorStats resumed_stats_;  // statistics before the checkpoint this run resumed from
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphfsi
