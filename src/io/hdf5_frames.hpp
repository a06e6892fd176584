#pragma once
// Frames, crash-safe: each frame is its own file frames/NNNNNN.h5 (attribute `time`, datasets
// position and velocity (N x 3, z = 0 in 2D), pressure, density, mass, body, kind, displacement
// (N x 3, from the initial position), deviatoric_stress (N x 6, Voigt xx yy zz xy yz xz) and
// von_mises), written to a temporary name and renamed when complete. frames.h5 indexes them:
// /frames/NNNNNN is an HDF5 external link to frames/NNNNNN.h5, so readers see one file; it and
// frames.xdmf (ParaView) are replaced atomically after every frame. A process killed at any
// instant leaves every frame written before intact and readable.
#include <cstdint>
#include <string>
#include <vector>

namespace sphfsi {

struct FrameData {
  double time = 0.0;
  std::size_t count = 0;
  std::vector<double> position, velocity, displacement;  // count x 3
  std::vector<double> deviatoric_stress;   // count x 6: xx, yy, zz, xy, yz, xz [Pa]
  std::vector<double> von_mises;           // count [Pa]
  std::vector<double> pressure, density, mass;  // count
  std::vector<std::int32_t> body, kind;    // count
};

class FrameWriter {
 public:
  /// A new series in `directory` (frames/ is created; frame files already there are replaced).
  void open(const std::string& directory);
  /// Continues a series of which the first frame_times.size() frames (each with `count`
  /// particles) are kept; later frame files, left by an interrupted run, are removed.
  void resume(const std::string& directory, const std::vector<double>& frame_times, std::size_t count);
  void write(const FrameData& frame);
  int frames_written() const { return int(times_.size()); }
  const std::vector<double>& times() const { return times_; }

 private:
  void write_index() const;
  void write_xdmf() const;
  std::string directory_;
  std::vector<double> times_;
  std::vector<std::size_t> counts_;
};

}  // namespace sphfsi
