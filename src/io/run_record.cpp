#include "src/io/run_record.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sphfsi {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp + " (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

void write_json_atomic(const std::string& path, const nlohmann::json& record) {
  write_file_atomically(path, record.dump(2) + '\n');
}

}  // namespace sphfsi
