#pragma once
// probes.csv: column `t` then one column per probe (SI units in the names), one row per probe
// time, flushed as written so a crash keeps every row.
#include <fstream>
#include <string>
#include <vector>

namespace sphfsi {

struct ProbeTable {
  std::vector<std::string> names;          // without the leading `t`
  std::vector<double> time;
  std::vector<std::vector<double>> rows;   // rows[k][probe]

  /// The history of one probe; throws std::out_of_range for an unknown name.
  std::vector<double> column(const std::string& name) const;
};

class ProbeWriter {
 public:
  void open(const std::string& path, const std::vector<std::string>& names);
  /// Continues a file of which the header and the first `rows` rows are kept: rows after them,
  /// written by an interrupted run after its last checkpoint, are dropped (so none is doubled).
  void resume(const std::string& path, const std::vector<std::string>& names, std::size_t rows);
  void write(double t, const std::vector<double>& values);

 private:
  std::ofstream out_;
  std::string path_;
};

}  // namespace sphfsi
