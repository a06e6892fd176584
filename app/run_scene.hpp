#pragma once
// The run loop of one scene: integrator steps to each output time (OutputSchedule), probes and
// frames written there (pack_frame), checkpoints (CheckpointSchedule), run.json at the start
// (start_record), on failure and at the end, the progress line and the separation watch.
#include <omp.h>

#include <chrono>
#include <iostream>

#include "cases/user_probes.hpp"
#include "integrators/integrator.hpp"
#include "rhs/sph_rhs.hpp"
#include "app/checkpoint_schedule.hpp"
#include "app/frame_packer.hpp"
#include "app/output_schedule.hpp"
#include "app/progress_line.hpp"
#include "app/run_record.hpp"
#include "app/runner.hpp"
#include "app/separation_watch.hpp"
#include "app/time_stepping.hpp"
#include "src/io/checkpoint.hpp"
#include "src/io/hdf5_frames.hpp"
#include "src/io/probes_csv.hpp"
#include "src/io/run_record.hpp"

namespace sphfsi {

namespace detail {
nlohmann::json stats_json(const IntegratorStats& s);
void run_plot_script(const std::string& dir, bool quiet);
}  // namespace detail

template <int D> int run_scene(const RunSetup& setup) {
  using clock = std::chrono::steady_clock;
  const auto wall_start = clock::now();
  const auto wall_seconds = [&] { return std::chrono::duration<double>(clock::now() - wall_start).count(); };
  const Parameters& p = setup.parameters;
  const auto run = read_settings<RunSettings>(p);
  const RunOptions& o = setup.options;
  if (o.threads > 0) omp_set_num_threads(o.threads);
  check_run_size(p);

  Scene<D> scene = [&] {
    if constexpr (D == 2) return setup.info->build_2d(p);
    else return setup.info->build_3d(p);
  }();
  add_user_probes(scene, run.probes);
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

  // The run record, rewritten as the run goes; counters summed over every part of a resumed run.
  const nlohmann::json earlier = earlier_counters(resumed);
  nlohmann::json record = start_record(scene, p, *integrator, settings, rhs, earlier);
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
      pack_frame(frame_data, t, scene, rhs, rho);
      frames.write(frame_data);
    }
  };

  const double t_end = run.t_end;
  OutputSchedule schedule(run.frame_interval, run.probe_interval, t_end);
  CheckpointSchedule checkpoints(run, resumed);
  auto write_checkpoint_now = [&](double t_now) {
    Checkpoint c;
    c.record = {{"case", scene.case_name}, {"parameters", p.to_json()}, {"time_s", t_now},
                {"integrator", integrator->save()}, {"counters", run_counters(earlier, wall_seconds(), rhs)}};
    c.state = y;
    c.integrator_vectors = integrator->save_vectors();
    c.frame_times = frames.times();
    c.probe_times = table.time;
    for (const auto& row : table.rows) c.probe_values.insert(c.probe_values.end(), row.begin(), row.end());
    checkpoints.write(dir, c, t_now);
  };

  ProgressLine progress(o.quiet, scene.case_name, t_end);
  SeparationWatch<D> separation(scene, rhs, progress.enabled());
  std::string status = "completed";
  int exit_code = 0;
  double t = resumed ? checkpoints.last_time() : 0.0;
  InterruptGuard interrupt_guard;
  const StopRequest interrupted = [&] {
    return InterruptGuard::signal() != 0 || separation.check(y.data(), integrator->time());
  };
  try {
    if (resumed) {
      std::copy(resumed->state.begin(), resumed->state.end(), y.begin());
      integrator->restore(rhs, resumed->record.at("integrator").get<IntegratorState>(), resumed->integrator_vectors, y.data());
      schedule.written_up_to(t);
    } else {
      integrator->initialize(rhs, 0.0, y.data());
      write_outputs(0.0, true, true);
      write_checkpoint_now(0.0);  // a run killed at any moment can be resumed
    }
    for (double t_event : schedule.events()) {
      if (t_event <= t * (1.0 + 1e-12)) continue;
      if (!integrator->advance_to(t_event, interrupted)) t = integrator->time();  // stopped between steps
      else {
        t = t_event;
        separation.check(y.data(), integrator->time());
        const bool frame = schedule.frame_due(t), probe = schedule.probe_due(t);
        write_outputs(t, probe, frame);
      }
      if (separation.stop()) {  // the state it broke away in, as the last probe row and frame
        if (table.time.empty() || t != table.time.back()) write_outputs(t, true, true);
        throw DivergenceError(separation.message() + " (on_separation = stop)");
      }
      if (InterruptGuard::signal() != 0) {
        status = "interrupted";
        exit_code = 128 + InterruptGuard::signal();
        write_checkpoint_now(t);
        break;
      }
      if (checkpoints.due(t, t_end)) write_checkpoint_now(t);
      progress.update(t, integrator->stats().steps, wall_seconds(), separation.now());
    }
  } catch (const DivergenceError& e) {
    status = std::string("failed: ") + e.what();
    if (separation.seen() && !separation.stop())  // what went first, when it is not the message itself
      status += "; before it, " + separation.message();
    exit_code = 3;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // a bug or a failed write: still say so in run.json
    status = std::string("failed: error: ") + e.what();
    exit_code = 1;
  }
  progress.end();

  const nlohmann::json totals = run_counters(earlier, wall_seconds(), rhs);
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
  if (scene.has_solid()) record["separation"] = separation.record();  // solid particles broken away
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
