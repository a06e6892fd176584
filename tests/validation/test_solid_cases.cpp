// The oscillating plate at CI size against the paper's Table 1 (METHOD §6.2).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "src/io/reference_data.hpp"
#include "tests/run_case.hpp"

using namespace sphfsi;
using sphfsi::testing::run_case;

// dx = H/5 (5 particles across, 350 in all), 0.6 s (two periods), without the artificial
// stress: at this resolution the tensile instability does not develop within the run, and the
// artificial stress (Eq. 29-36 as specified) is measured to soften the plate (T c0/L 86 instead
// of 80; see docs/validation.md). Tolerances as the issue states them: amplitude within 5 % and
// period within 3 % of the paper's SPH values (A/L = 0.125, T c0/L = 80.95; its Table 1 as
// reference/paper_tables holds it).
TEST_CASE("oscillating plate matches the paper's Table 1 (pc and ERK, alpha 0.1 and 1)", "[validation][plate]") {
  const auto table1 = read_reference_rows("paper_tables/table1_oscillating_plate.csv");
  const auto paper = std::find_if(table1.begin(), table1.end(), [](const auto& row) { return row.at("source") == "this paper"; });
  REQUIRE(paper != table1.end());
  const double amplitude = std::stod(paper->at("amplitude_over_L")), period = std::stod(paper->at("period_c0_over_L"));
  for (const std::string integrator : {"pc", "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3"})
    for (const std::string alpha : {"0.1", "1"}) {
      INFO(integrator << ", alpha = " << alpha);
      const std::string tag = "plate-" + integrator.substr(0, 3) + "-" + alpha;
      const auto r = run_case("oscillating-plate",
                              {{"dx", "0.004"}, {"t_end", "0.6"}, {"artificial_stress", "false"},
                               {"alpha", alpha}, {"integrator", integrator}, {"frame_interval", "0.3"}},
                              tag);
      REQUIRE(r["status"] == "completed");
      CHECK(r["results"]["amplitude_over_L"].get<double>() == Approx(amplitude).epsilon(0.05));
      CHECK(r["results"]["period_c0_over_L"].get<double>() == Approx(period).epsilon(0.03));
      CHECK(r["results"]["zero_crossings"].get<int>() >= 4);
      if (alpha == "0.1") {
        // Kinetic + elastic energy: the hypoelastic discretisation conserves it (within 5 %
        // over two periods) when the artificial viscosity is small.
        const auto kinetic = sphfsi::testing::probe_column(tag, "kinetic_energy_J_per_m");
        const auto elastic = sphfsi::testing::probe_column(tag, "elastic_energy_J_per_m");
        for (std::size_t k = 0; k < kinetic.size(); ++k)
          CHECK((kinetic[k] + elastic[k]) == Approx(kinetic[0]).epsilon(0.05));
      }
    }
}

// The paper's full method, the artificial stress on (e = 0.3, n = 4), at the same H/5 and 0.6 s:
// measured A/L = 0.1305 and T c0/L = 86.2, 4.4 % and 6.5 % above the paper's own Table 1 row
// (H/10: 0.134 and 86.5, no closer). So Table 1 is not reproduced with the paper's method as
// specified (docs/validation.md); this test pins today's values, within 2 %. Catches: the
// artificial stress off (T c0/L 80), at half or twice its factor e (82.8, 94.6), or with a
// sign slip (the plate then pairs and stiffens or blows up).
TEST_CASE("oscillating plate with the paper's artificial stress: Table 1's period 6.5 % longer, pinned", "[validation][plate]") {
  const auto r = run_case("oscillating-plate", {{"dx", "0.004"}, {"t_end", "0.6"}, {"frame_interval", "0.3"}}, "plate-paper-method");
  REQUIRE(r["status"] == "completed");
  CHECK(r["results"]["amplitude_over_L"].get<double>() == Approx(0.1305).epsilon(0.02));
  CHECK(r["results"]["period_c0_over_L"].get<double>() == Approx(86.2).epsilon(0.02));
}

TEST_CASE("pc with the semi-implicit stress update and ERK give the same plate", "[validation][plate]") {
  // The same f, the same spatial discretisation: the time integrators must agree far below the
  // spatial error (here with the artificial stress on, the paper's full method).
  const std::vector<std::pair<std::string, std::string>> sets = {{"dx", "0.004"}, {"t_end", "0.35"}, {"frame_interval", "0.35"}};
  auto pc = sets, erk = sets;
  erk.push_back({"integrator", "erk:ARKODE_DORMAND_PRINCE_7_4_5"});
  const auto a = run_case("oscillating-plate", pc, "plate-agree-pc");
  const auto b = run_case("oscillating-plate", erk, "plate-agree-erk");
  REQUIRE(a["status"] == "completed");
  REQUIRE(b["status"] == "completed");
  for (const char* key : {"amplitude_over_L", "period_c0_over_L"})
    CHECK(a["results"][key].get<double>() == Approx(b["results"][key].get<double>()).epsilon(0.005));
}

// The plate under the 10 N/kg against the plane-strain FEM (reference/plate_under_load,
// analysis/plate_fem.py): the first peak of tip_uy within 5 %, and the period about the mean
// within 5 % of the FEM's, measured the same way over the same 0.3 s. With the total-Lagrangian
// solid (no tensile instability, no artificial stress) at dx = H/15: measured +2.9 % and +2.0 %.
// The paper's updated-Lagrangian method is +19.6 % and +11.4 % here and converges to neither
// (docs/validation.md), so it has no such test.
TEST_CASE("plate under load at 10 N/kg (total Lagrangian) matches the FEM peak and period", "[validation][plate]") {
  const auto r = run_case("plate-under-load",
                          {{"dx", std::to_string(0.02 / 15)}, {"load", "10"}, {"solid_formulation", "total_lagrangian"},
                           {"t_end", "0.3"}, {"frame_interval", "0.3"}},
                          "plate-load-tl");
  REQUIRE(r["status"] == "completed");
  const auto& res = r["results"];
  CHECK(std::abs(res["tip_uy_peak_relative_error"].get<double>()) < 0.05);
  CHECK(std::abs(res["period_relative_error"].get<double>()) < 0.05);
}

// The paper's method (updated Lagrangian, Gray's artificial stress, alpha = 1) under the same
// load at H/10: measured 33.6 % above the FEM's first peak and a period 9.9 % longer (H/15: 19.7
// and 6.8 %; docs/validation.md: it converges to neither), pinned to within 3 and 1 percentage
// points. Catches: the artificial stress off (the plate then sags away, no peak: tip 83 mm mean),
// its factor e doubled (+41.8 % and +11.2 %), a change in the solid's sums that moves the plate.
TEST_CASE("plate under load at 10 N/kg with the paper's method: its gap to the FEM pinned", "[validation][plate]") {
  const auto r = run_case("plate-under-load", {{"dx", "0.002"}, {"load", "10"}, {"t_end", "0.3"}, {"frame_interval", "0.3"}},
                          "plate-load-paper");
  REQUIRE(r["status"] == "completed");
  const auto& res = r["results"];
  REQUIRE(res.contains("tip_uy_peak_relative_error"));
  CHECK(res["tip_uy_peak_relative_error"].get<double>() == Approx(0.336).margin(0.03));
  CHECK(res["period_relative_error"].get<double>() == Approx(0.099).margin(0.01));
}
