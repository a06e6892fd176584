#pragma once
#include <cmath>

#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Monaghan artificial viscosity, METHOD.md Eq. 22.
///   Pi_ij = -alpha c_bar mu_ij / rho_bar_ij  when v_ij . r_ij < 0, else 0,
///   mu_ij = h (v_ij . r_ij) / (|r_ij|^2 + 0.01 h^2),   dv_i/dt -= sum_j m_j Pi_ij gradW_ij,
/// c_bar and rho_bar the pair means. Solid particles have the solid's sound speed, fluid and
/// walls the fluid's, so a fluid-solid pair has the same Pi_ij seen from either side. Pairs with
/// a wall particle take wall_alpha (the paper's: alpha; 0 lets the fluid slip along the walls
/// as far as this term goes).
template <int D> struct ArtificialViscosity {
  Real alpha;
  Real fluid_sound_speed;  // [m/s]
  Real solid_sound_speed;  // [m/s]
  Real wall_alpha = alpha;
  Real sound_speed(Kind k) const { return k == Kind::solid ? solid_sound_speed : fluid_sound_speed; }
  void pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) const {
    // Receding pairs add zero through min(v_ij . r_ij, 0) = (x - |x|) / 2 rather than a branch,
    // whose outcome is random in a flow (see CubicSpline::shape).
    const Real x = (f.v[i] - f.v[j]).dot(g.r_ij);
    const Real vr = 0.5 * (x - std::abs(x));
    const Real mu_ij = g.h_ij * vr * g.inv_r2_eta2;  // 0.01 h^2 = eta^2
    const Real c_sum = sound_speed(f.kind[i]) + sound_speed(f.kind[j]);
    const Real a = f.kind[i] == Kind::wall || f.kind[j] == Kind::wall ? wall_alpha : alpha;
    const Real Pi_ij = -a * c_sum * mu_ij * g.inv_rho_sum;  // c_bar / rho_bar = c_sum / rho_sum
    flux.force -= Pi_ij * g.gradW_ij;
  }
};

}  // namespace sphfsi
