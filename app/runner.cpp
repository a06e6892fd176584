#include "app/runner.hpp"

#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "app/run_scene.hpp"
#include "src/io/case_file.hpp"

namespace sphfsi {
namespace fs = std::filesystem;

namespace {

void check_writable(const std::string& dir) {
  const fs::path probe = fs::path(dir) / ".write-test";
  std::error_code ec;
  if (!std::ofstream(probe)) throw InputError("output folder " + dir + " is not writable");
  fs::remove(probe, ec);
}

/// Refuses a folder that holds another run unless --overwrite; then clears our files in it.
void prepare_output(const std::string& dir, bool overwrite) {
  const char* ours[] = {"run.json", "probes.csv", "frames.h5", "frames.xdmf", "frames", "checkpoints"};
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError("output path " + dir + " is not a folder");
  bool holds_run = false;
  for (const char* f : ours) holds_run = holds_run || fs::exists(fs::path(dir) / f);
  if (holds_run && !overwrite)
    throw InputError("output folder " + dir + " holds another run (use --overwrite to replace it)");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("cannot create output folder " + dir + ": " + ec.message());
  for (const char* f : ours) fs::remove_all(fs::path(dir) / f, ec);
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".png") fs::remove(entry.path(), ec);
  check_writable(dir);  // fail now, not after the run
}

int dispatch(const RunSetup& setup) {
  const long dim = read_settings<RunSettings>(setup.parameters).dim;
  if (dim == 2) return run_scene<2>(setup);
  if (dim == 3) {
    if (!setup.info->build_3d) throw InputError("case '" + setup.info->name + "' runs in 2D only (dim = 2)");
    return run_scene<3>(setup);
  }
  throw InputError("dim = " + std::to_string(dim) + ": must be 2 or 3");
}

/// `sphfsi run --resume DIR`: the run's own parameters from its newest good checkpoint, with
/// only the keys that may change overridden.
int resume_command(const RunOptions& o) {
  const std::string& dir = o.resume_dir;
  if (!o.out_dir.empty() || !o.case_or_file.empty())
    throw InputError("--resume DIR continues the run in DIR: give no case and no --out");
  if (!fs::is_directory(dir)) throw InputError("--resume " + dir + ": no such folder");
  std::vector<std::string> warnings;
  RunSetup setup{nullptr, {}, o, read_latest_checkpoint(dir, warnings)};
  for (const auto& w : warnings) std::cerr << "sphfsi: warning: " << w << "\n";
  if (!setup.checkpoint) throw InputError("--resume " + dir + ": no usable checkpoint in " + dir + "/checkpoints");
  const nlohmann::json& saved = setup.checkpoint->record;
  setup.info = &find_case(saved.at("case").get<std::string>());
  setup.parameters = case_parameters(*setup.info);
  setup.parameters.set_from_json(saved.at("parameters"), "checkpoint");

  // What ends the run or what it keeps, never the steps it takes.
  static const std::set<std::string> may_change = {"t_end", "checkpoint_interval", "checkpoint_minutes", "checkpoint_keep",
                                                   "on_separation", "separation_distance"};
  auto sets = o.sets;
  if (!o.integrator.empty()) sets.emplace_back("integrator", o.integrator);
  for (const auto& [k, v] : sets) {
    Parameters changed = setup.parameters;
    changed.set(k, v, "--set");
    const nlohmann::json before = setup.parameters.to_json()[k];
    if (changed.to_json()[k] != before && !may_change.count(k))
      throw InputError("--resume: " + k + " = " + v + " differs from the run being resumed (" + before.dump() +
                       "); only t_end, checkpoint_interval, checkpoint_minutes, checkpoint_keep, on_separation and "
                       "separation_distance may change");
    setup.parameters = changed;
  }
  const double t_saved = saved.at("time_s").get<double>(), t_end = read_settings<RunSettings>(setup.parameters).t_end;
  if (t_end < t_saved * (1.0 - 1e-12))
    throw InputError("--resume: t_end = " + std::to_string(t_end) + " s is before the checkpoint at " + std::to_string(t_saved) + " s");
  std::string status;
  try {
    status = nlohmann::json::parse(std::ifstream(fs::path(dir) / "run.json")).value("status", "");
  } catch (const std::exception&) {
  }
  if (t_saved >= t_end * (1.0 - 1e-12) && status == "completed") {
    std::cerr << "sphfsi: " << dir << ": the run completed at t = " << t_saved << " s; nothing to resume\n";
    return 0;
  }
  check_writable(dir);
  setup.options.out_dir = dir;
  return dispatch(setup);
}

}  // namespace

