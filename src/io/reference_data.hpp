#pragma once
// Reads the project's reference CSV files (reference/README.md): `#` comments, a header, data.
#include <map>
#include <string>
#include <vector>

namespace sphfsi {

struct ReferenceSeries {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  // values[column][row]
};

/// The folder holding reference/ data: $SPHFSI_REFERENCE_DIR, else the source tree's reference/.
std::string reference_dir();
/// Reads reference_dir()/relative_path; throws std::runtime_error if it cannot.
ReferenceSeries read_reference(const std::string& relative_path);
/// A table with text cells (a name column, reference/paper_tables): each row by the header's
/// names, the cells as written.
std::vector<std::map<std::string, std::string>> read_reference_rows(const std::string& relative_path);

/// Linear interpolation of (x, y) at xq; xq outside [x.front(), x.back()] is clamped.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq);

}  // namespace sphfsi
