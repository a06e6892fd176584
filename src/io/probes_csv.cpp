#include "src/io/probes_csv.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "src/io/run_record.hpp"

#include "src/core/types.hpp"

namespace sphfsi {

std::vector<double> ProbeTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::out_of_range("no probe named " + name);
  const std::size_t k = std::size_t(it - names.begin());
  std::vector<double> c;
  c.reserve(rows.size());
  for (const auto& r : rows) c.push_back(r[k]);
  return c;
}

namespace {
std::string header(const std::vector<std::string>& names) {
  std::string h = "t";
  for (const auto& n : names) h += "," + n;
  return h;
}
}  // namespace

void ProbeWriter::open(const std::string& path, const std::vector<std::string>& names) {
  path_ = path;
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) throw InputError("cannot write " + path);
  out_ << header(names) << '\n';
  out_.flush();
}

void ProbeWriter::resume(const std::string& path, const std::vector<std::string>& names, std::size_t rows) {
  std::ifstream in(path);
  std::string line, kept;
  if (!in || !std::getline(in, line) || line != header(names))
    throw InputError(path + " is missing or has other columns than the run being resumed");
  kept = line + '\n';
  std::size_t k = 0;
  for (; k < rows && std::getline(in, line); ++k) kept += line + '\n';
  if (k < rows) throw InputError(path + " holds fewer rows than its checkpoint (" + std::to_string(k) + " < " + std::to_string(rows) + ")");
  in.close();
  write_file_atomically(path, kept);
  path_ = path;
  out_.open(path, std::ios::out | std::ios::app);
  if (!out_) throw InputError("cannot write " + path);
}

void ProbeWriter::write(double t, const std::vector<double>& values) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", t);
  out_ << buf;
  for (double v : values) {
    std::snprintf(buf, sizeof buf, "%.10g", v);
    out_ << ',' << buf;
  }
  out_ << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("write to " + path_ + " failed (disk full?)");
}

}  // namespace sphfsi