void check_run_size(const Parameters& p) {
  const auto run = read_settings<RunSettings>(p);
  auto refuse = [](const std::string& key, double value, const char* what) {
    std::ostringstream msg;
    msg << key << " = " << value << " s gives more than " << what << " up to t_end";
    throw InputError(msg.str());
  };
  for (const auto& [name, interval] : {std::pair{"frame_interval", run.frame_interval}, {"probe_interval", run.probe_interval}})
    if (run.t_end / interval > 1e7) refuse(name, interval, "1e7 output times");
  if (const auto dt = read_settings<TimeSteppingSettings>(p).dt; dt && run.t_end / *dt > 1e11) refuse("dt", *dt, "1e11 steps");
}
namespace {
volatile std::sig_atomic_t received_signal = 0;
extern "C" void on_interrupt(int sig) {
  received_signal = sig;
  std::signal(sig, SIG_DFL);  // a second one ends the process at once
}
}  // namespace

InterruptGuard::InterruptGuard() {
  received_signal = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}
InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
int InterruptGuard::signal() { return received_signal; }

int run_command(const RunOptions& o) {
  if (!o.resume_dir.empty()) return resume_command(o);
  if (o.case_or_file.empty()) throw InputError("run: give a case name or FILE.toml (or --resume DIR)");
  RunSetup setup{nullptr, {}, o, std::nullopt};
  std::vector<std::pair<std::string, std::string>> settings;
  const bool is_file = o.case_or_file.size() > 5 && o.case_or_file.ends_with(".toml");
  std::string case_name = o.case_or_file;
  if (is_file) {
    CaseFile file = read_case_file(o.case_or_file);
    case_name = file.case_name;
    for (auto& kv : file.settings) settings.emplace_back(kv.first, kv.second);
  }
  setup.info = &find_case(case_name);
  setup.parameters = case_parameters(*setup.info);
  for (const auto& [k, v] : settings) setup.parameters.set(k, v, o.case_or_file);
  for (const auto& [k, v] : o.sets) setup.parameters.set(k, v, "--set");
  if (!o.integrator.empty()) setup.parameters.set("integrator", o.integrator, "--integrator");
  if (setup.options.out_dir.empty()) setup.options.out_dir = "runs/" + case_name;
  prepare_output(setup.options.out_dir, o.overwrite);
  return dispatch(setup);
}

}  // namespace sphfsi

namespace sphfsi::detail {


nlohmann::json stats_json(const IntegratorStats& s) {
  return {{"steps", s.steps},
          {"attempts", s.attempts},
          {"rejected_error", s.error_failures},
          {"stability_limited_steps", s.stability_limited},
          {"accuracy_limited_steps", s.accuracy_limited},
          {"rhs_evaluations", s.rhs_evaluations},
          {"fast_evaluations", s.fast_evaluations},
          {"advection_steps", s.advection_steps},
          {"last_step_s", s.last_step}};
}

/// The plots of a finished run (analysis/plot_run.py); a missing Python or library is a warning.
void run_plot_script(const std::string& dir, bool quiet) {
  const std::string cmd = analysis_command("plot_run.py") + " '" + dir + "'" + (quiet ? " >/dev/null 2>&1" : "");
  if (std::system(cmd.c_str()) != 0 && !quiet)
    std::cerr << "sphfsi: warning: plotting failed (" << cmd << ")\n";
}

}  // namespace sphfsi::detail

namespace sphfsi {

namespace {
std::string python_interpreter() {
  const char* env = std::getenv("SPHFSI_PYTHON");
  return env ? env : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
}
std::string analysis_script(const std::string& script) { return std::string(SPHFSI_SOURCE_DIR) + "/analysis/" + script; }
}  // namespace

std::string analysis_command(const std::string& script) { return python_interpreter() + " '" + analysis_script(script) + "'"; }

int study_command(const std::vector<std::string>& arguments, const std::string& self) {
  const std::string python = python_interpreter(), script = analysis_script("study.py");
  std::vector<std::string> args = {python, script};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::setenv("SPHFSI", self.c_str(), 1);
  ::execvp(python.c_str(), argv.data());
  std::cerr << "sphfsi: cannot start " << python << " " << script << ": " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace sphfsi
