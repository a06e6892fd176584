#pragma once
// Probes a user places with the `probes` parameter (every case): pressure sensors, water-level
// gauges and velocity points, written to probes.csv after the case's own columns.
#include <string>

#include "src/scene/scene.hpp"

namespace sphfsi {

/// Adds the probes `spec` names: items separated by ';', each `[NAME=]KIND(ARGS)` with
///   pressure(x, y[, z], size_x, size_y[, size_z])
///                              a sensor's pressure: the kernel (Shepard) average of the
///                              fluid's pressure at points about half a spacing apart over the
///                              box of these extents centred at the point (0 along a wall's
///                              normal: a sensor on a wall's surface), a point counting 0 where
///                              no fluid particle is within the kernel's support (dry). The
///                              walls' dummy particles are left out: their densities keep the
///                              compression of an impact (docs/validation.md). column NAME_Pa
///   level(x)                   the highest fluid particle within one spacing of x  NAME_m
///   velocity(x, y[, z])        the fluid's Shepard-averaged velocity at the point, 0 where the
///                              fluid fills less than half the kernel's weight
///                                                    columns NAME_u_mps, NAME_v_mps[, NAME_w_mps]
/// NAME defaults to the kind and its number among the items (pressure1, level2, ...). Throws
/// InputError naming the item for a bad kind, argument count, number, name or a point outside
/// the domain.
template <int D> void add_user_probes(Scene<D>& scene, const std::string& spec);

}  // namespace sphfsi
