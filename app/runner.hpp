#pragma once
// `sphfsi run`: from a case (or case file) and overrides to a finished run folder.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/run_settings.hpp"
#include "src/io/checkpoint.hpp"

namespace sphfsi {

struct RunOptions {
  std::string case_or_file;                                  // built-in case name or FILE.toml
  std::string out_dir;                                       // default runs/CASE
  std::string resume_dir;                                    // --resume DIR: continue that run
  std::vector<std::pair<std::string, std::string>> sets;     // --set key=value, in order
  std::string integrator;                                    // --integrator (overrides the case file)
  int threads = 0;                                           // 0: OpenMP's default
  bool quiet = false;
  bool overwrite = false;
  bool plot = true;
};

/// Exit codes: 0 completed (or nothing left to resume), 1 a failed write or other error, 2 bad
/// input, 3 the run diverged, 130/143 interrupted by SIGINT/SIGTERM.
int run_command(const RunOptions& options);

/// SIGINT/SIGTERM while a run or sweep is going: the handler only records the signal (the run
/// stops after its current step and checkpoints; a sweep forwards it to its members) and
/// restores the default action, so a second signal ends the process at once.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  static int signal();  // 0 while not interrupted
};

/// The command that runs analysis/SCRIPT with Python: $SPHFSI_PYTHON, else Debian's
/// /usr/bin/python3 (which has numpy, matplotlib and h5py), else python3 from PATH.
std::string analysis_command(const std::string& script);

/// `sphfsi study KIND [TARGET] [options]`: analysis/study.py with these arguments (it runs its
/// members through `sphfsi sweep` with this executable, `self`). Returns only on failure to start.
int study_command(const std::vector<std::string>& arguments, const std::string& self);

/// Refuses output or step counts that no run could reach (a typo), before anything is built.
void check_run_size(const Parameters& parameters);

/// What a run hands the dimension-specific driver.
struct RunSetup {
  const CaseInfo* info;
  Parameters parameters;
  RunOptions options;
  std::optional<Checkpoint> checkpoint;  // set when resuming
};
template <int D> int run_scene(const RunSetup& setup);

}  // namespace sphfsi
