#pragma once
// Parameters and set-up shared by the solid cases: the material (bulk and shear modulus, or
// Young's modulus and Poisson's ratio) and the hypoelastic terms.
#include "src/scene/parameters.hpp"
#include "src/scene/scene.hpp"

namespace sphfsi {

/// Declares rho_solid, bulk_modulus, shear_modulus (or youngs_modulus with poisson_ratio),
/// artificial_stress, artificial_stress_e, artificial_stress_n and stress_update.
void declare_solid_parameters(Parameters& p, double rho, double bulk, double shear);

/// The material from the parameters; throws InputError for impossible moduli.
SolidMaterial solid_material(const Parameters& p);

/// Material, solid options and the solid terms.
template <int D> void setup_solid(Scene<D>& s, const Parameters& p);

}  // namespace sphfsi
