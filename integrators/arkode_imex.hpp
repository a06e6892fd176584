#pragma once
#include <memory>
#include <string>
#include <vector>

#include "integrators/integrator.hpp"

namespace sphfsi {

/// SUNDIALS ARKode ARKStep with one of its additive (ImEx) Runge-Kutta pairs: the system's
/// explicit part f_E by the pair's ERK table, its implicit part f_I (OdeSystem::rhs_implicit) by
/// the pair's DIRK table. Each implicit stage is solved by SUNDIALS' Newton iteration with the
/// matrix-free SPGMR on the system's Jacobian-times-vector of f_I. Adaptive (rtol, atol as
/// for ERK, the system's explicit step limit as ARKode's stability function) or at a fixed step.
/// A pair is named by its two tables, "ARKODE_ARK324L2SA_ERK_4_2_3+ARKODE_ARK324L2SA_DIRK_4_2_3",
/// or by its short name, e.g. "ark324".
class ArkodeImex final : public Integrator {
 public:
  ArkodeImex(const std::string& pair_name, const IntegratorSettings& settings);
  ~ArkodeImex() override;
  ArkodeImex(const ArkodeImex&) = delete;
  ArkodeImex& operator=(const ArkodeImex&) = delete;

  void initialize(OdeSystem& system, double t0, Real* y) override;
  bool advance_to(double t_out, const StopRequest& stop = nullptr) override;
  /// As ArkodeErk: the time, the next step and the statistics (a fixed-step run resumes bit
  /// for bit, an adaptive one with slightly different steps).
  IntegratorState save() const override;
  void restore(OdeSystem& system, const IntegratorState& state, const IntegratorVectors& vectors, Real* y) override;
  double time() const override { return t_; }
  IntegratorStats stats() const override;
  std::string name() const override { return "ark:" + short_name_; }
  int order() const override { return order_; }
  std::string notes() const override;

  struct Pair {
    std::string short_name, explicit_table, implicit_table;
  };
  /// The additive pairs of the installed ARKode.
  static const std::vector<Pair>& pairs();

  struct Impl;

 private:
  std::string short_name_, explicit_table_, implicit_table_;
  IntegratorSettings settings_;
  int order_ = 0;
  double t_ = 0.0;
  IntegratorStats resumed_stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphfsi
