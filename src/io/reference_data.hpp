#pragma once
// Reads the project's reference CSV files (reference/README.md): `#` comments, a header, data.
#include <functional>
#include <limits>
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

/// A curve against a reference at the reference's sample times.
struct Misfit {
  double rmse = 0.0;
  int points = 0;     // samples compared (0: none, rmse meaningless)
  double last = 0.0;  // the last sample's difference, curve minus reference
};
/// Which reference samples count: times within [from, to], and keep(t, y(t)) where given.
struct MisfitWindow {
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  std::function<bool(double, double)> keep = nullptr;
};
/// y(t) (linear interpolation of the curve (t, y)) minus y_ref at each reference time t_ref[k]
/// the window keeps, in order.
Misfit misfit(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& t_ref,
              const std::vector<double>& y_ref, const MisfitWindow& window = {});

}  // namespace sphfsi
