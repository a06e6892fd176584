// gate-flow (METHOD §6.1): water held by a rigid gate flows out through the 0.03 m gap under it.
#include <algorithm>
#include <cmath>

#include "cases/common.hpp"
#include "cases/registry.hpp"

namespace sphfsi {
namespace {

void declare(Parameters& p) {
  using C = Parameters::Check;
  p.real("water_length", 0.1, "m", "water column from the left wall to the gate's upstream face", C::positive);
  p.real("water_depth", 0.14, "m", "initial water depth", C::positive);
  p.real("gate_thickness", 0.005, "m", "thickness of the rigid gate", C::positive);
  p.real("gate_gap", 0.03, "m", "height of the gate's lower edge above the floor", C::positive);
  p.real("gate_top", 0.2, "m", "height of the gate's upper edge", C::positive);
  p.real("floor_length", 0.7, "m", "length of the floor (a wall closes it at its end)", C::positive);
  p.real("wall_height", 0.2, "m", "height of the end walls", C::positive);
  p.real("level_probe_x", 0.05, "m", "where the water level is probed", C::positive);
  p.set_default("dt", "2e-5");
  p.set_default("t_end", "0.2");
  p.set_default("frame_interval", "0.01");
  p.set_default("probe_interval", "0.001");
}

Scene<2> build(const Parameters& p) {
  Scene<2> s;
  s.case_name = "gate-flow";
  s.bodies = {"water", "tank", "gate"};
  const Real dx = p.get_real("dx"), x_gate = p.get_real("water_length"), depth = p.get_real("water_depth");
  const Real thickness = p.get_real("gate_thickness"), gap = p.get_real("gate_gap"), top = p.get_real("gate_top");
  const Real floor_length = p.get_real("floor_length"), wall = p.get_real("wall_height");
  if (top <= depth) throw InputError("gate_top must be above water_depth (the gate reaches above the water)");
  if (gap >= depth) throw InputError("gate_gap must be below water_depth");
  if (x_gate + thickness >= floor_length) throw InputError("the floor must continue past the gate");
  setup_fluid(s, p, depth);
  const Real m = s.fluid.rest_density * dx * dx;
  const Real surface = std::floor(depth / dx + 1e-6) * dx + 0.5 * dx;
  s.n_moving = add_block<2>(s.particles, {dx, dx}, {x_gate - dx, depth}, dx, m,
                            [&](const Vec<2>& x) { return initial_density(s, p, x, surface); }, Kind::fluid, 0);
  s.solid_begin = s.clamp_begin = s.n_moving;  // no solid
  add_box_walls<2>(s.particles, {0.0, 0.0}, {floor_length, std::max(wall, top)}, dx, wall_layers(p), m,
                   s.fluid.rest_density, 1);
  // The rigid gate: dummy particles, each evolving its own density (it is thin, every particle
  // is near water on one side or the other).
  const Index gate = add_block<2>(s.particles, {x_gate, gap}, {x_gate + thickness, top}, dx, m,
                                  [&](const Vec<2>&) { return s.fluid.rest_density; }, Kind::wall, 2);
  if (gate == 0) throw InputError("the gate is thinner than one particle spacing");
  const Real margin = (wall_layers(p) + 1) * dx;
  s.domain_min = Vec<2>(-margin, -margin);
  s.domain_max = Vec<2>(floor_length + margin, std::max(wall, top) + 2.0 * depth);

  const Real x_level = p.get_real("level_probe_x"), x_gap = x_gate + 0.5 * thickness;
  s.probes.push_back({"water_level_m", water_level_probe<2>(x_level, dx)});
  s.probes.push_back({"discharge_m2ps", discharge_probe<2>(x_gap, dx)});
  s.probes.push_back({"surge_front_m", [](const ProbeContext<2>& c) { return max_fluid_coordinate(c, 0); }});
  s.probes.push_back({"water_volume_m2", [](const ProbeContext<2>& c) { return fluid_volume(c); }});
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
/// probe checked against the volume that left the reservoir (trapezoidal integral of q).
nlohmann::json results(const ProbeTable& probes, const Parameters& p) {
  const auto q = probes.column("discharge_m2ps"), h = probes.column("water_level_m");
  const auto volume = probes.column("water_volume_m2"), front = probes.column("surge_front_m");
  const Real a = p.get_real("gate_gap"), g = p.get_real("gravity");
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
  return r;
}

}  // namespace

CaseInfo gate_flow_case() {
  return {"gate-flow", "flow under a rigid gate from a 0.1 x 0.14 m water column (METHOD 6.1, 2D)",
          declare, build, nullptr, results};
}

}  // namespace sphfsi
