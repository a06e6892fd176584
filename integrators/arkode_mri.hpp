#pragma once
#include <memory>
#include <string>
#include <vector>

#include "integrators/integrator.hpp"

namespace sphfsi {

/// SUNDIALS ARKode MRIStep: an explicit multirate infinitesimal method for a system with a fast
/// part (OdeSystem::has_fast_part). The slow part (the fluid and the coupling) takes a fixed step
/// H through the coupling table's slow stages; between them the fast part (the solid's own stress
/// waves) is integrated with fixed steps of an explicit Runge-Kutta table of the same order,
/// forced by MRIStep's polynomial of the slow stages' rates. The fast steps work on the fast
/// part's components alone (OdeSystem::fast_components); the others see only the forcing and take
/// its exact integral once per stage interval, so the many fast steps cost no whole-state vector
/// work (ARKStep as the inner stepper spent a quarter of the paper's gate on it). Each stage
/// interval takes `substeps` fast steps, or with substeps = 0 the fewest equal ones within the
/// fast part's limit (OdeSystem::max_fast_step) at the start of the slow step. The ImEx couplings
/// (ARKODE_IMEX_MRI_GARK*) take the slow part's implicit part (the barrier force) implicitly, by
/// SUNDIALS' Newton iteration with SPGMR on its Jacobian-times-vector.
class ArkodeMri final : public Integrator {
 public:
  ArkodeMri(const std::string& coupling_name, const IntegratorSettings& settings);
  ~ArkodeMri() override;
  ArkodeMri(const ArkodeMri&) = delete;
  ArkodeMri& operator=(const ArkodeMri&) = delete;

  void initialize(OdeSystem& system, double t0, Real* y) override;
  bool advance_to(double t_out, const StopRequest& stop = nullptr) override;
  /// Fixed steps only, so the time, the step lattice and the statistics are all there is to keep.
  IntegratorState save() const override;
  void restore(OdeSystem& system, const IntegratorState& state, const IntegratorVectors& vectors, Real* y) override;
  double time() const override { return t_; }
  IntegratorStats stats() const override;
  std::string name() const override { return "mri:" + coupling_; }
  int order() const override { return order_; }
  std::string notes() const override {
    return "inner (fast) table " + inner_table_ + (imex_ ? "; ImEx: the slow part's implicit part implicit (Newton, SPGMR)" : "");
  }
  /// Whether the coupling is ImEx (takes the system's implicit part implicitly).
  static bool is_imex(const std::string& coupling_name);

  /// The couplings offered, by name.
  static const std::vector<std::string>& coupling_names();

  struct Impl;

 private:
  std::string coupling_;
  std::string inner_table_;
  bool imex_ = false;
  IntegratorSettings settings_;
  int order_ = 0;
  double t_ = 0.0;
  IntegratorStats resumed_stats_;  // statistics before the checkpoint this run resumed from
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphfsi
