// Regression: every built-in case runs a few steps with pc and an ERK table, in every
// dimension it supports, and its results are computed.
#include <catch2/catch.hpp>

#include "cases/registry.hpp"
#include "tests/run_case.hpp"

using namespace sphfsi;
using sphfsi::testing::read_file;
using sphfsi::testing::run_case;
using sphfsi::testing::run_folder;

TEST_CASE("every case runs a few steps with pc and ERK, in 2D and 3D where supported", "[regression]") {
  for (const auto& c : all_cases()) {
    const bool fluid = c.name != "oscillating-plate" && c.name != "plate-under-load";
    for (int dim : {2, 3}) {
      if (dim == 3 && !c.build_3d) continue;
      for (const std::string integrator : {"pc", "erk:ARKODE_HEUN_EULER_2_1_2"}) {
        INFO(c.name << ", dim " << dim << ", " << integrator);
        // Coarse and short: a handful of steps.
        std::vector<std::pair<std::string, std::string>> sets = {
            {"dim", std::to_string(dim)}, {"integrator", integrator}, {"t_end", "0.002"},
            {"frame_interval", "0.001"}, {"probe_interval", "0.001"}, {"dx", fluid ? "0.02" : "0.005"}};
        if (c.name == "hydrostatic-tank" || c.name == "dam-break") sets.push_back({"tank_width", "0.1"});
        if (c.name == "elastic-gate") sets.insert(sets.end(), {{"dx", "0.0025"}, {"dx_solid", "0.00125"}, {"t_end", "0.0006"},
                                                               {"frame_interval", "0.0003"}, {"probe_interval", "0.0003"}});
        const auto r = run_case(c.name, sets, "every-" + c.name + "-" + std::to_string(dim) + integrator.substr(0, 3));
        CHECK(r["status"] == "completed");
        CHECK(r["steps"].get<long>() > 0);
        CHECK(r["frames"].get<int>() == 3);
        CHECK(r.contains("results"));
      }
    }
  }
}

// The cell-ordered working copies of the fluid (SphRhs::update_neighbors) are for speed only: the
// scenes with walls, a solid, multi-rate sub-steps and density summation give the same bits.
TEST_CASE("the fluid stored in cell order changes no probe of a case by a bit", "[regression]") {
  using Sets = std::vector<std::pair<std::string, std::string>>;
  const std::vector<std::pair<std::string, Sets>> runs = {
      {"dam-break", {{"dx", "0.01"}, {"t_end", "0.05"}}},
      {"dam-break", {{"dx", "0.01"}, {"t_end", "0.02"}, {"density", "summation"}, {"integrator", "pc"}}},
      {"dam-break", {{"dim", "3"}, {"dx", "0.02"}, {"tank_width", "0.2"}, {"t_end", "0.03"}, {"integrator", "erk:ARKODE_HEUN_EULER_2_1_2"}}},
      {"elastic-gate", {{"dx", "0.0025"}, {"dx_solid", "0.00125"}, {"t_end", "0.01"}, {"substeps", "0"}}}};
  int k = 0;
  for (auto [name, sets] : runs) {
    INFO(name << " run " << k);
    sets.insert(sets.end(), {{"probe_interval", "0.001"}, {"frame_interval", "1"}});
    const std::string tag = "cell-order-" + std::to_string(k++);
    auto unsorted = sets;
    unsorted.push_back({"sort_by_cell", "false"});
    const auto a = run_case(name, sets, tag + "-sorted");
    const auto b = run_case(name, unsorted, tag + "-unsorted");
    REQUIRE(a["status"] == "completed");
    REQUIRE(b["status"] == "completed");
    CHECK(a["neighbor_list"]["builds"].get<long>() > 1);
    CHECK(read_file(run_folder(tag + "-sorted") + "/probes.csv") == read_file(run_folder(tag + "-unsorted") + "/probes.csv"));
    CHECK(a["results"] == b["results"]);
  }
}
