// dam-break: the Martin & Moyce (1952) column of height 2a and width a collapsing in a long tank.
#include <algorithm>
#include <cmath>

#include "cases/common.hpp"
#include "cases/registry.hpp"
#include "src/io/reference_data.hpp"

namespace sphfsi {
namespace {

struct DamBreakSettings {
  Real column_width = 0.1, column_height = 0.2, tank_length = 0.6, tank_height = 0.3, tank_width = 0.1;
  void bind(ParameterBinding& b) {
    using C = Parameters::Check;
    b.real(column_width, "column_width", "m", "width a of the water column", C::positive);
    b.real(column_height, "column_height", "m", "height of the water column (2a in Martin & Moyce)", C::positive);
    b.real(tank_length, "tank_length", "m", "inner length of the tank", C::positive);
    b.real(tank_height, "tank_height", "m", "height of the tank walls", C::positive);
    b.real(tank_width, "tank_width", "m", "inner width of the tank across the flow (3D only)", C::positive);
  }
};

void declare(Parameters& p) {
  declare_settings<DamBreakSettings>(p);
  p.set_default("t_end", "0.3");
  p.set_default("frame_interval", "0.02");
  p.set_default("probe_interval", "0.005");
}

template <int D> Scene<D> build(const Parameters& p) {
  Scene<D> s;
  s.case_name = "dam-break";
  s.bodies = {"water", "tank"};
  const auto sph = read_settings<SphSettings>(p);
  const auto fluid = read_settings<FluidSettings>(p);
  const auto dam = read_settings<DamBreakSettings>(p);
  const Real dx = sph.dx, a = dam.column_width, H = dam.column_height;
  const Real L = dam.tank_length, wall = dam.tank_height, W = dam.tank_width;
  if (a >= L) throw InputError("column_width must be smaller than tank_length");
  setup_fluid(s, sph, fluid, H);
  constexpr int up = up_axis<D>;
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Constant(W);
  hi[0] = L;
  hi[up] = wall;
  Vec<D> water_lo = Vec<D>::Constant(dx), water_hi = Vec<D>::Constant(W - dx);
  water_hi[0] = a;
  water_hi[up] = H;
  add_water_in_tank<D>(s, sph, fluid, water_lo, water_hi, lo, hi, 2.0 * wall);  // room for the splash up the far wall
  // Surge front: the leading fluid particle, measured from the back wall (x = 0). Fluid starts
  // one spacing from the wall line and the wall layer's own half spacing stands in front of it,
  // so x_front = a at t = 0.
  s.probes.push_back({"surge_front_m", [](const ProbeContext<D>& c) { return max_fluid_coordinate(c, 0); }});
  return s;
}

/// RMSE of Z = x/a against Martin & Moyce (a = 2.25 in series) at their T = t sqrt(2g/a) up to
/// the end of the run and before the front reaches the far wall.
nlohmann::json results(const ProbeTable& probes, const Parameters& p) {
  const auto dam = read_settings<DamBreakSettings>(p);
  const Real a = dam.column_width, g = read_settings<SphSettings>(p).gravity, L = dam.tank_length;
  const auto front = probes.column("surge_front_m");
  std::vector<double> T, Z;
  for (std::size_t k = 0; k < front.size(); ++k) {
    T.push_back(probes.time[k] * std::sqrt(2.0 * g / a));
    Z.push_back(front[k] / a);
  }
  nlohmann::json r = {{"front_Z_final", Z.back()}, {"front_T_final", T.back()}};
  try {
    const auto mm = read_reference("dam_break_2d/surge_front_martin_moyce1952_n2_2_a2.25in.csv");
    const Misfit m = misfit(T, Z, mm.values[0], mm.values[1],
                            {.to = T.back(), .keep = [&](double, double z) { return z <= 0.95 * L / a; }});
    if (m.points > 0) {
      r["front_rmse_Z_martin_moyce"] = m.rmse;
      r["front_rmse_points"] = m.points;
    }
  } catch (const std::exception& e) {
    r["front_rmse_Z_martin_moyce"] = nullptr;
    r["reference_error"] = e.what();
  }
  return r;
}

}  // namespace

CaseInfo dam_break_case() {
  return {"dam-break", "Martin & Moyce dam break: column 2a x a collapsing in a tank (2D, 3D)",
          declare, build<2>, build<3>, results};
}

}  // namespace sphfsi
