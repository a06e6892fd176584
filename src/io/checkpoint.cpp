#include "src/io/checkpoint.hpp"

#include "src/io/hdf5_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace sphfsi {
namespace fs = std::filesystem;

namespace {

/// Data reach the disk before the rename makes them the newest checkpoint.
void sync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

/// One-dimensional chunked dataset with a Fletcher-32 checksum (HDF5 verifies it on reading).
template <class T> void write_checked(hid_t file, const char* name, const T* data, std::size_t n, hid_t type) {
  if (n == 0) return;  // an empty vector is stored as no dataset
  const hsize_t dims[1] = {n}, chunk[1] = {std::min<hsize_t>(n, 1 << 16)};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(props, false);
  H5Pset_chunk(props, 1, chunk);
  H5Pset_fletcher32(props);
  const hid_t set = H5Dcreate2(file, name, type, space, H5P_DEFAULT, props, H5P_DEFAULT);
  herr_t status = set < 0 ? -1 : H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (set >= 0) H5Dclose(set);
  H5Pclose(props);
  H5Sclose(space);
  if (status < 0) throw std::runtime_error(std::string("checkpoint: writing ") + name + " failed (disk full?)");
}

template <class T> std::vector<T> read_checked(hid_t file, const char* name, hid_t type) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return {};
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  if (set < 0) throw std::runtime_error(std::string("cannot open ") + name);
  const hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  std::vector<T> data(std::size_t(std::max<hssize_t>(n, 0)));
  const herr_t status = H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  if (status < 0) throw std::runtime_error(std::string(name) + " fails its checksum");
  return data;
}

std::string vector_dataset(const std::string& name) { return "integrator_vector." + name; }

std::string file_name(long sequence) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "checkpoint_%06ld.h5", sequence);
  return buf;
}

Checkpoint read_file(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("not a readable HDF5 file (truncated?)");
  Checkpoint c;
  try {
    const auto text = read_checked<char>(file, "record", H5T_NATIVE_CHAR);
    c.record = nlohmann::json::parse(text.begin(), text.end());
    c.state = read_checked<double>(file, "state", H5T_NATIVE_DOUBLE);
    c.frame_times = read_checked<double>(file, "frame_times", H5T_NATIVE_DOUBLE);
    c.probe_times = read_checked<double>(file, "probe_times", H5T_NATIVE_DOUBLE);
    c.probe_values = read_checked<double>(file, "probe_values", H5T_NATIVE_DOUBLE);
    const nlohmann::json sizes = c.record.value("integrator_vectors", nlohmann::json::object());
    for (const auto& [name, size] : sizes.items()) {
      auto& v = c.integrator_vectors[name] = read_checked<double>(file, vector_dataset(name).c_str(), H5T_NATIVE_DOUBLE);
      if (v.size() != size.get<std::size_t>()) throw std::runtime_error("incomplete (integrator vector " + name + ")");
    }
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  H5Fclose(file);
  c.sequence = c.record.at("sequence").get<long>();
  if (c.state.size() != c.record.at("state_size").get<std::size_t>() ||
      c.frame_times.size() != c.record.at("frames").get<std::size_t>() ||
      c.probe_times.size() != c.record.at("probe_rows").get<std::size_t>())
    throw std::runtime_error("incomplete (sizes differ from its record)");
  return c;
}

}  // namespace

std::vector<std::string> checkpoint_files(const std::string& run_dir) {
  std::vector<std::string> files;
  const fs::path folder = fs::path(run_dir) / "checkpoints";
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("checkpoint_") && name.ends_with(".h5")) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());  // zero-padded sequence numbers
  return files;
}

void write_checkpoint(const std::string& run_dir, const Checkpoint& c, int keep) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const fs::path folder = fs::path(run_dir) / "checkpoints";
  fs::create_directories(folder);
  const std::string path = (folder / file_name(c.sequence)).string(), tmp = path + ".tmp";
  nlohmann::json record = c.record;
  record["sequence"] = c.sequence;
  record["state_size"] = c.state.size();
  record["frames"] = c.frame_times.size();
  record["probe_rows"] = c.probe_times.size();
  for (const auto& [name, v] : c.integrator_vectors) record["integrator_vectors"][name] = v.size();
  const std::string text = record.dump();

  const hid_t file = create_hdf5_file(tmp);
  try {
    write_checked(file, "record", text.data(), text.size(), H5T_NATIVE_CHAR);
    write_checked(file, "state", c.state.data(), c.state.size(), H5T_NATIVE_DOUBLE);
    write_checked(file, "frame_times", c.frame_times.data(), c.frame_times.size(), H5T_NATIVE_DOUBLE);
    write_checked(file, "probe_times", c.probe_times.data(), c.probe_times.size(), H5T_NATIVE_DOUBLE);
    write_checked(file, "probe_values", c.probe_values.data(), c.probe_values.size(), H5T_NATIVE_DOUBLE);
    for (const auto& [name, v] : c.integrator_vectors)
      write_checked(file, vector_dataset(name).c_str(), v.data(), v.size(), H5T_NATIVE_DOUBLE);
  } catch (...) {
    H5Fclose(file);
    fs::remove(tmp);
    throw;
  }
  if (H5Fclose(file) < 0) {
    fs::remove(tmp);
    throw std::runtime_error("closing " + tmp + " failed (disk full?)");
  }
  sync_path(tmp);
  fs::rename(tmp, path);
  sync_path(folder.string());

  auto files = checkpoint_files(run_dir);
  for (std::size_t k = 0; k + std::size_t(std::max(keep, 1)) < files.size(); ++k) fs::remove(files[k]);
}

std::optional<Checkpoint> read_latest_checkpoint(const std::string& run_dir, std::vector<std::string>& warnings) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const auto files = checkpoint_files(run_dir);
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    try {
      return read_file(*it);
    } catch (const std::exception& e) {
      warnings.push_back("checkpoint " + *it + " is damaged (" + e.what() + "); using the one before it");
    }
  }
  return std::nullopt;
}

}  // namespace sphfsi
