// sphfsi: the command line.
//   sphfsi run CASE|FILE.toml [--out DIR] [--set key=value ...] [--integrator pc|kdk2|erk:NAME|ark:PAIR|mri:NAME ...]
//              [--threads N] [--quiet] [--overwrite] [--no-plot]
//   sphfsi run --resume DIR [--set t_end=...] [--threads N] [--quiet] [--no-plot]
//   sphfsi sweep CASE|FILE.toml|PRESET [--grid key=v1,v2,...] [--set key=value ...] [--out DIR]
//                [--jobs N] [--threads N] [--no-plot]
//   sphfsi study stability|work-precision|alpha|reference|presets [TARGET] [options]
//                (analysis/study.py: `sphfsi study --help`)
//   sphfsi cases [--parameters]
//   sphfsi --version
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "cases/registry.hpp"
#include "app/runner.hpp"
#include "app/sweep.hpp"
#include "src/io/case_file.hpp"

using namespace sphfsi;

namespace {

void list_cases(bool with_parameters) {
  for (const auto& c : all_cases()) {
    std::cout << c.name << "  " << c.description << "\n";
    if (!with_parameters) continue;
    const Parameters p = case_parameters(c);
    for (const auto& e : p.entries())
      std::cout << "    " << e.name << " = " << p.value_string(e) << (e.unit.empty() ? "" : " [" + e.unit + "]")
                << "  " << e.description << "\n";
  }
}

/// A count such as --threads or --jobs: a whole number of at least 1. (CLI11's PositiveNumber
/// names its range as 0 to the largest double.)
const CLI::Validator at_least_one(
    [](std::string& text) -> std::string {
      std::size_t used = 0;
      long value = 0;
      try {
        value = std::stol(text, &used);
      } catch (const std::exception&) {
      }
      if (used == 0 || used != text.size()) return "'" + text + "' is not a whole number";
      return value >= 1 ? "" : "'" + text + "': must be at least 1";
    },
    "N >= 1");

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphfsi: SPH for free-surface flow, hypoelastic solids and their interaction"};
  app.set_version_flag("--version", std::string("sphfsi ") + SPHFSI_VERSION);
  app.require_subcommand(1);

  RunOptions run;
  std::vector<std::string> sets;
  auto* run_cmd = app.add_subcommand("run", "run a built-in case or a TOML case file");
  run_cmd->add_option("case", run.case_or_file, "case name (see `sphfsi cases`) or FILE.toml");
  run_cmd->add_option("--out", run.out_dir, "output folder (default runs/CASE)");
  run_cmd->add_option("--resume", run.resume_dir, "continue the run in DIR from its last good checkpoint");
  run_cmd->add_option("--set", sets, "override a parameter: key=value (repeatable)")->take_all();
  run_cmd->add_option("--integrator", run.integrator, "pc, kdk, kdk2, symplectic, verlet, dual, erk:TABLE_NAME, ark:PAIR or mri:COUPLING");
  run_cmd->add_option("--threads", run.threads, "OpenMP threads")->check(at_least_one);
  run_cmd->add_flag("--quiet", run.quiet, "no progress line or messages");
  run_cmd->add_flag("--overwrite", run.overwrite, "replace a run already in the output folder");
  bool no_plot = false;
  run_cmd->add_flag("--no-plot", no_plot, "do not draw the plots at the end");

  SweepOptions sweep;
  std::vector<std::string> sweep_sets;
  auto* sweep_cmd = app.add_subcommand("sweep", "run a case over a family of parameter sets, members in parallel");
  sweep_cmd->add_option("target", sweep.target, "case name with --grid, a sweep FILE.toml, or a preset (gate-stiffness, gate-thickness)")->required();
  sweep_cmd->add_option("--grid", sweep.grid, "key=v1,v2,... (repeatable: the Cartesian product)")->take_all();
  sweep_cmd->add_option("--set", sweep_sets, "override a parameter in every member: key=value")->take_all();
  sweep_cmd->add_option("--out", sweep.out_dir, "sweep folder (default sweeps/NAME)");
  sweep_cmd->add_option("--jobs", sweep.jobs, "members run at once (default: cores / threads)")->check(at_least_one);
  sweep_cmd->add_option("--threads", sweep.threads, "OpenMP threads per member (default 1)")->check(at_least_one);
  bool sweep_no_plot = false;
  sweep_cmd->add_flag("--no-plot", sweep_no_plot, "do not draw the family plots");

  std::vector<std::string> study_args;
  auto* study_cmd = app.add_subcommand("study", "integrator studies: stability|work-precision|alpha|reference|presets TARGET (analysis/study.py)");
  study_cmd->prefix_command();  // everything after `study` goes to the script, --help included
  study_cmd->set_help_flag();

  bool with_parameters = false;
  auto* cases_cmd = app.add_subcommand("cases", "list the built-in cases");
  cases_cmd->add_flag("--parameters", with_parameters, "also list each case's parameters and defaults");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "sphfsi: " << InputError::escape_controls(e.what()) << "\n";
    return 2;
  }
  try {
    if (cases_cmd->parsed()) {
      list_cases(with_parameters);
      return 0;
    }
    if (study_cmd->parsed())
      return study_command(study_cmd->remaining(), std::filesystem::read_symlink("/proc/self/exe").string());
    if (sweep_cmd->parsed()) {
      for (const auto& s : sweep_sets) sweep.sets.push_back(parse_setting(s));
      sweep.plot = !sweep_no_plot;
      return sweep_command(sweep, std::filesystem::read_symlink("/proc/self/exe").string());
    }
    for (const auto& s : sets) run.sets.push_back(parse_setting(s));
    run.plot = !no_plot;
    return run_command(run);
  } catch (const InputError& e) {
    std::cerr << "sphfsi: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sphfsi: error: " << InputError::escape_controls(e.what()) << "\n";
    return 1;
  }
}
