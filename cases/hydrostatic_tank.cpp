// hydrostatic-tank: water at rest in a box settles to hydrostatic pressure (2D and 3D).
#include "cases/common.hpp"
#include "cases/registry.hpp"

namespace sphfsi {
namespace {

struct TankSettings {
  Real tank_width = 0.1, water_depth = 0.1;
  void bind(ParameterBinding& b) {
    using C = Parameters::Check;
    b.real(tank_width, "tank_width", "m", "inner width of the tank (each horizontal direction)", C::positive);
    b.real(water_depth, "water_depth", "m", "depth of the water", C::positive);
  }
};

void declare(Parameters& p) {
  declare_settings<TankSettings>(p);
  p.set_default("dx", "0.004");
  p.set_default("t_end", "0.5");
  p.set_default("frame_interval", "0.05");
  p.set_default("probe_interval", "0.005");
  p.set_default("initial_pressure", "zero");
}

template <int D> Scene<D> build(const Parameters& p) {
  Scene<D> s;
  s.case_name = "hydrostatic-tank";
  s.bodies = {"water", "tank"};
  const auto sph = read_settings<SphSettings>(p);
  const auto fluid = read_settings<FluidSettings>(p);
  const auto tank = read_settings<TankSettings>(p);
  const Real dx = sph.dx, width = tank.tank_width, depth = tank.water_depth;
  setup_fluid(s, sph, fluid, depth);
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Constant(width);
  hi[up_axis<D>] = depth + 3.0 * dx;  // walls reach just above the water: no cost where no water is
  Vec<D> water_lo = Vec<D>::Constant(dx), water_hi = Vec<D>::Constant(width - dx);
  water_hi[up_axis<D>] = depth;
  // The water's depth H: its volume over the floor area, which reaches half a spacing in from
  // each wall line (the wall layer stands for the half spacing in front of it).
  const Real floor_area = std::pow(width - dx, D - 1);
  add_water_in_tank<D>(s, sph, fluid, water_lo, water_hi, lo, hi, 3.0 * depth);

  // Bottom pressure, measured two ways over the middle half of the tank (each horizontal axis):
  // - bottom_pressure_Pa: a least-squares line p(height) through the fluid particles there,
  //   evaluated at the floor, half a spacing in front of the wall layer (the wall layer stands
  //   for that half spacing); its slope is the pressure gradient, ideally -rho0 g;
  // - wall_pressure_Pa: the mean pressure of the floor's wall-layer particles there (the
  //   dummy-wall pressure, which carries the walls' own discretisation error).
  auto in_middle = [width](const Vec<D>& x) {
    for (int d = 0; d < D; ++d)
      if (d != up_axis<D> && (x[d] <= 0.25 * width || x[d] >= 0.75 * width)) return false;
    return true;
  };
  std::vector<Index> floor;
  for (Index i = 0; i < s.particles.size(); ++i) {
    const Vec<D>& x = s.particles.position[i];
    if (i >= s.n_moving && std::abs(x[up_axis<D>]) < 1e-9 * dx && in_middle(x)) floor.push_back(i);
  }
  auto fit = [in_middle](const ProbeContext<D>& c) {
    double n = 0, sz = 0, sp = 0, szz = 0, szp = 0;
    for (Index i = 0; i < c.scene.n_moving; ++i) {
      if (!in_middle(c.position[i])) continue;
      const double z = c.position[i][up_axis<D>], p = c.pressure[i];
      n += 1, sz += z, sp += p, szz += z * z, szp += z * p;
    }
    const double slope = (n * szp - sz * sp) / (n * szz - sz * sz);
    return std::pair<double, double>{slope, (sp - slope * sz) / n};
  };
  s.probes.push_back({"bottom_pressure_Pa", [fit, dx](const ProbeContext<D>& c) {
                        const auto [slope, intercept] = fit(c);
                        return intercept + slope * 0.5 * dx;
                      }});
  s.probes.push_back({"pressure_gradient_Pa_per_m", [fit](const ProbeContext<D>& c) { return fit(c).first; }});
  s.probes.push_back({"wall_pressure_Pa", [floor](const ProbeContext<D>& c) {
                        Real sum = 0.0;
                        for (Index i : floor) sum += c.pressure[i];
                        return floor.empty() ? 0.0 : sum / Real(floor.size());
                      }});
  s.probes.push_back({"fluid_volume_m" + std::to_string(D), [](const ProbeContext<D>& c) { return fluid_volume(c); }});
  // rho0 g H = the water's weight over the floor area (force balance, compression or not).
  s.probes.push_back({"hydrostatic_pressure_Pa", [floor_area](const ProbeContext<D>& c) {
                        Real mass = 0.0;
                        for (Index i = 0; i < c.scene.n_moving; ++i) mass += c.scene.particles.mass[i];
                        return mass * -c.scene.gravity[up_axis<D>] / floor_area;
                      }});
  return s;
}

/// Means over the last fifth of the run (the remaining acoustic oscillation averages out).
nlohmann::json results(const ProbeTable& probes, const Parameters& p) {
  auto late_mean = [&](const std::string& name) {
    const auto v = probes.column(name);
    const std::size_t n = v.size(), from = n - std::max<std::size_t>(1, n / 5);
    double sum = 0.0;
    for (std::size_t k = from; k < n; ++k) sum += v[k];
    return sum / double(n - from);
  };
  const double ref = probes.column("hydrostatic_pressure_Pa").back();
  const double bottom = late_mean("bottom_pressure_Pa"), wall = late_mean("wall_pressure_Pa");
  const double gradient = late_mean("pressure_gradient_Pa_per_m");
  const double rho_g = read_settings<FluidSettings>(p).rho0 * read_settings<SphSettings>(p).gravity;
  return {{"bottom_pressure_Pa", bottom},
          {"hydrostatic_pressure_Pa", ref},
          {"bottom_pressure_relative_error", (bottom - ref) / ref},
          {"pressure_gradient_relative_error", (-gradient - rho_g) / rho_g},
          {"wall_pressure_Pa", wall},
          {"wall_pressure_relative_error", (wall - ref) / ref}};
}

}  // namespace

CaseInfo hydrostatic_tank_case() {
  return {"hydrostatic-tank", "water at rest in a box settles to hydrostatic pressure (2D, 3D)",
          declare, build<2>, build<3>, results};
}

}  // namespace sphfsi
