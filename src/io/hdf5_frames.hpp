#pragma once
// frames.h5: one group per frame (/frames/000000, ...), attribute `time`, datasets position and
// velocity (N x 3, z = 0 in 2D), pressure, density, mass, body, kind, displacement (N x 3, from
// the initial position), deviatoric_stress (N x 6, Voigt xx yy zz xy yz xz) and von_mises; plus frames.xdmf so ParaView
// opens the series. The file is flushed after every frame and the XDMF index is replaced
// atomically, so a run that stops keeps every frame written so far.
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
  FrameWriter() = default;
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  void open(const std::string& directory);
  void write(const FrameData& frame);
  void close();
  int frames_written() const { return int(times_.size()); }

 private:
  void write_xdmf() const;
  std::string directory_;
  long long file_ = -1;  // hid_t
  std::vector<double> times_;
  std::vector<std::size_t> counts_;
};

}  // namespace sphfsi
