#include "src/io/hdf5_frames.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "src/core/types.hpp"

namespace sphfsi {
namespace {

std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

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

FrameWriter::~FrameWriter() {
  try {
    close();
  } catch (...) {
  }
}

void FrameWriter::open(const std::string& directory) {
  directory_ = directory;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stack dumps
  const std::string path = directory + "/frames.h5";
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw InputError("cannot create " + path);
  const hid_t g = H5Gcreate2(hid_t(file_), "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw std::runtime_error("HDF5: cannot create /frames");
  H5Gclose(g);
  times_.clear();
  counts_.clear();
}

void FrameWriter::write(const FrameData& f) {
  const std::string name = "frames/" + frame_name(times_.size());
  const hid_t props = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(props, false);
  const hid_t g = H5Gcreate2(hid_t(file_), name.c_str(), H5P_DEFAULT, props, H5P_DEFAULT);
  H5Pclose(props);
  if (g < 0) throw std::runtime_error("HDF5: cannot create group " + name);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(g, "time", H5T_NATIVE_DOUBLE, scalar, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &f.time), "time attribute");
  H5Aclose(attr);
  H5Sclose(scalar);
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
  check(H5Fflush(hid_t(file_), H5F_SCOPE_GLOBAL), "flush");
  times_.push_back(f.time);
  counts_.push_back(f.count);
  write_xdmf();
}

void FrameWriter::close() {
  if (file_ >= 0) H5Fclose(hid_t(file_));
  file_ = -1;
}

void FrameWriter::write_xdmf() const {
  const std::string path = directory_ + "/frames.xdmf", tmp = path + ".tmp";
  {
    std::ofstream x(tmp);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < times_.size(); ++k) {
      const std::string g = "frames.h5:/frames/" + frame_name(k);
      const std::size_t n = counts_[k];
      auto item = [&](const char* name, const char* type, int precision, int columns) {
        x << "      <DataItem Dimensions=\"" << n << (columns > 1 ? " " + std::to_string(columns) : "")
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
    if (!x) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace sphfsi
