#pragma once
#include "rhs/pair_geometry.hpp"

namespace sphfsi {

/// Hypoelastic deviatoric stress rate with the Jaumann derivative, METHOD.md Eq. 6:
///   dS/dt = 2 G (D - tr(D)/3 I) + S W^T + W S
/// (S_ik W_jk + S_kj W_ik in index form). In 2D the plate is in plane strain: D_zz = 0 and
/// tr(D) = D_xx + D_yy. Runs after the velocity gradient of the same pass; also keeps the
/// strain term and the spin for the semi-implicit update of Eq. 28.
template <int D> struct JaumannStressRate {
  Real shear_modulus;  // G [Pa]

  void finish(Index i, const ParticleFields<D>& f, RateAccumulator<D>& acc) const {
    const Mat<D>& G = acc.velocity_gradient;
    const Mat<D> strain_rate = 0.5 * (G + G.transpose());
    acc.spin = 0.5 * (G - G.transpose());
    acc.strain_term = 2.0 * shear_modulus * (strain_rate - strain_rate.trace() / 3.0 * Mat<D>::Identity());
    const Mat<D>& S = f.deviatoric[i];
    acc.dSdt = acc.strain_term + S * acc.spin.transpose() + acc.spin * S;
  }
};

}  // namespace sphfsi
