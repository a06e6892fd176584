#include "src/io/reference_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace sphfsi {

std::string reference_dir() {
  if (const char* env = std::getenv("SPHFSI_REFERENCE_DIR")) return env;
  return std::string(SPHFSI_SOURCE_DIR) + "/reference";
}

namespace {
/// The header's names and each data row's cells, as text.
std::pair<std::vector<std::string>, std::vector<std::vector<std::string>>> read_cells(const std::string& relative_path) {
  const std::string path = reference_dir() + "/" + relative_path;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read reference data " + path);
  std::vector<std::vector<std::string>> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream row(line);
    std::string cell;
    lines.emplace_back();
    while (std::getline(row, cell, ',')) lines.back().push_back(cell);
  }
  if (lines.empty()) throw std::runtime_error("no data in " + path);
  std::vector<std::string> header = std::move(lines.front());
  lines.erase(lines.begin());
  return {header, lines};
}
}  // namespace

ReferenceSeries read_reference(const std::string& relative_path) {
  auto [header, rows] = read_cells(relative_path);
  ReferenceSeries s;
  s.columns = header;
  s.values.resize(header.size());
  for (const auto& row : rows)
    for (std::size_t k = 0; k < row.size() && k < header.size(); ++k) s.values[k].push_back(std::stod(row[k]));
  return s;
}

std::vector<std::map<std::string, std::string>> read_reference_rows(const std::string& relative_path) {
  auto [header, rows] = read_cells(relative_path);
  std::vector<std::map<std::string, std::string>> table;
  for (const auto& row : rows) {
    auto& r = table.emplace_back();
    for (std::size_t k = 0; k < row.size() && k < header.size(); ++k) r[header[k]] = row[k];
  }
  return table;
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

Misfit misfit(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& t_ref,
              const std::vector<double>& y_ref, const MisfitWindow& window) {
  Misfit m;
  double sum = 0.0;
  for (std::size_t k = 0; k < t_ref.size(); ++k) {
    if (t_ref[k] < window.from || t_ref[k] > window.to) continue;
    const double value = interpolate(t, y, t_ref[k]);
    if (window.keep && !window.keep(t_ref[k], value)) continue;
    m.last = value - y_ref[k];
    sum += m.last * m.last;
    ++m.points;
  }
  if (m.points > 0) m.rmse = std::sqrt(sum / m.points);
  return m;
}

}  // namespace sphfsi
