#include "integrators/arkode_erk.hpp"
#include "integrators/arkode_imex.hpp"
#include "integrators/arkode_mri.hpp"
#include "integrators/predictor_corrector.hpp"
#include "integrators/symplectic.hpp"

namespace sphfsi {

std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings) {
  const std::string& spec = settings.spec;
  if (spec == "pc") return std::make_unique<PredictorCorrector>(settings.fixed_step, settings.substeps, settings.implicit);
  if (const auto kind = SymplecticScheme::kind_named(spec)) return std::make_unique<SymplecticScheme>(*kind, settings);
  if (settings.implicit) throw InputError("integrator " + spec + " takes no implicit part");
  if (spec.rfind("erk:", 0) == 0) return std::make_unique<ArkodeErk>(spec.substr(4), settings);
  if (spec.rfind("mri:", 0) == 0) return std::make_unique<ArkodeMri>(spec.substr(4), settings);
  if (spec.rfind("ark:", 0) == 0) return std::make_unique<ArkodeImex>(spec.substr(4), settings);
  throw InputError("unknown integrator '" + spec +
                   "' (use pc, kdk, kdk2, symplectic, verlet, dual, erk:TABLE_NAME, e.g. erk:ARKODE_DORMAND_PRINCE_7_4_5, ark:PAIR, e.g. ark:ark324, or mri:COUPLING, e.g. mri:ARKODE_MRI_GARK_ERK33a)");
}

}  // namespace sphfsi
