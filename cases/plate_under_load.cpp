// plate-under-load (METHOD §6.2, second test): the clamped plate from rest under a uniform body
// force upwards; compared with a linear-elastic finite-element solution (reference/plate_under_load).
#include <cmath>
#include <utility>
#include <vector>

#include "cases/plate.hpp"
#include "cases/registry.hpp"
#include "src/io/reference_data.hpp"

namespace sphfsi {
namespace {

struct LoadSettings {
  Real load = 100.0;
  void bind(ParameterBinding& b) { b.real(load, "load", "N/kg", "uniform body force on the plate, upwards"); }
};

void declare(Parameters& p) {
  declare_plate_parameters(p);
  declare_settings<LoadSettings>(p);
  p.set_default("t_end", "0.5");
}

Scene<2> build(const Parameters& p) {
  Scene<2> s = build_plate(p, "plate-under-load");
  s.gravity = Vec<2>(0.0, read_settings<LoadSettings>(p).load);
  if (s.gravity.norm() > 0.0) s.terms.insert(Term::gravity);
  return s;
}

/// The mean of u(t) over its record and the period of the oscillation about it (from the
/// crossings of the mean; 0 with fewer than two).
std::pair<double, double> mean_and_period(const std::vector<double>& time, const std::vector<double>& u) {
  double mean = 0.0;
  for (double x : u) mean += x;
  mean /= double(u.size());
  const auto crossings = zero_crossings(time, u, mean);
  const double period =
      crossings.size() >= 2 ? 2.0 * (crossings.back() - crossings.front()) / double(crossings.size() - 1) : 0.0;
  return {mean, period};
}

/// Peak tip deflection (the first maximum of tip_uy) and the period of the oscillation about
/// the mean deflection; against the FEM reference for this load when the reference has one,
/// its period measured the same way over the same time span as the run's.
nlohmann::json results(const ProbeTable& probes, const Parameters& p) {
  const auto uy = probes.column("tip_uy");
  nlohmann::json r;
  const auto [mean, period] = mean_and_period(probes.time, uy);
  r["tip_uy_mean_m"] = mean;
  for (std::size_t k = 1; k + 1 < uy.size(); ++k)
    if (uy[k] >= uy[k - 1] && uy[k] > uy[k + 1]) {
      r["tip_uy_peak_m"] = uy[k];
      r["tip_uy_peak_time_s"] = probes.time[k];
      break;
    }
  if (period > 0.0) r["period_s"] = period;
  char name[96];
  std::snprintf(name, sizeof name, "plate_under_load/fem_tip_load%g.csv", read_settings<LoadSettings>(p).load);
  try {
    const auto fem = read_reference(name);  // columns t_s, tip_uy_m
    double peak = -1e300;
    for (double u : fem.values[1]) peak = std::max(peak, u);
    r["fem_tip_uy_peak_m"] = peak;
    if (r.contains("tip_uy_peak_m")) r["tip_uy_peak_relative_error"] = r["tip_uy_peak_m"].get<double>() / peak - 1.0;
    std::vector<double> fem_time, fem_uy;
    for (std::size_t k = 0; k < fem.values[0].size() && fem.values[0][k] <= probes.time.back(); ++k) {
      fem_time.push_back(fem.values[0][k]);
      fem_uy.push_back(fem.values[1][k]);
    }
    const double fem_period = fem_uy.empty() ? 0.0 : mean_and_period(fem_time, fem_uy).second;
    if (fem_period > 0.0) {
      r["fem_period_s"] = fem_period;
      if (period > 0.0) r["period_relative_error"] = period / fem_period - 1.0;
    }
    // At the probe times (the FEM's are finer): the FEM interpolated, against the probes.
    const Misfit m = misfit(fem.values[0], fem.values[1], probes.time, uy, {.to = fem.values[0].back()});
    if (m.points > 0) r["tip_uy_rmse_vs_fem_m"] = m.rmse;
  } catch (const std::exception&) {
    // No FEM reference for this load: nothing to compare.
  }
  return r;
}

}  // namespace

CaseInfo plate_under_load_case() {
  return {"plate-under-load", "the clamped plate from rest under a uniform body force upwards (METHOD 6.2, 2D)",
          declare, build, nullptr, results};
}

}  // namespace sphfsi
