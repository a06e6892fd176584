#include "cases/solid_common.hpp"

#include <sstream>

namespace sphfsi {

void SolidSettings::bind(ParameterBinding& b) {
  using C = Parameters::Check;
  b.real(rho_solid, "rho_solid", "kg/m^3", "solid rest density", C::positive);
  b.real(bulk_modulus, "bulk_modulus", "Pa", "solid bulk modulus K (c0^2 = K / rho0, Eq. 20)", C::any);
  b.real(shear_modulus, "shear_modulus", "Pa", "solid shear modulus G (Eq. 6)", C::any);
  b.real_or_auto(youngs_modulus, "youngs_modulus", "Pa", "Young's modulus E; with poisson_ratio replaces bulk_modulus and shear_modulus", C::any);
  b.real_or_auto(poisson_ratio, "poisson_ratio", "", "Poisson's ratio, in (-1, 0.5); with youngs_modulus", C::any);
  b.boolean(artificial_stress, "artificial_stress",
            "Gray's artificial stress against the tensile instability (Eq. 29-36); the total-Lagrangian solid has none");
  b.real(artificial_stress_e, "artificial_stress_e", "", "artificial stress factor e", C::non_negative);
  b.real(artificial_stress_n, "artificial_stress_n", "", "artificial stress exponent n", C::positive);
  b.boolean(kernel_correction, "kernel_correction",
            "first-order kernel-gradient correction in the solid's velocity gradient, density rate and stress force "
            "(Bonet & Lok 1999; not the paper's method)");
  b.choice(solid_formulation, "solid_formulation",
           "the solid's own sums: over its current neighbours (updated_lagrangian, the paper's) or over those of the "
           "initial configuration with the corrected gradient (total_lagrangian: no tensile instability, so no "
           "artificial stress; not the paper's method)",
           {{"updated_lagrangian", Formulation::updated_lagrangian}, {"total_lagrangian", Formulation::total_lagrangian}});
  b.real(hourglass_control, "hourglass_control", "",
         "alpha of the total-Lagrangian solid's hourglass control (Ganzenmueller 2015): a pair force against the "
         "zero-energy modes, proportional to alpha E; 0: none",
         C::non_negative);
  b.choice(stress_update, "stress_update", "pc's stress update: semi_implicit (Eq. 28) or explicit (the Jaumann rate, Eq. 6)",
           {{"semi_implicit", StressUpdate::semi_implicit}, {"explicit", StressUpdate::explicit_jaumann}});
  b.real(separation_distance, "separation_distance", "",
         "a free solid particle with no particle of its body within this many solid spacings has broken away from it",
         C::positive);
  b.choice(on_separation, "on_separation",
           "when a solid particle breaks away: report it (stderr, progress line, run.json) and go on, or stop the run "
           "there (exit 3)",
           {{"report", OnSeparation::report}, {"stop", OnSeparation::stop}});
}

void declare_solid_parameters(Parameters& p, Real rho, Real bulk, Real shear) {
  SolidSettings defaults;
  defaults.rho_solid = rho;
  defaults.bulk_modulus = bulk;
  defaults.shear_modulus = shear;
  declare_settings(p, defaults);
}

SolidMaterial solid_material(const SolidSettings& solid) {
  SolidMaterial m;
  m.rest_density = solid.rho_solid;
  const auto E = solid.youngs_modulus, nu = solid.poisson_ratio;
  if (E.has_value() != nu.has_value())
    throw InputError("youngs_modulus and poisson_ratio go together: set both or neither");
  if (E) {
    if (!(*E > 0.0)) throw InputError("youngs_modulus = " + std::to_string(*E) + ": must be greater than zero");
    if (!(*nu > -1.0 && *nu < 0.5))
      throw InputError("poisson_ratio = " + std::to_string(*nu) + ": must lie in (-1, 0.5)");
    m.bulk_modulus = *E / (3.0 * (1.0 - 2.0 * *nu));
    m.shear_modulus = *E / (2.0 * (1.0 + *nu));
  } else {
    m.bulk_modulus = solid.bulk_modulus;
    m.shear_modulus = solid.shear_modulus;
  }
  if (!(m.bulk_modulus > 0.0)) throw InputError("bulk_modulus must be greater than zero");
  if (!(m.shear_modulus > 0.0)) throw InputError("shear_modulus must be greater than zero");
  return m;
}

template <int D> void setup_solid(Scene<D>& s, const SolidSettings& solid) {
  using F = SolidSettings::Formulation;
  s.solid = solid_material(solid);
  s.solid_options.artificial_stress_e = solid.artificial_stress_e;
  s.solid_options.artificial_stress_n = solid.artificial_stress_n;
  s.solid_options.semi_implicit_stress = solid.stress_update == SolidSettings::StressUpdate::semi_implicit;
  s.solid_options.separation_distance = solid.separation_distance;
  s.solid_options.stop_on_separation = solid.on_separation == SolidSettings::OnSeparation::stop;
  s.stress_scale = s.solid.shear_modulus;
  s.terms.insert({Term::velocity_gradient, Term::jaumann_stress_rate, Term::solid_stress_force});
  if (solid.solid_formulation == F::total_lagrangian) {
    if (solid.kernel_correction)
      throw InputError("kernel_correction is part of solid_formulation = total_lagrangian: leave it off");
    s.terms.insert(Term::total_lagrangian);  // its sums cannot clump: no artificial stress
    s.solid_options.hourglass_control = solid.hourglass_control;
  } else if (solid.hourglass_control != 0.0) {
    throw InputError("hourglass_control is a control of solid_formulation = total_lagrangian: leave it at 0 or set both");
  } else if (solid.artificial_stress) {
    s.terms.insert(Term::artificial_stress);
  }
  if (solid.kernel_correction) {
    if (!s.has(Term::continuity)) throw InputError("kernel_correction needs density = continuity (it corrects the continuity sum)");
    s.terms.insert(Term::kernel_correction);
  }
}

template void setup_solid<2>(Scene<2>&, const SolidSettings&);
template void setup_solid<3>(Scene<3>&, const SolidSettings&);

}  // namespace sphfsi
