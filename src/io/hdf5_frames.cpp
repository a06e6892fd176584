#include "src/io/hdf5_frames.hpp"

#include "src/io/hdf5_file.hpp"


#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "src/core/types.hpp"

namespace sphfsi {
namespace {

namespace fs = std::filesystem;

std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}
std::string frame_file(std::size_t k) { return frame_name(k) + ".h5"; }

void check(herr_t status, const char* what) {
  if (status < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed (disk full?)");
}

template <class T>
void write_dataset(hid_t group, const char* name, const std::vector<T>& data, std::size_t rows,
                   std::size_t cols, hid_t type) {
  hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(props, false);  // no time stamps: equal runs give equal files
  const hid_t set = H5Dcreate2(group, name, type, space, H5P_DEFAULT, props, H5P_DEFAULT);
  H5Pclose(props);
  if (set < 0) throw std::runtime_error(std::string("HDF5: cannot create dataset ") + name);
  const herr_t status = H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  H5Sclose(space);
  check(status, name);
}

}  // namespace

void FrameWriter::open(const std::string& directory) {
  resume(directory, {}, 0);
}

void FrameWriter::resume(const std::string& directory, const std::vector<double>& frame_times, std::size_t count) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stack dumps
  directory_ = directory;
  const fs::path folder = fs::path(directory) / "frames";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError("cannot create " + folder.string() + ": " + ec.message());
  times_ = frame_times;
  counts_.assign(times_.size(), count);
  for (std::size_t k = 0; k < times_.size(); ++k)
    if (!fs::exists(folder / frame_file(k)))
      throw InputError("frame file " + (folder / frame_file(k)).string() + " is missing: cannot continue the series");
  // Frames beyond the kept ones (and temporary files) belong to the part of an earlier run that
  // is being redone.
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    const bool numbered = name.size() == 9 && name.ends_with(".h5") && name.find_first_not_of("0123456789") == 6;
    if (!numbered || std::stoul(name.substr(0, 6)) >= times_.size()) fs::remove(entry.path(), ec);
  }
  write_index();
  write_xdmf();
}

void FrameWriter::write(const FrameData& f) {
  const std::size_t k = times_.size();
  const std::string path = directory_ + "/frames/" + frame_file(k), tmp = path + ".tmp";
  const hid_t file = create_hdf5_file(tmp);
  try {
    const hid_t g = H5Gopen2(file, "/", H5P_DEFAULT);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(g, "time", H5T_NATIVE_DOUBLE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t status = H5Awrite(attr, H5T_NATIVE_DOUBLE, &f.time);
    H5Aclose(attr);
    H5Sclose(scalar);
    check(status, "time attribute");
    write_dataset(g, "position", f.position, f.count, 3, H5T_NATIVE_DOUBLE);
    write_dataset(g, "velocity", f.velocity, f.count, 3, H5T_NATIVE_DOUBLE);
    write_dataset(g, "pressure", f.pressure, f.count, 1, H5T_NATIVE_DOUBLE);
    write_dataset(g, "density", f.density, f.count, 1, H5T_NATIVE_DOUBLE);
    write_dataset(g, "mass", f.mass, f.count, 1, H5T_NATIVE_DOUBLE);
    write_dataset(g, "displacement", f.displacement, f.count, 3, H5T_NATIVE_DOUBLE);
    write_dataset(g, "deviatoric_stress", f.deviatoric_stress, f.count, 6, H5T_NATIVE_DOUBLE);
    write_dataset(g, "von_mises", f.von_mises, f.count, 1, H5T_NATIVE_DOUBLE);
    write_dataset(g, "body", f.body, f.count, 1, H5T_NATIVE_INT32);
    write_dataset(g, "kind", f.kind, f.count, 1, H5T_NATIVE_INT32);
    H5Gclose(g);
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  check(H5Fclose(file), "closing a frame file");
  fs::rename(tmp, path);
  times_.push_back(f.time);
  counts_.push_back(f.count);
  write_index();
  write_xdmf();
}

void FrameWriter::write_index() const {
  const std::string path = directory_ + "/frames.h5", tmp = path + ".tmp";
  const hid_t file = create_hdf5_file(tmp);
  const hid_t group_props = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(group_props, false);
  const hid_t g = H5Gcreate2(file, "frames", H5P_DEFAULT, group_props, H5P_DEFAULT);
  H5Pclose(group_props);
  herr_t status = g < 0 ? -1 : 0;
  // Relative targets: HDF5 looks for them beside frames.h5, so the run folder can move.
  for (std::size_t k = 0; k < times_.size() && status >= 0; ++k)
    status = H5Lcreate_external(("frames/" + frame_file(k)).c_str(), "/", g, frame_name(k).c_str(), H5P_DEFAULT,
                                H5P_DEFAULT);
  if (g >= 0) H5Gclose(g);
  if (H5Fclose(file) < 0) status = -1;
  check(status, "writing the frame index frames.h5");
  fs::rename(tmp, path);
}

void FrameWriter::write_xdmf() const {
  const std::string path = directory_ + "/frames.xdmf", tmp = path + ".tmp";
  {
    std::ofstream x(tmp);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < times_.size(); ++k) {
      const std::string g = "frames/" + frame_file(k) + ":";
      const std::size_t n = counts_[k];
      auto item = [&](const char* name, const char* type, int precision, int columns) {
        x << "      <DataItem Dimensions=\"" << n;
        if (columns > 1) x << ' ' << columns;
        x
          << "\" NumberType=\"" << type
          << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << g << "/" << name << "</DataItem>\n";
      };
      char t[32];
      std::snprintf(t, sizeof t, "%.10g", times_[k]);
      x << "   <Grid Name=\"frame" << k << "\" GridType=\"Uniform\">\n    <Time Value=\"" << t << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n";
      item("position", "Float", 8, 3);
      x << "    </Geometry>\n";
      struct Attr { const char *name, *type, *number; int columns; };
      const Attr attrs[] = {{"velocity", "Vector", "Float", 3},     {"pressure", "Scalar", "Float", 1},
                            {"density", "Scalar", "Float", 1},      {"mass", "Scalar", "Float", 1},
                            {"displacement", "Vector", "Float", 3}, {"deviatoric_stress", "Tensor6", "Float", 6},
                            {"von_mises", "Scalar", "Float", 1},    {"body", "Scalar", "Int", 1},
                            {"kind", "Scalar", "Int", 1}};
      for (const auto& a : attrs) {
        x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.type << "\" Center=\"Node\">\n";
        item(a.name, a.number, a.number[0] == 'F' ? 8 : 4, a.columns);
        x << "    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    x.flush();
    if (!x) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

}  // namespace sphfsi
