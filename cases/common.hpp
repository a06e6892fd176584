#pragma once
// Parameters and scene set-up shared by the fluid cases.
#include <cmath>

#include "src/scene/parameters.hpp"
#include "src/scene/geometry.hpp"
#include "src/scene/scene.hpp"

namespace sphfsi {

constexpr Real standard_gravity = 9.81;

/// Declares the parameters every case accepts (dx, dt, t_end, frame_interval, ...).
void declare_common_parameters(Parameters& p);

/// Spacing, kernel, smoothing length, artificial viscosity, XSPH, step limit, body force, and
/// the terms common to every body (continuity or summation, artificial viscosity, XSPH, gravity).
template <int D> void setup_sph(Scene<D>& s, const Parameters& p);

/// setup_sph plus the fluid material and the fluid terms.
template <int D> void setup_fluid(Scene<D>& s, const Parameters& p, Real depth);

/// Number of dummy-wall layers covering the kernel support: 3 for h = 1.3 dx.
inline int wall_layers(const Parameters& p) { return int(std::ceil(2.0 * p.get_real("h_factor") - 1e-9)); }

/// Initial fluid density: hydrostatic (P = rho0 g (surface - y) through the EOS) or rho0.
template <int D> Real initial_density(const Scene<D>& s, const Parameters& p, const Vec<D>& x, Real surface);

/// Probe helpers over the fluid particles.
template <int D> Real max_fluid_coordinate(const ProbeContext<D>& c, int axis);
template <int D> Real fluid_volume(const ProbeContext<D>& c);

}  // namespace sphfsi
