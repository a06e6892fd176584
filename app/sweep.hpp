#pragma once
// `sphfsi sweep`: one case run over a family of parameter sets, the members in parallel.
//   sphfsi sweep CASE --grid key=v1,v2,... [--grid ...] [--set key=value ...] [--out DIR]
//   sphfsi sweep FILE.toml | PRESET            (presets: gate-stiffness, gate-thickness)
// Each member runs as its own `sphfsi run` process in DIR/NAME; DIR/summary.csv collects each
// member's parameters, status, wall time and results. Completed members are skipped when the
// same sweep runs again and interrupted ones resumed from their checkpoints; a failed member is
// reported and does not stop the others. Under
// mpirun, rank r of n runs the members k with k % n == r (Open MPI's environment variables).
#include <string>
#include <utility>
#include <vector>

namespace sphfsi {

using Settings = std::vector<std::pair<std::string, std::string>>;

struct SweepMember {
  std::string name;   // folder name
  Settings settings;  // the member's own key=value
};

struct SweepPlan {
  std::string case_name;
  Settings common;  // applied to every member before its own settings
  std::vector<SweepMember> members;
};

struct SweepOptions {
  std::string target;            // case name, FILE.toml or preset
  std::vector<std::string> grid; // key=v1,v2,...
  Settings sets;                 // --set
  std::string out_dir;           // default sweeps/NAME
  int jobs = 0;                  // members at once (0: cores / threads)
  int threads = 1;               // OpenMP threads per member
  bool plot = true;
};

/// The members of a grid: the Cartesian product of the values, in the order given.
SweepPlan grid_plan(const std::string& case_name, const std::vector<std::string>& grid);
/// A TOML sweep file: `case`, optional [set] table, [grid] of arrays and/or [[member]] tables
/// (each with an optional `name`).
SweepPlan read_sweep_file(const std::string& path);
SweepPlan parse_sweep_text(const std::string& text, const std::string& source);
/// Built-in presets (the paper's Table 2 and thickness sweep); empty plan if unknown.
SweepPlan preset_plan(const std::string& name);
std::vector<std::string> preset_names();

/// Exit codes: 0 every member completed, 2 bad input, 4 one or more members failed, 130/143
/// interrupted (SIGINT/SIGTERM, passed on to the running members, which checkpoint and stop).
int sweep_command(const SweepOptions& options, const std::string& self_executable);

}  // namespace sphfsi
