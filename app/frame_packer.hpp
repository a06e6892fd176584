#pragma once
// A frame's arrays from the right-hand side's unpacked state: positions, velocities and
// displacements as 3-vectors, the deviatoric stress in Voigt order and its von Mises value,
// pressure, density, mass, body and kind. The arrays are refilled in place, so a run keeps one
// FrameData from frame to frame and its pages are not faulted in again for every frame.
#include "rhs/sph_rhs.hpp"
#include "src/core/parallel.hpp"
#include "src/io/hdf5_frames.hpp"

namespace sphfsi {

template <int D> void pack_frame(FrameData& f, double t, const Scene<D>& scene, const SphRhs<D>& rhs, const Real* rho) {
  f.time = t;
  f.count = std::size_t(scene.particles.size());
  f.position.assign(3 * f.count, 0.0);
  f.velocity.assign(3 * f.count, 0.0);
  f.displacement.assign(3 * f.count, 0.0);
  f.deviatoric_stress.assign(6 * f.count, 0.0);
  f.von_mises.resize(f.count);
  f.body.resize(f.count);
  f.kind.resize(f.count);
#pragma omp parallel for schedule(static) if (worth_a_team(24 * f.count))
  for (std::size_t i = 0; i < f.count; ++i) {
    f.body[i] = scene.particles.body[i];
    f.kind[i] = int(scene.particles.kind[i]);
    for (int d = 0; d < D; ++d) {
      f.position[3 * i + d] = rhs.positions()[i][d];
      f.velocity[3 * i + d] = rhs.velocities()[i][d];
      f.displacement[3 * i + d] = rhs.positions()[i][d] - scene.particles.position[i][d];
    }
    // Voigt order xx, yy, zz, xy, yz, xz; in 2D (plane strain) S_zz = -(S_xx + S_yy).
    const Mat<D>& S = rhs.deviatoric_stresses()[i];
    double* v = &f.deviatoric_stress[6 * i];
    v[0] = S(0, 0), v[1] = S(1, 1), v[3] = S(0, 1);
    if constexpr (D == 3) v[2] = S(2, 2), v[4] = S(1, 2), v[5] = S(0, 2);
    else v[2] = -S.trace();
    f.von_mises[i] = von_mises<D>(S);
  }
  f.pressure = rhs.pressures();
  f.density.assign(rho, rho + f.count);
  f.mass = scene.particles.mass;
}

}  // namespace sphfsi
