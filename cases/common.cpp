#include "cases/common.hpp"

#include <algorithm>

#include "src/kernels/cubic_spline.hpp"
#include "src/neighbors/cell_list.hpp"


namespace sphfsi {

void SphSettings::bind(ParameterBinding& b) {
  using C = Parameters::Check;
  b.real(dx, "dx", "m", "particle spacing", C::positive);
  b.real(cfl, "cfl", "", "C_cfl of the step limit dt <= C_cfl h / (c0 + |v|max)", C::positive);
  b.real(substep_cfl, "substep_cfl", "", "C_cfl of the multi-rate solid sub-steps when substeps=0 (the paper's dt = 3e-6 s is 0.35 for its gate)", C::positive);
  b.real(alpha, "alpha", "", "Monaghan artificial viscosity coefficient (Eq. 22); 0 switches it off", C::non_negative);
  b.real_or_auto(wall_alpha, "wall_alpha", "", "artificial viscosity coefficient of fluid-wall pairs; auto: alpha (the paper's); 0: the fluid slips along the walls as far as this term goes", C::non_negative);
  b.real(gravity, "gravity", "m/s^2", "gravitational acceleration (downwards; negative: a body force upwards)");
  b.choice(kernel, "kernel", "smoothing kernel", {{"cubic", KernelKind::cubic_spline}, {"wendland", KernelKind::wendland_c2}});
  b.real(h_factor, "h_factor", "", "smoothing length h = h_factor dx", C::positive);
  b.choice(density, "density", "density by continuity (Eq. 18) or summation (Eq. 17)",
           {{"continuity", Density::continuity}, {"summation", Density::summation}});
  b.real(xsph_epsilon, "xsph_epsilon", "", "XSPH coefficient (Eq. 41); 0 switches XSPH off", C::non_negative);
  b.real(skin, "skin", "", "Verlet skin of the neighbour list, as a fraction of the support 2h", C::non_negative);
}

void FluidSettings::bind(ParameterBinding& b) {
  using C = Parameters::Check;
  b.real(rho0, "rho0", "kg/m^3", "fluid rest density", C::positive);
  b.real(beta, "beta", "Pa", "fluid compressibility modulus, c0^2 = beta / rho0 (Eq. 20)", C::positive);
  b.real_or_auto(c0, "c0", "m/s", "fluid sound speed; overrides beta when set");
  b.real(mu, "mu", "Pa s", "fluid dynamic viscosity (Eq. 19); 0 switches laminar viscosity off", C::non_negative);
  b.real(free_surface_threshold, "free_surface_threshold", "", "fluid with rho < threshold rho0 gets P = 0", C::unit_interval);
  b.choice(initial_pressure, "initial_pressure", "initial fluid pressure",
           {{"hydrostatic", InitialPressure::hydrostatic}, {"zero", InitialPressure::zero}});
}

void declare_common_parameters(Parameters& p) {
  declare_settings<SphSettings>(p);
  declare_settings<FluidSettings>(p);
}

template <int D> void setup_sph(Scene<D>& s, const SphSettings& sph) {
  s.spacing = sph.dx;
  s.options.kernel = sph.kernel;
  s.options.smoothing_length = sph.h_factor * sph.dx;
  s.options.alpha = sph.alpha;
  s.options.wall_alpha = sph.wall_alpha ? *sph.wall_alpha : s.options.alpha;
  s.options.xsph_epsilon = sph.xsph_epsilon;
  s.options.neighbor_skin = sph.skin * 2.0 * s.options.smoothing_length;
  s.options.cfl = sph.cfl;
  s.options.substep_cfl = sph.substep_cfl;
  s.gravity = Vec<D>::Zero();
  s.gravity[up_axis<D>] = -sph.gravity;
  s.terms.insert(sph.density == SphSettings::Density::summation ? Term::density_summation : Term::continuity);
  if (s.options.alpha > 0.0 || s.options.wall_alpha > 0.0) s.terms.insert(Term::artificial_viscosity);
  if (s.options.xsph_epsilon > 0.0) s.terms.insert(Term::xsph);
  if (sph.gravity != 0.0) s.terms.insert(Term::gravity);
}

template <int D> void setup_fluid(Scene<D>& s, const SphSettings& sph, const FluidSettings& fluid, Real depth) {
  setup_sph(s, sph);
  s.options.free_surface_threshold = fluid.free_surface_threshold;
  s.fluid.rest_density = fluid.rho0;
  s.fluid.sound_speed = fluid.c0 ? *fluid.c0 : std::sqrt(fluid.beta / fluid.rho0);
  s.fluid.dynamic_viscosity = fluid.mu;
  s.velocity_scale = std::sqrt(std::max(sph.gravity, 1e-3) * depth);
  s.terms.insert({Term::pressure_force, Term::free_surface, Term::dummy_walls});
  if (s.fluid.dynamic_viscosity > 0.0) s.terms.insert(Term::laminar_viscosity);
}

template <int D>
Real initial_density(const Scene<D>& s, const FluidSettings& fluid, const Vec<D>& x, Real surface) {
  const Real rho0 = s.fluid.rest_density;
  if (fluid.initial_pressure == FluidSettings::InitialPressure::zero) return rho0;
  const Real pressure = rho0 * -s.gravity[up_axis<D>] * std::max(0.0, surface - x[up_axis<D>]);
  return rho0 + pressure / sq(s.fluid.sound_speed);  // Eq. 20 inverted
}

template <int D>
Real add_water_in_tank(Scene<D>& s, const SphSettings& sph, const FluidSettings& fluid, const Vec<D>& water_lo,
                       const Vec<D>& water_hi, const Vec<D>& lo, const Vec<D>& hi, Real domain_top) {
  const Real dx = sph.dx;
  const Real surface = std::floor(water_hi[up_axis<D>] / dx + 1e-6) * dx + 0.5 * dx;
  const Real m = s.fluid.rest_density * std::pow(dx, D);
  s.n_moving = add_block<D>(s.particles, water_lo, water_hi, dx, m,
                            [&](const Vec<D>& x) { return initial_density(s, fluid, x, surface); }, Kind::fluid, 0);
  s.solid_begin = s.clamp_begin = s.n_moving;  // no solid
  add_box_walls<D>(s.particles, lo, hi, dx, wall_layers(sph), m, s.fluid.rest_density, 1);
  const Real margin = (wall_layers(sph) + 1) * dx;
  s.domain_min = lo - Vec<D>::Constant(margin);
  s.domain_max = hi + Vec<D>::Constant(margin);
  s.domain_max[up_axis<D>] = domain_top;
  return m;
}

template <int D> Real max_fluid_coordinate(const ProbeContext<D>& c, int axis) {
  Real best = -1e300;
  for (Index i = 0; i < c.scene.n_moving; ++i)
    if (c.scene.particles.kind[i] == Kind::fluid) best = std::max(best, c.position[i][axis]);
  return best;
}

template <int D> Real fluid_volume(const ProbeContext<D>& c) {
  Real v = 0.0;
  for (Index i = 0; i < c.scene.n_moving; ++i)
    if (c.scene.particles.kind[i] == Kind::fluid) v += c.scene.particles.mass[i] / c.density[i];
  return v;
}

template <int D> std::function<Real(const ProbeContext<D>&)> water_level_probe(Real x_probe, Real width) {
  return [x_probe, width](const ProbeContext<D>& c) {
    Real level = 0.0;
    for (Index i = 0; i < c.scene.n_moving; ++i)
      if (c.scene.particles.kind[i] == Kind::fluid && std::abs(c.position[i][0] - x_probe) <= width)
        level = std::max(level, c.position[i][up_axis<D>]);
    return level;
  };
}

template <int D> std::function<Real(const ProbeContext<D>&)> discharge_probe(Real x_probe, Real width) {
  return [x_probe, width](const ProbeContext<D>& c) {
    Real q = 0.0;
    for (Index i = 0; i < c.scene.n_moving; ++i)
      if (c.scene.particles.kind[i] == Kind::fluid && std::abs(c.position[i][0] - x_probe) < width)
        q += c.velocity[i][0] * c.scene.particles.mass[i] / c.density[i];
    return q / (2.0 * width);
  };
}

void add_tip_probes(Scene<2>& s, const std::vector<Index>& tip) {
  for (int axis : {0, 1})
    s.probes.push_back({axis == 0 ? "tip_ux" : "tip_uy", [tip, axis](const ProbeContext<2>& c) {
                          Real u = 0.0;
                          for (Index i : tip) u += c.position[i][axis] - c.scene.particles.position[i][axis];
                          return u / Real(tip.size());
                        }});
}

template <int D> Real penetrations(const ProbeContext<D>& c) {
  const Scene<D>& s = c.scene;
  if (!s.has_solid() || !s.has_fluid()) return 0.0;
  const CubicSpline<D> kernel(s.smoothing_length_of(s.solid_begin));
  std::vector<Vec<D>> solid(c.position.begin() + s.solid_begin, c.position.begin() + s.n_moving);
  CellList<D> cells(s.domain_min, s.domain_max, kernel.support());
  cells.bin(solid);
  // The colour gradient of every solid particle: about 0.59 / h on a lattice's outer row,
  // 0.07 / h on the next, 0 inside; its direction gives the outward normal.
  std::vector<Vec<D>> colour_gradient(solid.size(), Vec<D>::Zero());
  for (std::size_t b = 0; b < solid.size(); ++b)
    cells.for_each_near(solid[b], [&](Index k) {
      const Vec<D> r = solid[b] - solid[k];
      const Real d = r.norm();
      const Index j = s.solid_begin + k;
      if (d > 0.0) colour_gradient[b] += s.particles.mass[j] / c.density[j] * kernel.derivative(d) / d * r;
    });
  const Real surface = 0.3 / kernel.h;
  Index inside = 0;
  for (Index i = 0; i < s.solid_begin; ++i) {
    Real nearest2 = sq(kernel.support());
    Index nearest = -1;
    cells.for_each_near(c.position[i], [&](Index k) {
      const Real d2 = (c.position[i] - solid[k]).squaredNorm();
      if (d2 < nearest2) nearest2 = d2, nearest = k;
    });
    if (nearest < 0) continue;
    const Vec<D>& g = colour_gradient[nearest];
    // Nearer to an interior particle than to any surface one, or behind the nearest surface
    // particle (the gradient points into the solid).
    if (g.norm() < surface || (c.position[i] - solid[nearest]).dot(g) > 0.0) ++inside;
  }
  return Real(inside);
}

namespace {
template <int D> Real kinetic_energy(const ProbeContext<D>& c) {
  Real e = 0.0;
  for (Index i = 0; i < c.scene.n_moving; ++i) e += 0.5 * c.scene.particles.mass[i] * c.velocity[i].squaredNorm();
  return e;
}

template <int D> Real elastic_energy(const ProbeContext<D>& c) {
  const SolidMaterial& mat = c.scene.solid;
  Real e = 0.0;
  for (Index i = 0; i < c.scene.n_moving; ++i) {
    if (c.scene.particles.kind[i] != Kind::solid) continue;
    const Mat<D>& S = c.deviatoric_stress[i];
    // S:S with S_zz = -(S_xx + S_yy) in plane strain.
    const Real SS = D == 2 ? S.squaredNorm() + sq(S.trace()) : S.squaredNorm();
    const Real V = c.scene.particles.mass[i] / c.density[i];
    e += V * (SS / (4.0 * mat.shear_modulus) + sq(c.pressure[i]) / (2.0 * mat.bulk_modulus));
  }
  return e;
}

template <int D> Real total_energy(const ProbeContext<D>& c) {
  Real e = kinetic_energy(c) + elastic_energy(c);
  const Scene<D>& s = c.scene;
  const Real fluid_modulus = s.fluid.rest_density * sq(s.fluid.sound_speed);
  for (Index i = 0; i < s.n_moving; ++i) {
    const Real m = s.particles.mass[i];
    e -= m * s.gravity.dot(c.position[i]);
    if (s.particles.kind[i] == Kind::fluid) e += m / c.density[i] * sq(c.pressure[i]) / (2.0 * fluid_modulus);
  }
  return e;
}

/// Each moving particle's distance to its nearest neighbour of the same body, over its initial
/// spacing (capped at 1: pairs further apart than that are not looked for).
template <int D> std::vector<Real> nearest_neighbour_distance(const ProbeContext<D>& c) {
  const Scene<D>& s = c.scene;
  const Index n = s.n_moving;
  // Each particle's own initial spacing: h scales with it where the spacing varies.
  std::vector<Real> spacing(std::size_t(n), s.spacing);
  if (s.variable_spacing()) {
    const Real h_min = *std::min_element(s.particles.smoothing_length.begin(), s.particles.smoothing_length.end());
    for (Index i = 0; i < n; ++i) spacing[i] = s.spacing * s.smoothing_length_of(i) / h_min;
  }
  std::vector<Vec<D>> moving(c.position.begin(), c.position.begin() + n);
  CellList<D> cells(s.domain_min, s.domain_max, *std::max_element(spacing.begin(), spacing.end()));
  cells.bin(moving);
  std::vector<Real> nearest(std::size_t(n), 1.0);
  for (Index i = 0; i < n; ++i)
    cells.for_each_near(moving[i], [&](Index j) {
      if (j != i && s.particles.body[j] == s.particles.body[i])
        nearest[i] = std::min(nearest[i], (moving[i] - moving[j]).norm() / std::min(spacing[i], spacing[j]));
    });
  return nearest;
}
}  // namespace

template <int D> void add_stability_probes(Scene<D>& s) {
  s.probes.push_back({"kinetic_energy_J_per_m", kinetic_energy<D>});
  s.probes.push_back({"elastic_energy_J_per_m", elastic_energy<D>});
  s.probes.push_back({"total_energy_J_per_m", total_energy<D>});
  s.probes.push_back({"min_pair_distance_over_dx", [](const ProbeContext<D>& c) {
                        const auto d = nearest_neighbour_distance(c);
                        return *std::min_element(d.begin(), d.end());
                      }});
  s.probes.push_back({"paired_fraction", [](const ProbeContext<D>& c) {
                        const auto d = nearest_neighbour_distance(c);
                        Index solid = 0, paired = 0;
                        for (std::size_t i = 0; i < d.size(); ++i)
                          if (c.scene.particles.kind[i] == Kind::solid) ++solid, paired += d[i] < 0.5;
                        return solid > 0 ? Real(paired) / Real(solid) : 0.0;
                      }});
}

#define SPHFSI_INSTANTIATE(D)                                                                   \
  template void setup_sph<D>(Scene<D>&, const SphSettings&);                                   \
  template void setup_fluid<D>(Scene<D>&, const SphSettings&, const FluidSettings&, Real);     \
  template Real initial_density<D>(const Scene<D>&, const FluidSettings&, const Vec<D>&, Real);  \
  template Real add_water_in_tank<D>(Scene<D>&, const SphSettings&, const FluidSettings&, const Vec<D>&, \
                                     const Vec<D>&, const Vec<D>&, const Vec<D>&, Real);          \
  template Real max_fluid_coordinate<D>(const ProbeContext<D>&, int);                          \
  template Real fluid_volume<D>(const ProbeContext<D>&);                                       \
  template std::function<Real(const ProbeContext<D>&)> water_level_probe<D>(Real, Real);      \
  template std::function<Real(const ProbeContext<D>&)> discharge_probe<D>(Real, Real);       \
  template Real penetrations<D>(const ProbeContext<D>&);                                       \
  template void add_stability_probes<D>(Scene<D>&);
SPHFSI_INSTANTIATE(2)
SPHFSI_INSTANTIATE(3)
#undef SPHFSI_INSTANTIATE

}  // namespace sphfsi
