#pragma once
// The run's own settings, beside the physics': what it writes and when (RunSettings) and how it
// steps (TimeSteppingSettings, resolved by app/time_stepping.hpp). case_parameters declares
// them with the case's.
#include <optional>
#include <string>

#include "cases/registry.hpp"
#include "src/scene/settings.hpp"

namespace sphfsi {

struct RunSettings {
  long dim = 2;
  Real t_end = 0.2, frame_interval = 0.01, probe_interval = 0.001;
  std::string probes;                      // user probes (cases/user_probes.hpp)
  std::optional<Real> checkpoint_interval;  // auto: 10 frame intervals
  Real checkpoint_minutes = 10.0;
  int checkpoint_keep = 3;
  void bind(ParameterBinding& b);
};

struct TimeSteppingSettings {
  std::string integrator = "pc";
  std::optional<Real> dt;  // auto: the CFL limit or adaptive steps
  int verlet_steps = 40;
  Real advection_cfl = 0.25;
  long substeps = 1;
  Real rtol = 1e-4, atol = 1e-4;
  void bind(ParameterBinding& b);
};

/// Every parameter a run of the case takes: the run's, its time stepping's, those every case
/// accepts (cases/common.hpp), then the case's own, which may change those defaults.
Parameters case_parameters(const CaseInfo& info);

}  // namespace sphfsi
