#pragma once
// run.json's parts that a run fills in as it starts, and the counters that a resumed run adds
// up over its parts (wall time, right-hand-side time and calls, list builds, step limits and
// implicit solves).
#include <omp.h>

#include <map>
#include <nlohmann/json.hpp>

#include "integrators/integrator.hpp"
#include "rhs/sph_rhs.hpp"
#include "src/io/checkpoint.hpp"
#include "src/scene/parameters.hpp"

namespace sphfsi {

/// Everything needed to reproduce the run: case, version, every parameter, threads, the
/// integrator's settings, bodies and particle counts, terms, the scene's speeds and steps.
template <int D>
nlohmann::json start_record(const Scene<D>& scene, const Parameters& p, const Integrator& integrator,
                            const IntegratorSettings& settings, const SphRhs<D>& rhs, const nlohmann::json& earlier) {
  nlohmann::json record;
  record["case"] = scene.case_name;
  record["version"] = SPHFSI_VERSION;
  record["parameters"] = p.to_json();
  record["dimension"] = D;
  record["threads"] = omp_get_max_threads();
  record["openmp_runtime"] = SPHFSI_OPENMP_RUNTIME;  // libomp or libgomp: their regions cost differently
  record["integrator"] = {{"name", integrator.name()}, {"order", integrator.order()},
                          {"fixed_step_s", settings.fixed_step}, {"substeps", settings.substeps}, {"rtol", settings.rtol}, {"atol", settings.atol},
                          {"notes", integrator.notes()}};
  nlohmann::json bodies = nlohmann::json::array();
  std::map<int, long> per_body;
  for (auto b : scene.particles.body) ++per_body[b];
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    bodies.push_back({{"index", b}, {"name", scene.bodies[b]}, {"particles", per_body[int(b)]}});
  record["bodies"] = bodies;
  record["particles"] = {{"total", scene.particles.size()}, {"moving", scene.n_moving}};
  nlohmann::json terms = nlohmann::json::array();
  for (Term t : scene.terms) terms.push_back(term_name(t));
  record["terms"] = terms;
  record["smoothing_length_m"] = scene.options.smoothing_length;
  record["sound_speed_mps"] = scene.fluid.sound_speed;
  if (scene.has_solid()) record["solid_wave_speed_mps"] = scene.solid.wave_speed();
  record["unit_cfl_step_s"] = rhs.unit_cfl_step();
  if (scene.has(Term::barrier_force)) {
    record["barrier_dt_s"] = scene.solid_options.barrier_dt;
    record["barrier_step_s"] = scene.solid_options.barrier_dt;  // its name before barrier_dt_s, kept for scripts
  }
  if (!earlier["resumed_at_s"].empty()) record["resumed_at_s"] = earlier["resumed_at_s"];
  record["status"] = "running";
  return record;
}

/// The counters of the run's earlier parts (zero for a fresh run), with the time a resumed run
/// continues from appended to resumed_at_s.
inline nlohmann::json earlier_counters(const Checkpoint* resumed) {
  if (!resumed)
    return {{"wall_time_s", 0.0}, {"rhs_seconds", 0.0}, {"rhs_calls", 0}, {"neighbor_builds", 0}, {"resumed_at_s", nlohmann::json::array()}};
  nlohmann::json earlier = resumed->record.at("counters");
  earlier["resumed_at_s"].push_back(resumed->record.at("time_s"));
  return earlier;
}

/// earlier plus this part's counters, wall_seconds its wall time so far.
template <int D> nlohmann::json run_counters(const nlohmann::json& earlier, double wall_seconds, const SphRhs<D>& rhs) {
  nlohmann::json c = earlier;
  c["wall_time_s"] = earlier["wall_time_s"].get<double>() + wall_seconds;
  c["rhs_seconds"] = earlier["rhs_seconds"].get<double>() + rhs.seconds();
  c["rhs_calls"] = earlier["rhs_calls"].get<long>() + long(rhs.evaluations());
  c["neighbor_builds"] = earlier["neighbor_builds"].get<long>() + long(rhs.neighbor_builds());
  const char* bounds[] = {"sound_speed", "force", "viscous"};
  for (std::size_t k = 0; k < 3; ++k)
    c["step_limited_by"][bounds[k]] = (earlier.contains("step_limited_by") ? earlier["step_limited_by"].value(bounds[k], 0L) : 0L) +
                                      rhs.step_bounds()[k];
  c["implicit_solves"] = earlier.value("implicit_solves", 0L) + rhs.implicit_solves();
  c["implicit_iterations"] = earlier.value("implicit_iterations", 0L) + rhs.implicit_iterations();
  return c;
}

}  // namespace sphfsi
