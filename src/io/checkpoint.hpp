#pragma once
// Checkpoints: the complete state of a run, from which `sphfsi run --resume` continues it.
// DIR/checkpoints/checkpoint_NNNNNN.h5 holds the state vector, the probe rows so far, the frame
// times, the integrator's own vectors and a JSON record (time, the run's settings, the
// integrator's own numbers, counters).
// Every dataset carries HDF5's Fletcher-32 checksum; a file is written under a temporary name,
// flushed to disk (fsync) and renamed, so a crash leaves the previous checkpoints intact. The
// newest `keep` are kept. Reading takes the newest checkpoint that opens and passes its
// checksums, and warns about each one it had to skip.
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sphfsi {

struct Checkpoint {
  long sequence = 0;              // 1, 2, ... in the order written
  nlohmann::json record;          // time_s, settings, integrator, counters, ...
  std::vector<double> state;      // the ODE state vector
  std::vector<double> frame_times;
  std::vector<double> probe_times;
  std::vector<double> probe_values;  // probe_times.size() x columns, row by row
  std::map<std::string, std::vector<double>> integrator_vectors;  // Integrator::save_vectors()
};

/// Writes checkpoint_<sequence>.h5 in dir/checkpoints atomically and removes all but the
/// newest `keep`. Throws std::runtime_error on a failed write (the older ones stay).
void write_checkpoint(const std::string& run_dir, const Checkpoint& checkpoint, int keep);

/// The newest readable checkpoint of a run (nullopt if there is none); one line per skipped,
/// damaged file is appended to `warnings`.
std::optional<Checkpoint> read_latest_checkpoint(const std::string& run_dir, std::vector<std::string>& warnings);

/// The checkpoint files of a run, oldest first.
std::vector<std::string> checkpoint_files(const std::string& run_dir);

}  // namespace sphfsi
