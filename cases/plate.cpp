#include "cases/plate.hpp"

#include <cmath>

#include "cases/common.hpp"
#include "cases/solid_common.hpp"

namespace sphfsi {

void PlateSettings::bind(ParameterBinding& b) {
  using C = Parameters::Check;
  b.real(plate_length, "plate_length", "m", "free length L of the plate", C::positive);
  b.real(plate_thickness, "plate_thickness", "m", "thickness H of the plate", C::positive);
  b.real(clamp_length, "clamp_length", "m", "length of the held insert behind the clamped end", C::non_negative);
}

void declare_plate_parameters(Parameters& p) {
  declare_solid_parameters(p, 1000.0, 3.25e6, 7.15e5);  // Gray's plate: E = 2.0 MPa, nu = 0.3975
  declare_settings<PlateSettings>(p);
  p.set_default("dx", std::to_string(0.02 / 15));  // 15 particles across H
  p.set_default("gravity", "0");
  p.set_default("alpha", "1");
  p.set_default("t_end", "0.6");
  p.set_default("frame_interval", "0.02");
  p.set_default("probe_interval", "0.001");
  p.set_default("initial_pressure", "zero");
}

Scene<2> build_plate(const Parameters& p, const std::string& case_name) {
  Scene<2> s;
  s.case_name = case_name;
  s.bodies = {"plate", "clamp"};
  const auto sph = read_settings<SphSettings>(p);
  const auto plate = read_settings<PlateSettings>(p);
  const Real dx = sph.dx, L = plate.plate_length, H = plate.plate_thickness;
  const long nx = std::lround(L / dx), ny = std::lround(H / dx), nc = std::lround(plate.clamp_length / dx);
  if (ny < 2) throw InputError("dx = " + std::to_string(dx) + ": the plate needs at least 2 particles across its thickness");
  if (nc == 0) throw InputError("clamp_length: the plate needs a clamp (a held insert of at least one spacing)");
  check_block_size(double(nx + nc) * double(ny), dx);
  setup_sph(s, sph);
  setup_solid(s, read_settings<SolidSettings>(p));
  s.solid_begin = 0;
  const Real rho = s.solid.rest_density, m = rho * dx * dx;
  auto add_columns = [&](long first, long last, std::uint16_t body) {
    for (long i = first; i < last; ++i)
      for (long j = 0; j < ny; ++j) s.particles.add({(Real(i) + 0.5) * dx, -0.5 * H + (Real(j) + 0.5) * dx}, m, rho, Kind::solid, body);
  };
  add_columns(0, nx, 0);
  s.clamp_begin = s.particles.size();
  add_columns(-nc, 0, 1);
  s.n_moving = s.particles.size();
  s.velocity_scale = 0.01 * s.solid.sound_speed();  // error weight: the paper's tip speed, v0L c0
  const Real margin = 0.5 * L + 4 * dx;
  s.domain_min = Vec<2>(-Real(nc) * dx - margin, -L - margin);
  s.domain_max = Vec<2>(L + margin, L + margin);

  // Tip: the free end's particle(s) closest to mid-thickness (one for odd ny, two for even).
  std::vector<Index> tip;
  for (Index i = 0; i < s.clamp_begin; ++i) {
    const Vec<2>& x = s.particles.position[i];
    if (std::abs(x[0] - (Real(nx) - 0.5) * dx) < 1e-9 && std::abs(x[1]) < 0.5 * dx + 1e-9) tip.push_back(i);
  }
  add_tip_probes(s, tip);
  add_stability_probes(s);
  return s;
}

std::vector<double> zero_crossings(const ProbeTable& probes, const std::string& column, double offset) {
  return zero_crossings(probes.time, probes.column(column), offset);
}

std::vector<double> zero_crossings(const std::vector<double>& time, const std::vector<double>& u, double offset) {
  std::vector<double> t;
  for (std::size_t k = 1; k < u.size(); ++k) {
    const double a = u[k - 1] - offset, b = u[k] - offset;
    if (time[k - 1] > 0.0 && a != b && ((a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)))
      t.push_back(time[k - 1] + (time[k] - time[k - 1]) * a / (a - b));
  }
  return t;
}

}  // namespace sphfsi
