#pragma once
// Parameters and scene set-up shared by the fluid cases.
#include <cmath>

#include "src/scene/geometry.hpp"
#include "src/scene/scene.hpp"
#include "src/scene/settings.hpp"

namespace sphfsi {

constexpr Real standard_gravity = 9.81;

/// The SPH settings every case accepts: spacing, kernel, smoothing length, artificial viscosity,
/// XSPH, the step limits' CFL numbers, the body force, density by continuity or summation.
struct SphSettings {
  enum class Density { continuity, summation };
  Real dx = 0.002;
  Real cfl = 0.2, substep_cfl = 0.35;
  Real alpha = 0.1;
  std::optional<Real> wall_alpha;
  Real gravity = standard_gravity;
  KernelKind kernel = KernelKind::cubic_spline;
  Real h_factor = 1.3;
  Density density = Density::continuity;
  Real xsph_epsilon = 0.5;
  Real skin = 0.1;
  void bind(ParameterBinding& b);
};

/// The fluid's material and initial state, accepted by every case.
struct FluidSettings {
  enum class InitialPressure { hydrostatic, zero };
  Real rho0 = 1000.0, beta = 2e6;
  std::optional<Real> c0;
  Real mu = 1e-3;
  Real free_surface_threshold = 0.93;
  InitialPressure initial_pressure = InitialPressure::hydrostatic;
  void bind(ParameterBinding& b);
};

/// Declares the parameters every case accepts: SphSettings and FluidSettings.
void declare_common_parameters(Parameters& p);

/// Spacing, kernel, smoothing length, artificial viscosity, XSPH, step limit, body force, and
/// the terms common to every body (continuity or summation, artificial viscosity, XSPH, gravity).
template <int D> void setup_sph(Scene<D>& s, const SphSettings& sph);

/// setup_sph plus the fluid material and the fluid terms.
template <int D> void setup_fluid(Scene<D>& s, const SphSettings& sph, const FluidSettings& fluid, Real depth);

/// Number of dummy-wall layers covering the kernel support: 3 for h = 1.3 dx.
inline int wall_layers(const SphSettings& sph) { return int(std::ceil(2.0 * sph.h_factor - 1e-9)); }

/// Initial fluid density: hydrostatic (P = rho0 g (surface - y) through the EOS, g the scene's
/// body force) or rho0.
template <int D> Real initial_density(const Scene<D>& s, const FluidSettings& fluid, const Vec<D>& x, Real surface);

/// Water in a tank (after setup_fluid): fluid particles on the lattice of spacing dx in [water_lo, water_hi] (their
/// density by initial_density, the surface half a spacing above the top row), the scene's moving
/// range, then dummy walls around the open-topped box [lo, hi] (METHOD §3); the domain reaches a
/// margin past the walls and up to domain_top. Returns the particle mass rho0 dx^D.
template <int D>
Real add_water_in_tank(Scene<D>& s, const SphSettings& sph, const FluidSettings& fluid, const Vec<D>& water_lo, const Vec<D>& water_hi,
                       const Vec<D>& lo, const Vec<D>& hi, Real domain_top);

/// Probe helpers over the fluid particles.
template <int D> Real max_fluid_coordinate(const ProbeContext<D>& c, int axis);
template <int D> Real fluid_volume(const ProbeContext<D>& c);
/// The highest fluid particle within `width` of x = x_probe [m].
template <int D> std::function<Real(const ProbeContext<D>&)> water_level_probe(Real x_probe, Real width);
/// Volume flux per unit width in +x through the section x = x_probe: the flux of the fluid in a
/// slab 2 width wide around it, q = sum u_i V_i / (2 width) [m^2/s].
template <int D> std::function<Real(const ProbeContext<D>&)> discharge_probe(Real x_probe, Real width);
/// Probes tip_ux, tip_uy: the mean displacement of the `tip` particles from their initial
/// positions [m].
void add_tip_probes(Scene<2>& s, const std::vector<Index>& tip);
/// The probes the integrator studies judge stability by (docs/integrators.md):
/// kinetic_energy_J_per_m, elastic_energy_J_per_m (solid bodies: V (S:S / (4 G) + P^2 / (2 K))),
/// total_energy_J_per_m (those two, the fluid's compression energy V P^2 / (2 rho0 c0^2) and the
/// potential energy in the body force), min_pair_distance_over_dx (the closest two moving
/// particles of one body, over their initial spacing) and paired_fraction (the fraction of the
/// solid particles with a neighbour of their body closer than half their spacing: the tensile
/// instability's pairing raises it, where one pair squeezed in a corner would not; fluid pairs at
/// a sharp gate edge are an artefact of coarse runs, not an instability, and are left out).
/// Energies per unit width in 2D.
template <int D> void add_stability_probes(Scene<D>& s);
/// Fluid particles inside the solid: those whose nearest solid particle (within the kernel
/// support) is an interior one, or a surface one (colour gradient |grad c| > 0.3 / h) that the
/// fluid particle lies behind, (x - x_b) . grad c_b > 0. Needs no interface list, so it checks
/// every face of every solid body.
template <int D> Real penetrations(const ProbeContext<D>& c);

}  // namespace sphfsi
