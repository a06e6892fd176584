#pragma once
// Parameters and set-up shared by the solid cases: the material (bulk and shear modulus, or
// Young's modulus and Poisson's ratio) and the hypoelastic terms.
#include <optional>

#include "src/scene/scene.hpp"
#include "src/scene/settings.hpp"

namespace sphfsi {

struct SolidSettings {
  enum class Formulation { updated_lagrangian, total_lagrangian };
  enum class StressUpdate { semi_implicit, explicit_jaumann };
  enum class OnSeparation { report, stop };
  Real rho_solid = 1000.0, bulk_modulus = 0.0, shear_modulus = 0.0;
  std::optional<Real> youngs_modulus, poisson_ratio;  // together, in place of the two moduli
  bool artificial_stress = true;
  Real artificial_stress_e = 0.3, artificial_stress_n = 4.0;
  bool kernel_correction = false;
  Formulation solid_formulation = Formulation::updated_lagrangian;
  Real hourglass_control = 0.0;
  StressUpdate stress_update = StressUpdate::semi_implicit;
  Real separation_distance = 1.5;
  OnSeparation on_separation = OnSeparation::report;
  void bind(ParameterBinding& b);
};

/// Declares SolidSettings with a case's material as the default.
void declare_solid_parameters(Parameters& p, Real rho, Real bulk, Real shear);

/// The material; throws InputError for impossible moduli.
SolidMaterial solid_material(const SolidSettings& solid);

/// Material, solid options and the solid terms.
template <int D> void setup_solid(Scene<D>& s, const SolidSettings& solid);

}  // namespace sphfsi
