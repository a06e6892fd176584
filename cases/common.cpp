#include "cases/common.hpp"

#include <algorithm>

#include "src/kernels/cubic_spline.hpp"
#include "src/neighbors/cell_list.hpp"


namespace sphfsi {

void declare_common_parameters(Parameters& p) {
  using C = Parameters::Check;
  p.integer("dim", 2, "spatial dimension (2 or 3)");
  p.real("dx", 0.002, "m", "particle spacing", C::positive);
  p.real_or_auto("dt", std::nullopt, "s", "time step: a number for fixed steps, auto for the CFL limit (pc, kdk, kdk2, symplectic, verlet, dual) or adaptive steps (erk, ark)");
  p.real("t_end", 0.2, "s", "simulated end time", C::positive);
  p.real("frame_interval", 0.01, "s", "time between frames in frames.h5", C::positive);
  p.real("probe_interval", 0.001, "s", "time between rows of probes.csv", C::positive);
  p.text("probes", "",
         "probes of your own, after the case's: items separated by ';', each [NAME=]KIND(ARGS): pressure(x, y[, z], "
         "size_x, size_y[, size_z]) a sensor's pressure [Pa], level(x) the water level [m], velocity(x, y[, z]) [m/s]");
  p.real_or_auto("checkpoint_interval", std::nullopt, "s", "simulated time between checkpoints (auto: 10 frame intervals; 0: only at the end)", C::non_negative);
  p.real("checkpoint_minutes", 10.0, "min", "wall-clock time between checkpoints (0: none by the clock)", C::non_negative);
  p.integer("checkpoint_keep", 3, "checkpoints kept in DIR/checkpoints (the newest)");
  p.text("integrator", "pc", "pc, kdk (leapfrog kick-drift-kick, one evaluation), kdk2 (leapfrog, velocities kicked, the rest drifted; two evaluations), symplectic (DualSPHysics' symplectic position Verlet), verlet (DualSPHysics' Verlet), dual (SPHinXsys' dual-criteria time stepping: kdk2 acoustic steps, the pair configuration held over each advection step), erk:TABLE_NAME (an ARKode explicit Butcher table), ark:PAIR (ARKode ARKStep ImEx, e.g. ark:ark324: the barrier force implicit) or mri:COUPLING (ARKode MRIStep, fluid slow, solid fast)");
  p.integer("verlet_steps", 40, "verlet integrator: one forward-Euler step every this many steps", C::positive);
  p.real("advection_cfl", 0.25, "", "dual integrator: advection step advection_cfl h / max(|v|max, v_ref, nu / h), the pair configuration held over it", C::positive);
  p.integer("substeps", 1, "multi-rate solid sub-steps: pc, per fluid step dt (1: single-rate); kdk2 and dual, per step when 2 or more; mri, per stage interval; 0: as many as the solid's limit at substep_cfl needs (pc; one for the single-rate integrators)", C::non_negative);
  p.real("rtol", 1e-4, "", "relative tolerance of adaptive ERK runs", C::positive);
  p.real("atol", 1e-4, "", "absolute tolerance of adaptive ERK runs, in units of each field's scale (dx, sqrt(g H), rho0)", C::positive);
  p.real("cfl", 0.2, "", "C_cfl of the step limit dt <= C_cfl h / (c0 + |v|max)", C::positive);
  p.real("substep_cfl", 0.35, "", "C_cfl of the multi-rate solid sub-steps when substeps=0 (the paper's dt = 3e-6 s is 0.35 for its gate)", C::positive);
  p.real("alpha", 0.1, "", "Monaghan artificial viscosity coefficient (Eq. 22); 0 switches it off", C::non_negative);
  p.real_or_auto("wall_alpha", std::nullopt, "", "artificial viscosity coefficient of fluid-wall pairs; auto: alpha (the paper's); 0: the fluid slips along the walls as far as this term goes", C::non_negative);
  p.real("rho0", 1000.0, "kg/m^3", "fluid rest density", C::positive);
  p.real("beta", 2e6, "Pa", "fluid compressibility modulus, c0^2 = beta / rho0 (Eq. 20)", C::positive);
  p.real_or_auto("c0", std::nullopt, "m/s", "fluid sound speed; overrides beta when set");
  p.real("mu", 1e-3, "Pa s", "fluid dynamic viscosity (Eq. 19); 0 switches laminar viscosity off", C::non_negative);
  p.real("gravity", standard_gravity, "m/s^2", "gravitational acceleration (downwards; negative: a body force upwards)");
  p.text("kernel", "cubic", "smoothing kernel", {"cubic", "wendland"});
  p.real("h_factor", 1.3, "", "smoothing length h = h_factor dx", C::positive);
  p.text("density", "continuity", "density by continuity (Eq. 18) or summation (Eq. 17)", {"continuity", "summation"});
  p.real("xsph_epsilon", 0.5, "", "XSPH coefficient (Eq. 41); 0 switches XSPH off", C::non_negative);
  p.real("free_surface_threshold", 0.93, "", "fluid with rho < threshold rho0 gets P = 0", C::unit_interval);
  p.real("skin", 0.1, "", "Verlet skin of the neighbour list, as a fraction of the support 2h", C::non_negative);
  p.text("initial_pressure", "hydrostatic", "initial fluid pressure", {"hydrostatic", "zero"});
}

template <int D> void setup_sph(Scene<D>& s, const Parameters& p) {
  const Real dx = p.get_real("dx");
  s.spacing = dx;
  s.options.kernel = p.get_text("kernel") == "wendland" ? KernelKind::wendland_c2 : KernelKind::cubic_spline;
  s.options.smoothing_length = p.get_real("h_factor") * dx;
  s.options.alpha = p.get_real("alpha");
  const auto wall_alpha = p.get_real_or_auto("wall_alpha");
  s.options.wall_alpha = wall_alpha ? *wall_alpha : s.options.alpha;
  s.options.xsph_epsilon = p.get_real("xsph_epsilon");
  s.options.free_surface_threshold = p.get_real("free_surface_threshold");
  s.options.neighbor_skin = p.get_real("skin") * 2.0 * s.options.smoothing_length;
  s.options.cfl = p.get_real("cfl");
  s.options.substep_cfl = p.get_real("substep_cfl");
  s.gravity = Vec<D>::Zero();
  s.gravity[up_axis<D>] = -p.get_real("gravity");
  s.terms.insert(p.get_text("density") == "summation" ? Term::density_summation : Term::continuity);
  if (s.options.alpha > 0.0 || s.options.wall_alpha > 0.0) s.terms.insert(Term::artificial_viscosity);
  if (s.options.xsph_epsilon > 0.0) s.terms.insert(Term::xsph);
  if (p.get_real("gravity") != 0.0) s.terms.insert(Term::gravity);
}

template <int D> void setup_fluid(Scene<D>& s, const Parameters& p, Real depth) {
  setup_sph(s, p);
  const Real rho0 = p.get_real("rho0");
  s.fluid.rest_density = rho0;
  const auto c0 = p.get_real_or_auto("c0");
  s.fluid.sound_speed = c0 ? *c0 : std::sqrt(p.get_real("beta") / rho0);
  s.fluid.dynamic_viscosity = p.get_real("mu");
  s.velocity_scale = std::sqrt(std::max(p.get_real("gravity"), 1e-3) * depth);
  s.terms.insert({Term::pressure_force, Term::free_surface, Term::dummy_walls});
  if (s.fluid.dynamic_viscosity > 0.0) s.terms.insert(Term::laminar_viscosity);
}

template <int D>
Real initial_density(const Scene<D>& s, const Parameters& p, const Vec<D>& x, Real surface) {
  const Real rho0 = s.fluid.rest_density;
  if (p.get_text("initial_pressure") == "zero") return rho0;
  const Real pressure = rho0 * p.get_real("gravity") * std::max(0.0, surface - x[up_axis<D>]);
  return rho0 + pressure / sq(s.fluid.sound_speed);  // Eq. 20 inverted
}

template <int D>
Real add_water_in_tank(Scene<D>& s, const Parameters& p, const Vec<D>& water_lo, const Vec<D>& water_hi,
                       const Vec<D>& lo, const Vec<D>& hi, Real domain_top) {
  const Real dx = p.get_real("dx");
  const Real surface = std::floor(water_hi[up_axis<D>] / dx + 1e-6) * dx + 0.5 * dx;
  const Real m = s.fluid.rest_density * std::pow(dx, D);
  s.n_moving = add_block<D>(s.particles, water_lo, water_hi, dx, m,
                            [&](const Vec<D>& x) { return initial_density(s, p, x, surface); }, Kind::fluid, 0);
  s.solid_begin = s.clamp_begin = s.n_moving;  // no solid
  add_box_walls<D>(s.particles, lo, hi, dx, wall_layers(p), m, s.fluid.rest_density, 1);
  const Real margin = (wall_layers(p) + 1) * dx;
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
  template void setup_sph<D>(Scene<D>&, const Parameters&);                                    \
  template void setup_fluid<D>(Scene<D>&, const Parameters&, Real);                            \
  template Real initial_density<D>(const Scene<D>&, const Parameters&, const Vec<D>&, Real);   \
  template Real add_water_in_tank<D>(Scene<D>&, const Parameters&, const Vec<D>&, const Vec<D>&, \
                                     const Vec<D>&, const Vec<D>&, Real);                       \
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
