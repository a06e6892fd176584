// oscillating-plate (METHOD §6.2, Gray et al. 2001): the clamped plate released with the first
// bending mode's velocity profile (Eq. 45-46).
#include <cmath>

#include "cases/plate.hpp"
#include "cases/registry.hpp"
#include "cases/solid_common.hpp"

namespace sphfsi {
namespace {

struct ReleaseSettings {
  Real v0L = 0.01, kL = 1.875;
  void bind(ParameterBinding& b) {
    using C = Parameters::Check;
    b.real(v0L, "v0L", "", "tip speed over c0 of the initial velocity (Eq. 45)", C::non_negative);
    b.real(kL, "kL", "", "k L of the first bending mode (Eq. 46)", C::positive);
  }
};

void declare(Parameters& p) {
  declare_plate_parameters(p);
  declare_settings<ReleaseSettings>(p);
}

Scene<2> build(const Parameters& p) {
  Scene<2> s = build_plate(p, "oscillating-plate");
  // Eq. 45-46: v_y = c0 v0L f(x) / f(L), x from the clamped end.
  const auto release = read_settings<ReleaseSettings>(p);
  const Real L = read_settings<PlateSettings>(p).plate_length, kL = release.kL, k = kL / L;
  auto f = [&](Real x) {
    return (std::cos(kL) + std::cosh(kL)) * (std::cosh(k * x) - std::cos(k * x)) +
           (std::sin(kL) - std::sinh(kL)) * (std::sinh(k * x) - std::sin(k * x));
  };
  const Real c0 = s.solid.sound_speed(), v0L = release.v0L;
  for (Index i = 0; i < s.clamp_begin; ++i) s.particles.velocity[i][1] = c0 * v0L * f(s.particles.position[i][0]) / f(L);
  s.velocity_scale = std::max(v0L, 1e-3) * c0;
  return s;
}

/// Table 1's numbers: A/L from the first maximum of |tip_uy|, T c0 / L from the mean spacing of
/// the zero crossings (half periods).
nlohmann::json results(const ProbeTable& probes, const Parameters& p) {
  const auto uy = probes.column("tip_uy");
  const Real L = read_settings<PlateSettings>(p).plate_length;
  const Real c0 = solid_material(read_settings<SolidSettings>(p)).sound_speed();
  nlohmann::json r;
  for (std::size_t k = 1; k + 1 < uy.size(); ++k)
    if (std::abs(uy[k]) >= std::abs(uy[k - 1]) && std::abs(uy[k]) > std::abs(uy[k + 1])) {
      r["amplitude_over_L"] = std::abs(uy[k]) / L;
      r["first_peak_time_s"] = probes.time[k];
      break;
    }
  std::vector<double> crossings = zero_crossings(probes, "tip_uy", 0.0);
  if (!crossings.empty()) {
    crossings.insert(crossings.begin(), 0.0);  // released from uy = 0
    const double half = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    r["period_s"] = 2.0 * half;
    r["period_c0_over_L"] = 2.0 * half * c0 / L;
    r["zero_crossings"] = crossings.size() - 1;
  }
  return r;
}

}  // namespace

CaseInfo oscillating_plate_case() {
  return {"oscillating-plate", "Gray's clamped hypoelastic plate oscillating in its first mode (METHOD 6.2, 2D)",
          declare, build, nullptr, results};
}

}  // namespace sphfsi
