#pragma once
// The run loop of one scene: integrator steps to each output time, probes and frames written
// there, run.json at the start, on failure and at the end.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>

#include "cases/user_probes.hpp"
#include "integrators/integrator.hpp"
#include "rhs/sph_rhs.hpp"
#include "src/app/runner.hpp"
#include "src/app/time_stepping.hpp"
#include "src/core/parallel.hpp"
#include "src/io/checkpoint.hpp"
#include "src/io/hdf5_frames.hpp"
#include "src/io/probes_csv.hpp"
#include "src/io/run_record.hpp"

namespace sphfsi {

namespace detail {
/// Output times k * interval in (0, t_end], and t_end itself.
inline std::vector<double> output_times(double interval, double t_end) {
  std::vector<double> t;
  for (long k = 1;; ++k) {
    const double tk = double(k) * interval;
    if (tk > t_end * (1.0 + 1e-12)) break;
    t.push_back(std::min(tk, t_end));
  }
  if (t.empty() || t.back() < t_end * (1.0 - 1e-12)) t.push_back(t_end);
  return t;
}
inline bool due(const std::vector<double>& times, std::size_t& next, double t) {
  if (next < times.size() && std::abs(times[next] - t) <= 1e-12 * std::max(1.0, t)) {
    ++next;
    return true;
  }
  return false;
}
nlohmann::json stats_json(const IntegratorStats& s);
void run_plot_script(const std::string& dir, bool quiet);

}  // namespace detail

template <int D> int run_scene(const RunSetup& setup) {
  using clock = std::chrono::steady_clock;
  const auto wall_start = clock::now();
  const Parameters& p = setup.parameters;
  const RunOptions& o = setup.options;
  if (o.threads > 0) omp_set_num_threads(o.threads);
  check_run_size(p);

  Scene<D> scene = [&] {
    if constexpr (D == 2) return setup.info->build_2d(p);
    else return setup.info->build_3d(p);
  }();
  add_user_probes(scene, p.get_text("probes"));
  check_inside_domain(scene);
  // The step policy may set the scene's dt_b (barrier_dt = stable); the scene is fixed after it.
  const IntegratorSettings settings = resolve_time_stepping(p, scene);
  auto integrator = make_integrator(settings);

  SphRhs<D> rhs(scene);
  std::vector<Real> y(rhs.size());
  rhs.initial_state(y.data());
  const std::string dir = o.out_dir;
  const Checkpoint* resumed = setup.checkpoint ? &*setup.checkpoint : nullptr;
  if (resumed && resumed->state.size() != y.size())
    throw InputError("the checkpoint holds " + std::to_string(resumed->state.size()) + " state values, this scene " +
                     std::to_string(y.size()) + ": not the same run");

  // The run record: everything needed to reproduce the run, rewritten as the run goes.
  nlohmann::json record;
  record["case"] = scene.case_name;
  record["version"] = SPHFSI_VERSION;
  record["parameters"] = p.to_json();
  record["dimension"] = D;
  record["threads"] = omp_get_max_threads();
  record["openmp_runtime"] = SPHFSI_OPENMP_RUNTIME;  // libomp or libgomp: their regions cost differently
  record["integrator"] = {{"name", integrator->name()}, {"order", integrator->order()},
                          {"fixed_step_s", settings.fixed_step}, {"substeps", settings.substeps}, {"rtol", settings.rtol}, {"atol", settings.atol},
                          {"notes", integrator->notes()}};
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
  if (scene.has(Term::barrier_force)) record["barrier_step_s"] = scene.solid_options.barrier_step;
  // Totals over every part of a resumed run.
  nlohmann::json earlier = resumed ? resumed->record.at("counters") : nlohmann::json{{"wall_time_s", 0.0}, {"rhs_seconds", 0.0}, {"rhs_calls", 0}, {"neighbor_builds", 0}, {"resumed_at_s", nlohmann::json::array()}};
  if (resumed) earlier["resumed_at_s"].push_back(resumed->record.at("time_s"));
  if (resumed) record["resumed_at_s"] = earlier["resumed_at_s"];
  record["status"] = "running";
  write_json_atomic(dir + "/run.json", record);

  std::vector<std::string> names;
  for (const auto& pr : scene.probes) names.push_back(pr.name);
  ProbeTable table;
  table.names = names;
  ProbeWriter probes;
  FrameWriter frames;
  if (resumed) {
    probes.resume(dir + "/probes.csv", names, resumed->probe_times.size());
    table.time = resumed->probe_times;
    for (std::size_t k = 0; k < table.time.size(); ++k)
      table.rows.emplace_back(resumed->probe_values.begin() + long(k * names.size()),
                              resumed->probe_values.begin() + long((k + 1) * names.size()));
    frames.resume(dir, resumed->frame_times, std::size_t(scene.particles.size()));
  } else {
    probes.open(dir + "/probes.csv", names);
    frames.open(dir);
  }

  // Kept from frame to frame: refilled in place, its pages not faulted in again for every frame.
  FrameData frame_data;
  auto write_outputs = [&](double t, bool probe, bool frame) {
    rhs.unpack(y.data());
    const Real* rho = y.data() + rhs.layout().density_offset();
    if (probe) {
      ProbeContext<D> ctx{scene, t, rhs.positions(), rhs.velocities(), rho, rhs.pressures(), rhs.deviatoric_stresses()};
      std::vector<double> row;
      for (const auto& pr : scene.probes) row.push_back(pr.evaluate(ctx));
      probes.write(t, row);
      table.time.push_back(t);
      table.rows.push_back(row);
    }
    if (frame) {
      FrameData& f = frame_data;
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
      frames.write(f);
    }
  };

  const double t_end = p.get_real("t_end");
  const auto frame_times = detail::output_times(p.get_real("frame_interval"), t_end);
  const auto probe_times = detail::output_times(p.get_real("probe_interval"), t_end);
  std::vector<double> events(frame_times);
  events.insert(events.end(), probe_times.begin(), probe_times.end());
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end(),
                           [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, a); }),
               events.end());

  // Checkpoints at output times (so they never change the steps taken), every
  // checkpoint_interval of simulated time or checkpoint_minutes of wall time, at the end and
  // when interrupted.
  const double checkpoint_interval = p.get_real_or_auto("checkpoint_interval").value_or(10.0 * p.get_real("frame_interval"));
  const double checkpoint_seconds = 60.0 * p.get_real("checkpoint_minutes");
  const int checkpoint_keep = int(p.get_integer("checkpoint_keep"));
  long checkpoint_sequence = resumed ? resumed->sequence : 0;
  double last_checkpoint_t = resumed ? resumed->record.at("time_s").get<double>() : 0.0;
  auto last_checkpoint_wall = clock::now();
  auto counters = [&] {
    nlohmann::json c = earlier;
    c["wall_time_s"] = earlier["wall_time_s"].get<double>() + std::chrono::duration<double>(clock::now() - wall_start).count();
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
  };
  auto write_checkpoint_now = [&](double t_now) {
    Checkpoint c;
    c.sequence = ++checkpoint_sequence;
    c.record = {{"case", scene.case_name}, {"parameters", p.to_json()}, {"time_s", t_now},
                {"integrator", integrator->save()}, {"counters", counters()}};
    c.state = y;
    c.integrator_vectors = integrator->save_vectors();
    c.frame_times = frames.times();
    c.probe_times = table.time;
    for (const auto& row : table.rows) c.probe_values.insert(c.probe_values.end(), row.begin(), row.end());
    write_checkpoint(dir, c, checkpoint_keep);
    last_checkpoint_t = t_now;
    last_checkpoint_wall = clock::now();
  };
  auto checkpoint_due = [&](double t_now) {
    const double wall = std::chrono::duration<double>(clock::now() - last_checkpoint_wall).count();
    return (checkpoint_interval > 0.0 && t_now >= last_checkpoint_t + checkpoint_interval * (1.0 - 1e-9)) ||
           (checkpoint_seconds > 0.0 && wall >= checkpoint_seconds) || t_now >= t_end * (1.0 - 1e-12);
  };

  const bool progress = !o.quiet && isatty(STDERR_FILENO);
  std::string status = "completed";
  int exit_code = 0;
  double t = resumed ? last_checkpoint_t : 0.0;
  // A solid particle breaking away from its body, looked for after every step: the first one
  // seen is reported (stderr and run.json), the progress line shows how many there are, and
  // with on_separation = stop the run ends there.
  const SolidOptions& so = scene.solid_options;
  Index separated_now = 0, separated_max = 0;
  nlohmann::json first_separation;
  bool stop_on_separation = false;
  auto watch_separation = [&] {
    if (!scene.has_solid()) return false;
    const auto s = rhs.separated_solid(y.data(), so.separation_distance);
    separated_now = s.count;
    separated_max = std::max(separated_max, s.count);
    if (s.count > 0 && first_separation.is_null()) {
      const double t_now = integrator->time();
      first_separation = {{"time_s", t_now}, {"particle", s.particle}, {"nearest_over_spacing", s.nearest},
                          {"body", scene.bodies[std::size_t(scene.particles.body[s.particle])]}};
      std::ostringstream msg;
      msg << "solid particle " << s.particle << " broke away from its body at t = " << t_now
          << " s (its nearest particle of the " << first_separation["body"].get<std::string>() << " " << s.nearest
          << " spacings away, over separation_distance = " << so.separation_distance << ")";
      first_separation["message"] = msg.str();
      if (!so.stop_on_separation) {  // else the run's last line says it
        if (progress) std::fprintf(stderr, "\n");
        std::cerr << "sphfsi: warning: " << msg.str() << "; the run goes on (on_separation = stop ends it there)\n";
      }
    }
    stop_on_separation = so.stop_on_separation && s.count > 0;
    return stop_on_separation;
  };
  InterruptGuard interrupt_guard;
  const StopRequest interrupted = [&] { return InterruptGuard::signal() != 0 || watch_separation(); };
  auto last_progress = clock::now();
  try {
    std::size_t next_frame = 0, next_probe = 0;
    if (resumed) {
      std::copy(resumed->state.begin(), resumed->state.end(), y.begin());
      integrator->restore(rhs, resumed->record.at("integrator").get<IntegratorState>(), resumed->integrator_vectors, y.data());
      const double done = t * (1.0 + 1e-12) + 1e-300;  // output times up to the checkpoint are written
      while (next_frame < frame_times.size() && frame_times[next_frame] <= done) ++next_frame;
      while (next_probe < probe_times.size() && probe_times[next_probe] <= done) ++next_probe;
    } else {
      integrator->initialize(rhs, 0.0, y.data());
      write_outputs(0.0, true, true);
      write_checkpoint_now(0.0);  // a run killed at any moment can be resumed
    }
    for (double t_event : events) {
      if (t_event <= t * (1.0 + 1e-12)) continue;
      if (!integrator->advance_to(t_event, interrupted)) t = integrator->time();  // stopped between steps
      else {
        t = t_event;
        watch_separation();
        const bool frame = detail::due(frame_times, next_frame, t), probe = detail::due(probe_times, next_probe, t);
        write_outputs(t, probe, frame);
      }
      if (stop_on_separation) {  // the state it broke away in, as the last probe row and frame
        if (table.time.empty() || t != table.time.back()) write_outputs(t, true, true);
        throw DivergenceError(first_separation["message"].get<std::string>() + " (on_separation = stop)");
      }
      if (InterruptGuard::signal() != 0) {
        status = "interrupted";
        exit_code = 128 + InterruptGuard::signal();
        write_checkpoint_now(t);
        break;
      }
      if (checkpoint_due(t)) write_checkpoint_now(t);
      if (progress && std::chrono::duration<double>(clock::now() - last_progress).count() > 0.5) {
        last_progress = clock::now();
        const double wall = std::chrono::duration<double>(clock::now() - wall_start).count();
        const long steps = integrator->stats().steps;
        std::fprintf(stderr, "\r%s: t = %.4f / %.4f s  step %ld  %.0f steps/s  ETA %.0f s%s   ",
                     scene.case_name.c_str(), t, t_end, steps, steps / wall, wall * (t_end - t) / t,
                     separated_now > 0 ? ("  " + std::to_string(separated_now) + " solid particles broken away").c_str() : "");
      }
    }
  } catch (const DivergenceError& e) {
    status = std::string("failed: ") + e.what();
    if (!first_separation.is_null() && !stop_on_separation)  // what went first, when it is not the message itself
      status += "; before it, " + first_separation["message"].get<std::string>();
    exit_code = 3;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // a bug or a failed write: still say so in run.json
    status = std::string("failed: error: ") + e.what();
    exit_code = 1;
  }
  if (progress) std::fprintf(stderr, "\n");

  const nlohmann::json totals = counters();
  const double wall = totals["wall_time_s"].get<double>();
  const IntegratorStats stats = integrator->stats();
  record["status"] = status;
  record["simulated_time_s"] = t;
  record["steps"] = stats.steps;
  record["frames"] = frames.frames_written();
  record["wall_time_s"] = wall;
  record["integrator"]["statistics"] = detail::stats_json(stats);
  record["integrator"]["statistics"]["rhs_seconds"] = totals["rhs_seconds"];
  record["integrator"]["statistics"]["integrator_seconds"] = std::max(0.0, wall - totals["rhs_seconds"].get<double>());
  record["integrator"]["statistics"]["rhs_calls_total"] = totals["rhs_calls"];
  record["neighbor_list"] = {{"builds", totals["neighbor_builds"]}, {"pairs", rhs.neighbor_pairs()}};
  // Which of METHOD §5a's limits set the steps a CFL-limited or adaptive run asked for.
  record["integrator"]["statistics"]["step_limited_by"] = totals["step_limited_by"];
  if (rhs.has_implicit_part())  // the pc's backward-Euler solves of the barrier and their active-set iterations
    record["implicit_barrier"] = {{"solves", totals["implicit_solves"]}, {"iterations", totals["implicit_iterations"]}};
  if (scene.has_solid())  // solid particles broken away from their body (separation_distance)
    record["separation"] = {{"first", first_separation}, {"count_max", separated_max}, {"count_at_end", separated_now}};
  record["checkpoints"] = checkpoint_files(dir).size();
  record["particle_steps_per_second"] = wall > 0 ? double(scene.n_moving) * double(stats.steps) / wall : 0.0;
  if (!table.rows.empty()) {
    try {
      record["results"] = setup.info->results(table, p);
    } catch (const std::exception& e) {
      record["results"] = {{"error", e.what()}};
    }
  }
  write_json_atomic(dir + "/run.json", record);
  if (status == "interrupted") {
    std::cerr << "sphfsi: interrupted at t = " << t << " s; the run so far is in " << dir
              << " (continue it with: sphfsi run --resume " << dir << ")\n";
    return exit_code;
  }
  if (exit_code != 0) {
    std::cerr << "sphfsi: " << (exit_code == 3 ? "run diverged: " : "") << status.substr(8) << "\n";
    return exit_code;
  }
  if (o.plot) detail::run_plot_script(dir, o.quiet);
  if (!o.quiet) std::cerr << "sphfsi: " << scene.case_name << " completed in " << wall << " s, results in " << dir << "\n";
  return 0;
}

}  // namespace sphfsi

namespace sphfsi {
// Instantiated in runner_2d.cpp and runner_3d.cpp.
extern template int run_scene<2>(const RunSetup&);
extern template int run_scene<3>(const RunSetup&);
}  // namespace sphfsi
