// gate-flow (METHOD §6.1): water held by a rigid gate flows out through the 0.03 m gap under it.
#include <algorithm>
#include <cmath>

#include "cases/common.hpp"
#include "cases/registry.hpp"
#include "src/io/reference_data.hpp"

namespace sphfsi {
namespace {

// The VOF reference (analysis/gate_flow_vof.py, interFoam on its finest mesh) of this set-up, and
// its gauges: the water's depth averaged over x with a hat window of half-width 8 mm.
constexpr const char* vof_series = "gate_flow_vof/vof_cell0.625mm_series.csv";
constexpr Real gauge_half_width = 0.008;
struct Gauge {
  Real x;
  const char* name;
};
constexpr Gauge gauges[] = {{0.05, "gauge_x0.05"}, {0.09, "gauge_x0.09"}};

/// sum V_i (1 - |x_i - x| / b)+ / b over the fluid: the depth at x, seen through the hat window.
Real gauge_depth(const ProbeContext<2>& c, Real x) {
  Real v = 0.0;
  for (Index i = 0; i < c.scene.n_moving; ++i)
    if (c.scene.particles.kind[i] == Kind::fluid)
      v += c.scene.particles.mass[i] / c.density[i] *
           std::max(0.0, 1.0 - std::abs(c.position[i][0] - x) / gauge_half_width);
  return v / gauge_half_width;
}

struct GateFlowSettings {
  Real water_length = 0.1, water_depth = 0.14, gate_thickness = 0.005, gate_gap = 0.03, gate_top = 0.2;
  Real floor_length = 0.7, wall_height = 0.2, level_probe_x = 0.05;
  void bind(ParameterBinding& b) {
    using C = Parameters::Check;
    b.real(water_length, "water_length", "m", "water column from the left wall to the gate's upstream face", C::positive);
    b.real(water_depth, "water_depth", "m", "initial water depth", C::positive);
    b.real(gate_thickness, "gate_thickness", "m", "thickness of the rigid gate", C::positive);
    b.real(gate_gap, "gate_gap", "m", "height of the gate's lower edge above the floor", C::positive);
    b.real(gate_top, "gate_top", "m", "height of the gate's upper edge", C::positive);
    b.real(floor_length, "floor_length", "m", "length of the floor (a wall closes it at its end)", C::positive);
    b.real(wall_height, "wall_height", "m", "height of the end walls", C::positive);
    b.real(level_probe_x, "level_probe_x", "m", "where the water level is probed", C::positive);
  }
};

/// Whether the set-up is the one the VOF reference solved: METHOD 6.1's, the case's defaults.
bool vof_setup(const GateFlowSettings& g, Real gravity) {
  const GateFlowSettings vof;
  const auto same = [](Real a, Real b) { return std::abs(a - b) <= 1e-12; };
  return same(g.water_length, vof.water_length) && same(g.water_depth, vof.water_depth) &&
         same(g.gate_thickness, vof.gate_thickness) && same(g.gate_gap, vof.gate_gap) && same(g.gate_top, vof.gate_top) &&
         same(g.floor_length, vof.floor_length) && same(gravity, 9.81);
}

void declare(Parameters& p) {
  declare_settings<GateFlowSettings>(p);
  p.set_default("dt", "2e-5");
  p.set_default("t_end", "0.2");
  p.set_default("frame_interval", "0.01");
  p.set_default("probe_interval", "0.001");
}

Scene<2> build(const Parameters& p) {
  Scene<2> s;
  s.case_name = "gate-flow";
  s.bodies = {"water", "tank", "gate"};
  const auto sph = read_settings<SphSettings>(p);
  const auto fluid = read_settings<FluidSettings>(p);
  const auto gf = read_settings<GateFlowSettings>(p);
  const Real dx = sph.dx, x_gate = gf.water_length, depth = gf.water_depth;
  const Real thickness = gf.gate_thickness, gap = gf.gate_gap, top = gf.gate_top;
  const Real floor_length = gf.floor_length, wall = gf.wall_height;
  if (top <= depth) throw InputError("gate_top must be above water_depth (the gate reaches above the water)");
  if (gap >= depth) throw InputError("gate_gap must be below water_depth");
  if (x_gate + thickness >= floor_length) throw InputError("the floor must continue past the gate");
  setup_fluid(s, sph, fluid, depth);
  const Real m = add_water_in_tank<2>(s, sph, fluid, {dx, dx}, {x_gate - dx, depth}, {0.0, 0.0}, {floor_length, std::max(wall, top)},
                                     std::max(wall, top) + 2.0 * depth);
  // The rigid gate: dummy particles, each evolving its own density (it is thin, every particle
  // is near water on one side or the other).
  const Index gate = add_block<2>(s.particles, {x_gate, gap}, {x_gate + thickness, top}, dx, m,
                                  [&](const Vec<2>&) { return s.fluid.rest_density; }, Kind::wall, 2);
  if (gate == 0) throw InputError("the gate is thinner than one particle spacing");

  const Real x_level = gf.level_probe_x, x_gap = x_gate + 0.5 * thickness;
  s.probes.push_back({"water_level_m", water_level_probe<2>(x_level, dx)});
  s.probes.push_back({"discharge_m2ps", discharge_probe<2>(x_gap, dx)});
  s.probes.push_back({"surge_front_m", [](const ProbeContext<2>& c) { return max_fluid_coordinate(c, 0); }});
  s.probes.push_back({"water_volume_m2", [](const ProbeContext<2>& c) { return fluid_volume(c); }});
  for (const auto& g : gauges)
    s.probes.push_back({std::string(g.name) + "_depth_m", [x = g.x](const ProbeContext<2>& c) { return gauge_depth(c, x); }});
  s.probes.push_back({"upstream_volume_m2", [x_gate](const ProbeContext<2>& c) {
                        Real v = 0.0;
                        for (Index i = 0; i < c.scene.n_moving; ++i)
                          if (c.position[i][0] < x_gate) v += c.scene.particles.mass[i] / c.density[i];
                        return v;
                      }});
  add_stability_probes(s);
  return s;
}

/// Volume conservation; the discharge against the sluice-gate formula q = Cd a sqrt(2 g h), h the
/// upstream water level (Cd: the mean over t >= 0.05 s, after the start-up); and the discharge
/// probe checked against the volume that left the reservoir (trapezoidal integral of q). Against
/// the VOF reference, over its samples from 0.05 s to the run's end: the RMS difference of the
/// surge front (the foremost particle plus half a spacing) and of the two gauges, and the
/// front's difference at the end (negative: sphfsi's front behind).
nlohmann::json results(const ProbeTable& probes, const Parameters& p) {
  const auto q = probes.column("discharge_m2ps"), h = probes.column("water_level_m");
  const auto volume = probes.column("water_volume_m2"), front = probes.column("surge_front_m");
  const auto gf = read_settings<GateFlowSettings>(p);
  const auto sph = read_settings<SphSettings>(p);
  const Real a = gf.gate_gap, g = sph.gravity;
  double q_sum = 0.0, cd_sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (probes.time[k] < 0.05 || h[k] <= 0.0) continue;
    q_sum += q[k];
    cd_sum += q[k] / (a * std::sqrt(2.0 * g * h[k]));
    ++n;
  }
  const auto upstream = probes.column("upstream_volume_m2");
  double outflow = 0.0;
  for (std::size_t k = 1; k < q.size(); ++k) outflow += 0.5 * (q[k] + q[k - 1]) * (probes.time[k] - probes.time[k - 1]);
  nlohmann::json r = {{"volume_change_relative", volume.back() / volume.front() - 1.0},
                      {"discharged_volume_m2", outflow},
                      {"reservoir_volume_loss_m2", upstream.front() - upstream.back()},
                      {"surge_front_final_m", front.back()},
                      {"water_level_final_m", h.back()}};
  if (n > 0) {
    r["discharge_mean_m2ps"] = q_sum / n;
    r["discharge_coefficient"] = cd_sum / n;
  }
  if (!vof_setup(gf, g)) {
    r["vof_reference"] = "not this set-up";
    return r;
  }
  try {
    const auto vof = read_reference(vof_series);  // t_s, gauge_x0.05_depth_m, gauge_x0.09_depth_m, surge_front_m, ...
    r["vof_reference"] = vof_series;
    const auto compare = [&](const std::string& key, std::vector<double> sph, std::size_t column, Real offset) {
      for (auto& v : sph) v += offset;
      const Misfit m = misfit(probes.time, sph, vof.values[0], vof.values[column],
                              {.from = 0.05 - 1e-9, .to = probes.time.back() + 1e-9});
      if (m.points == 0) return;
      r["vof_" + key + "_rmse_m"] = m.rmse;
      r["vof_" + key + "_difference_end_m"] = m.last;
    };
    compare("surge_front", front, 3, 0.5 * sph.dx);
    for (std::size_t g = 0; g < 2; ++g)
      compare(gauges[g].name, probes.column(std::string(gauges[g].name) + "_depth_m"), 1 + g, 0.0);
  } catch (const std::exception& e) {
    r["vof_reference"] = nullptr;
    r["reference_error"] = e.what();
  }
  return r;
}

}  // namespace

CaseInfo gate_flow_case() {
  return {"gate-flow", "flow under a rigid gate from a 0.1 x 0.14 m water column (METHOD 6.1, 2D)",
          declare, build, nullptr, results};
}

}  // namespace sphfsi
