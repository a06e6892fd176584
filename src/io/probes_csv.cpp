#include "src/io/probes_csv.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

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

void ProbeWriter::open(const std::string& path, const std::vector<std::string>& names) {
  path_ = path;
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) throw InputError("cannot write " + path);
  out_ << 't';
  for (const auto& n : names) out_ << ',' << n;
  out_ << '\n';
  out_.flush();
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
