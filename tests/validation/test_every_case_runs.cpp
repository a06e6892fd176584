// Regression: every built-in case runs a few steps with pc, an ERK table and an ARKStep ImEx
// pair, in every dimension it supports, and its results are computed, finite and in range.
#include <catch2/catch.hpp>

#include <cmath>

#include "cases/registry.hpp"
#include "tests/run_case.hpp"

using namespace sphfsi;
using sphfsi::testing::run_case;

namespace {

/// Every number in run.json's results is finite (none is an error message), and the headline
/// ones lie where a few steps of each case must leave them. Catches: a results function that
/// throws (run.json then holds {"error": ...}), a unit or scale slip (mm for m, a factor of
/// rho g), the scene starting away from its set-up (the dam's front not at its column, the
/// hydrostatic pressure not rho0 g H, the gate or plate already moved).
void check_results(const std::string& name, const nlohmann::json& results) {
  REQUIRE(results.is_object());
  CHECK_FALSE(results.contains("error"));
  for (const auto& [key, value] : results.items()) {
    INFO(key);
    if (value.is_number()) CHECK(std::isfinite(value.get<double>()));
  }
  auto number = [&](const char* key) {
    INFO(key);
    REQUIRE(results.contains(key));
    return results[key].get<double>();
  };
  if (name == "dam-break") {  // the front starts at the column's width (Z = 1) and only advances
    CHECK(number("front_Z_final") >= 1.0);
    CHECK(number("front_Z_final") < 1.01);
  } else if (name == "hydrostatic-tank") {  // rho0 g H with H = 0.1 m; the pressures positive and below it
    CHECK(number("hydrostatic_pressure_Pa") == Approx(1000.0 * 9.81 * 0.1));
    CHECK(number("bottom_pressure_Pa") > 0.0);
    CHECK(number("bottom_pressure_Pa") < number("hydrostatic_pressure_Pa"));
  } else if (name == "gate-flow") {  // the column at its depth and the front under the gate
    CHECK(number("water_level_final_m") == Approx(0.14).margin(0.002));
    CHECK(number("surge_front_final_m") > 0.07);
    CHECK(number("surge_front_final_m") < 0.12);
  } else if (name == "elastic-gate") {  // under 0.1 mm in 0.6 ms, nothing inside the gate
    CHECK(std::abs(number("tip_ux_max")) < 1e-4);
    CHECK(number("penetrations_max") == 0.0);
  } else if (name == "plate-under-load") {  // the plate starts at rest: its tip far below the FEM's peak
    CHECK(std::abs(number("tip_uy_mean_m")) < 0.01 * number("fem_tip_uy_peak_m"));
  }
}

}  // namespace

TEST_CASE("every case runs a few steps with pc, ERK and ImEx, in 2D and 3D where supported", "[regression]") {
  for (const auto& c : all_cases()) {
    const bool fluid = c.name != "oscillating-plate" && c.name != "plate-under-load";
    for (int dim : {2, 3}) {
      if (dim == 3 && !c.build_3d) continue;
      for (const std::string integrator : {"pc", "erk:ARKODE_HEUN_EULER_2_1_2", "ark:ark324"}) {
        INFO(c.name << ", dim " << dim << ", " << integrator);
        // Coarse and short: a handful of steps.
        std::vector<std::pair<std::string, std::string>> sets = {
            {"dim", std::to_string(dim)}, {"integrator", integrator}, {"t_end", "0.002"},
            {"frame_interval", "0.001"}, {"probe_interval", "0.001"}, {"dx", fluid ? "0.02" : "0.005"}};
        if (c.name == "hydrostatic-tank" || c.name == "dam-break") sets.push_back({"tank_width", "0.1"});
        if (c.name == "elastic-gate") sets.insert(sets.end(), {{"dx", "0.0025"}, {"dx_solid", "0.00125"}, {"t_end", "0.0006"},
                                                               {"frame_interval", "0.0003"}, {"probe_interval", "0.0003"}});
        // An explicit scheme takes the barrier at its stable rule (the paper's dt_b needs steps of 2e-7 s).
        if (c.name == "elastic-gate" && integrator.rfind("erk:", 0) == 0) sets.push_back({"barrier_dt", "stable"});
        const auto r = run_case(c.name, sets, "every-" + c.name + "-" + std::to_string(dim) + integrator.substr(0, 3));
        CHECK(r["status"] == "completed");
        CHECK(r["steps"].get<long>() > 0);
        CHECK(r["frames"].get<int>() == 3);
        if (c.name == "oscillating-plate") CHECK(r["results"].is_null());  // no period in 2 ms
        else check_results(c.name, r["results"]);
      }
    }
  }
}
