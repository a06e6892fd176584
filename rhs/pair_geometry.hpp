#pragma once
// What every pair term reads: the particle fields of the current state and the geometry of one
// pair, computed once per pair by the pair loop.
#include <type_traits>
#include <vector>

#include "src/core/types.hpp"

namespace sphfsi {

/// Read-only views of all N particles for one evaluation of f(t, y).
template <int D> struct ParticleFields {
  const Vec<D>* r;     // positions [m]
  const Vec<D>* v;     // velocities [m/s] (zero for walls)
  const Real* rho;     // densities [kg/m^3]
  const Real* p;       // pressures [Pa]
  const Real* m;       // masses [kg]
  const Real* h;       // smoothing lengths [m]
  const Kind* kind;
  // Per-particle factors computed once per evaluation, so pair terms divide less.
  const Real* volume;       // m / rho [m^D]
  const Real* p_over_rho2;  // P / rho^2
  // Solids (zero elsewhere):
  const Mat<D>* deviatoric;         // S [Pa]
  const Mat<D>* stress_over_rho2;   // sigma / rho^2 = (S - P I) / rho^2
  const Vec<D>* normal;             // interface normal into the fluid; zero off the interface
  const Mat<D>* kernel_correction;  // C_i of kernel_correction.hpp (the option's runs only)
};

/// Geometry of the pair (i, j): r_ij = r_i - r_j, d_ij = |r_ij|, W_ij, gradW_ij = grad_i W(r_ij),
/// and the reciprocals several terms share (the pair loop gets all three from one division).
template <int D> struct PairGeom {
  Vec<D> r_ij;
  Real d_ij;
  Real h_ij;         // pair smoothing length [m]
  Real W_ij;
  Vec<D> gradW_ij;
  Real inv_r2_eta2;  // 1 / (|r_ij|^2 + eta^2), eta = 0.1 h (Eq. 19 and 22)
  Real inv_rho_sum;  // 1 / (rho_i + rho_j) = 1 / (2 rho_bar_ij)
};

/// Rates gathered onto particle i over its neighbours.
template <int D> struct RateAccumulator {
  Vec<D> dvdt = Vec<D>::Zero();       // [m/s^2]
  Real drhodt = 0.0;                  // [kg/m^3/s]
  Vec<D> xsph_shift = Vec<D>::Zero(); // XSPH velocity correction, v_hat - v [m/s]
  // Solids:
  Mat<D> velocity_gradient = Mat<D>::Zero();  // dv_a/dx_b [1/s]
  Mat<D> spin = Mat<D>::Zero();               // W [1/s]
  Mat<D> strain_term = Mat<D>::Zero();        // 2 G (D - tr(D)/3 I) [Pa/s]
  Mat<D> dSdt = Mat<D>::Zero();               // [Pa/s]
  Vec<D> colour_gradient = Vec<D>::Zero();    // grad of the solid's colour function [1/m]
  Mat<D> kernel_moment = Mat<D>::Zero();      // M_i of kernel_correction.hpp
};

/// The rates of a pair per unit of the other particle's mass or volume, the same for both
/// particles up to the sign: the pair terms of this form (equal and opposite forces, the
/// continuity sum, XSPH) add to it in
///   void pair_flux(Index i, Index j, const PairGeom<D>&, const ParticleFields<D>&, PairFlux<D>&) const
/// and the pair loops weigh it once per pair (add_flux_on_i, add_flux_on_j):
///   dv_i/dt += m_j force,          dv_j/dt -= m_i force
///   drho_i/dt += V_j divergence,   drho_j/dt += V_i divergence   (times rho: Continuity::finish)
///   xsph_i += m_j smoothing,       xsph_j -= m_i smoothing
/// so a symmetric sweep (symmetric_pair_loop.hpp) evaluates the pair once for both particles.
/// Other terms define interact(i, j, g, f, acc), onto i alone.
template <int D> struct PairFlux {
  Vec<D> force = Vec<D>::Zero();      // [m^4 kg^-1 s^-2]: dv/dt per kg of the other particle
  Real divergence = 0.0;              // (v_i - v_j) . gradW_ij [m^-D s^-1]
  Vec<D> smoothing = Vec<D>::Zero();  // XSPH shift per kg of the other particle
};
/// PairFlux with the pair's part of a solid's velocity gradient, weighed as the divergence is:
///   L_i += V_j velocity_gradient,  L_j += V_i velocity_gradient
/// A term whose pair_flux takes a SolidPairFlux (VelocityGradient) makes the loops carry it; the
/// fluid's loops carry the plain PairFlux and do not weigh or store the tensor.
template <int D> struct SolidPairFlux : PairFlux<D> {
  Mat<D> velocity_gradient = Mat<D>::Zero();  // -(v_i - v_j) (x) gradW_ij [m^-D s^-1]
};

/// What a symmetric sweep adds onto the second particle of a pair (the rates of PairFlux).
template <int D> struct PairSums {
  Vec<D> dvdt = Vec<D>::Zero();
  Real drhodt = 0.0;
  Vec<D> xsph_shift = Vec<D>::Zero();
  PairSums& operator+=(const PairSums& o) {
    dvdt += o.dvdt;
    drhodt += o.drhodt;
    xsph_shift += o.xsph_shift;
    return *this;
  }
};
/// The same for SolidPairFlux.
template <int D> struct SolidPairSums : PairSums<D> {
  Mat<D> velocity_gradient = Mat<D>::Zero();
  SolidPairSums& operator+=(const SolidPairSums& o) {
    PairSums<D>::operator+=(o);
    velocity_gradient += o.velocity_gradient;
    return *this;
  }
};

/// i's rates from its pair with j.
template <int D, class Flux, class Acc> void add_flux_on_i(const Flux& flux, Index j, const ParticleFields<D>& f, Acc& acc) {
  acc.dvdt += f.m[j] * flux.force;
  acc.drhodt += f.volume[j] * flux.divergence;
  acc.xsph_shift += f.m[j] * flux.smoothing;
  if constexpr (std::is_same_v<Flux, SolidPairFlux<D>>) acc.velocity_gradient += f.volume[j] * flux.velocity_gradient;
}
/// j's rates from its pair with i.
template <int D, class Flux, class Acc> void add_flux_on_j(const Flux& flux, Index i, const ParticleFields<D>& f, Acc& acc) {
  acc.dvdt -= f.m[i] * flux.force;
  acc.drhodt += f.volume[i] * flux.divergence;
  acc.xsph_shift -= f.m[i] * flux.smoothing;
  if constexpr (std::is_same_v<Flux, SolidPairFlux<D>>) acc.velocity_gradient += f.volume[i] * flux.velocity_gradient;
}

/// Whether a term's pair rate has the form of PairFlux (or of SolidPairFlux).
template <int D, class Term>
inline constexpr bool has_pair_flux =
    requires(const Term& t, const PairGeom<D>& g, const ParticleFields<D>& f, SolidPairFlux<D>& flux) {
      t.pair_flux(0, 0, g, f, flux);
    };
/// Whether it needs SolidPairFlux's tensor.
template <int D, class Term>
inline constexpr bool needs_solid_flux =
    has_pair_flux<D, Term> && !requires(const Term& t, const PairGeom<D>& g, const ParticleFields<D>& f, PairFlux<D>& flux) {
      t.pair_flux(0, 0, g, f, flux);
    };
/// The flux that the pair loops sum a set of terms into, and the symmetric sweep's sums of it.
template <int D, class... Terms>
using PairFluxOf = std::conditional_t<(needs_solid_flux<D, Terms> || ...), SolidPairFlux<D>, PairFlux<D>>;
template <int D, class Flux>
using PairSumsOf = std::conditional_t<std::is_same_v<Flux, SolidPairFlux<D>>, SolidPairSums<D>, PairSums<D>>;

/// The sum of the PairFlux terms among `terms` for the pair (i, j); the others add nothing.
template <int D, class... Terms>
PairFluxOf<D, Terms...> sum_pair_flux(Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f,
                                      const Terms&... terms) {
  PairFluxOf<D, Terms...> flux;
  auto add = [&](const auto& term) {
    if constexpr (has_pair_flux<D, std::decay_t<decltype(term)>>) term.pair_flux(i, j, g, f, flux);
  };
  (add(terms), ...);
  return flux;
}

/// A term's rate onto i from neighbour j, whichever of the two forms it has.
template <int D, class Term>
void interact_on_i(const Term& term, Index i, Index j, const PairGeom<D>& g, const ParticleFields<D>& f,
                   RateAccumulator<D>& acc) {
  if constexpr (has_pair_flux<D, Term>) {
    add_flux_on_i<D>(sum_pair_flux<D>(i, j, g, f, term), j, f, acc);
  } else {
    term.interact(i, j, g, f, acc);
  }
}

}  // namespace sphfsi
