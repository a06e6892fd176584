#include "src/io/reference_data.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sphfsi {

std::string reference_dir() {
  if (const char* env = std::getenv("SPHFSI_REFERENCE_DIR")) return env;
  return std::string(SPHFSI_SOURCE_DIR) + "/reference";
}

ReferenceSeries read_reference(const std::string& relative_path) {
  const std::string path = reference_dir() + "/" + relative_path;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read reference data " + path);
  ReferenceSeries s;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream row(line);
    std::string cell;
    std::size_t k = 0;
    while (std::getline(row, cell, ',')) {
      if (header) {
        s.columns.push_back(cell);
        s.values.emplace_back();
      } else if (k < s.values.size()) {
        s.values[k].push_back(std::stod(cell));
      }
      ++k;
    }
    header = false;
  }
  if (s.columns.empty()) throw std::runtime_error("no data in " + path);
  return s;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  if (x.empty()) return 0.0;
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const std::size_t k = std::size_t(it - x.begin());
  const double w = (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return (1.0 - w) * y[k - 1] + w * y[k];
}

}  // namespace sphfsi
