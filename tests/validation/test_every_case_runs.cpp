// Regression: every built-in case runs a few steps with pc, an ERK table and an ARKStep ImEx
// pair, in every dimension it supports, and its results are computed.
#include <catch2/catch.hpp>

#include "cases/registry.hpp"
#include "tests/run_case.hpp"

using namespace sphfsi;
using sphfsi::testing::run_case;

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
        CHECK(r.contains("results"));
      }
    }
  }
}
