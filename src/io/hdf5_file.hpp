#pragma once
// What every HDF5 file sphfsi writes shares: created (truncated) without time stamps, so equal
// runs give equal files; a failure to create it is an error naming the path.
#include <hdf5.h>

#include <stdexcept>
#include <string>

namespace sphfsi {

inline hid_t create_hdf5_file(const std::string& path) {
  const hid_t props = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(props, false);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, props, H5P_DEFAULT);
  H5Pclose(props);
  if (file < 0) throw std::runtime_error("cannot create " + path + " (disk full or not writable?)");
  return file;
}

}  // namespace sphfsi
