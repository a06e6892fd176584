#pragma once
// What every pair term reads: the particle fields of the current state and the geometry of one
// pair, computed once per pair by the pair loop.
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
  const Mat<D>* artificial_stress;  // R (Eq. 29-36), already divided by rho^2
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

}  // namespace sphfsi
