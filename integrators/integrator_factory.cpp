#include "integrators/arkode_erk.hpp"
#include "integrators/predictor_corrector.hpp"

namespace sphfsi {

std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings) {
  const std::string& spec = settings.spec;
  if (spec == "pc") return std::make_unique<PredictorCorrector>(settings.fixed_step, settings.substeps);
  if (spec.rfind("erk:", 0) == 0) return std::make_unique<ArkodeErk>(spec.substr(4), settings);
  throw InputError("unknown integrator '" + spec + "' (use pc or erk:TABLE_NAME, e.g. erk:ARKODE_DORMAND_PRINCE_7_4_5)");
}

}  // namespace sphfsi
