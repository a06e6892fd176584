// Physics at CI-sized resolution against reference values, each with its metric and tolerance.
#include <catch2/catch.hpp>

#include <map>
#include <string>

#include "tests/run_case.hpp"

using namespace sphfsi;
using sphfsi::testing::run_case;

// From rest at uniform density (P = 0). Bottom pressure: a least-squares line p(height) through
// the fluid in the middle half of the tank, at the floor; averaged over the last fifth of the
// run. The line's slope must be -rho0 g within 2 % too. (The wall layer's own pressure is
// reported in the results; it carries the dummy walls' discretisation error.)
// With the user's probes of the same run: a pressure sensor 0.02 m wide on the floor's surface,
// a level gauge and a velocity point in the water, their means over t >= 0.5 s (measured 966.5
// Pa against rho0 g H = 981, 0.09998 m, |v| below 0.006 m/s). Catches: a sensor without the
// Shepard normalisation (half the value on the floor), one reading the wrong field, a gauge off
// by a layer.
TEST_CASE("hydrostatic tank settles to rho0 g H within 2 % (2D), as the user's probes read it too", "[validation][hydrostatic]") {
  const auto r = run_case("hydrostatic-tank",
                          {{"dx", "0.005"}, {"t_end", "1.0"},
                           {"probes", "floor=pressure(0.05, 0, 0.02, 0); surface=level(0.05); mid=velocity(0.05, 0.05)"}},
                          "hydrostatic-2d");
  REQUIRE(r["status"] == "completed");
  CHECK(std::abs(r["results"]["bottom_pressure_relative_error"].get<double>()) < 0.02);
  CHECK(std::abs(r["results"]["pressure_gradient_relative_error"].get<double>()) < 0.02);
  const auto t = sphfsi::testing::probe_column("hydrostatic-2d", "t");
  auto late_mean = [&](const std::string& column) {
    const auto v = sphfsi::testing::probe_column("hydrostatic-2d", column);
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (t[k] >= 0.5) sum += v[k], ++n;
    return sum / n;
  };
  CHECK(late_mean("floor_Pa") == Approx(1000.0 * 9.81 * 0.1).epsilon(0.02));
  CHECK(late_mean("surface_m") == Approx(0.1).margin(0.005));
  for (const char* c : {"mid_u_mps", "mid_v_mps"})
    for (double v : sphfsi::testing::probe_column("hydrostatic-2d", c)) CHECK(std::abs(v) < 0.01);
}

TEST_CASE("hydrostatic tank settles to rho0 g H within 2 % (3D)", "[validation][hydrostatic]") {
  const auto r = run_case("hydrostatic-tank",
                          {{"dim", "3"}, {"dx", "0.005"}, {"tank_width", "0.06"}, {"water_depth", "0.06"},
                           {"t_end", "0.4"}, {"frame_interval", "0.4"}},
                          "hydrostatic-3d");
  REQUIRE(r["status"] == "completed");
  CHECK(std::abs(r["results"]["bottom_pressure_relative_error"].get<double>()) < 0.02);
  CHECK(std::abs(r["results"]["pressure_gradient_relative_error"].get<double>()) < 0.02);
}

TEST_CASE("the water's volume stays within its weak compressibility", "[validation][hydrostatic]") {
  // sum(m/rho) within 1 % of its start: Mach ~ 0.1 allows density changes of about 1 %.
  // (Mass is fixed per particle; frames carry it and the output test checks its sum.)
  run_case("hydrostatic-tank", {{"dx", "0.01"}, {"t_end", "0.3"}}, "hydrostatic-volume");
  const auto v = sphfsi::testing::probe_column("hydrostatic-volume", "fluid_volume_m2");
  REQUIRE(v.size() > 10);
  for (double x : v) CHECK(std::abs(x / v.front() - 1.0) < 0.01);
}

TEST_CASE("dam-break surge front follows Martin & Moyce (pc and ERK)", "[validation][dam-break]") {
  // RMSE of Z = x/a at the a = 2.25 in experimental points up to T = 3.9 (before the far wall).
  // Tolerance 0.25: WCSPH leads the experiment slightly (the real gate opens in finite time) and
  // the digitised points carry 1-2 % of full scale.
  for (const std::string integrator : {"pc", "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3"}) {
    INFO(integrator);
    const auto r = run_case("dam-break",
                            {{"dx", "0.005"}, {"t_end", "0.28"}, {"integrator", integrator}, {"frame_interval", "0.1"}},
                            "dam-break-" + integrator.substr(0, 3));
    REQUIRE(r["status"] == "completed");
    CHECK(r["results"]["front_rmse_points"].get<int>() >= 4);
    CHECK(r["results"]["front_rmse_Z_martin_moyce"].get<double>() < 0.25);
  }
}

TEST_CASE("gate flow conserves water and discharges like a sluice gate", "[validation][gate-flow]") {
  // Volume sum(m/rho) within 1 % (weak compressibility: density varies by about 1 %).
  // Discharge coefficient q / (a sqrt(2 g h)) between 0.35 and 0.7 (sluice gates: 0.5-0.6; the
  // dummy walls narrow the gap by about one spacing at this resolution).
  // The discharge probe integrated over time matches the volume the reservoir lost within 5 %.
  const auto r = run_case("gate-flow", {{"dx", "0.004"}, {"t_end", "0.15"}, {"frame_interval", "0.05"}}, "gate-flow");
  REQUIRE(r["status"] == "completed");
  const auto& res = r["results"];
  CHECK(std::abs(res["volume_change_relative"].get<double>()) < 0.01);
  CHECK(res["discharge_coefficient"].get<double>() > 0.35);
  CHECK(res["discharge_coefficient"].get<double>() < 0.7);
  CHECK(res["discharged_volume_m2"].get<double>() ==
        Approx(res["reservoir_volume_loss_m2"].get<double>()).epsilon(0.05));
}

TEST_CASE("gate flow converges towards the VOF reference", "[validation][gate-flow]") {
  // Against an interFoam VOF solution of the same set-up (reference/gate_flow_vof, 0.625 mm
  // cells, within 0.5 mm of the 1.25 mm mesh), every 5 ms from 0.05 to 0.2 s: RMS differences of
  // the surge front (foremost particle plus half a spacing) and of the gauges' depths at
  // x = 0.05 and 0.09 m. The paper's method lags the VOF front by an error that falls with dx
  // (its artificial viscosity, docs/validation.md, gate-flow). At the same CFL number dx = 2 mm
  // must be within 0.75 of each dx = 4 mm difference (measured: front 35.8 / 63.2 mm, gauges
  // 1.00 / 2.71 and 5.82 / 9.79 mm), and within a quarter above today's 2 mm values. Caught:
  // alpha doubled (front 56.2 mm, gauge x = 0.09 9.3 mm), the gap narrowed by one spacing
  // (gauge x = 0.05 2.4 mm), a method that no longer converges.
  std::map<std::string, nlohmann::json> r;
  for (const auto& [dx, dt] : {std::pair{"0.004", "4e-5"}, {"0.002", "2e-5"}}) {
    r[dx] = run_case("gate-flow", {{"dx", dx}, {"dt", dt}, {"t_end", "0.2"}, {"frame_interval", "0.1"}},
                     std::string("gate-flow-vof-") + dx)["results"];
    INFO(r[dx].dump());
    REQUIRE(r[dx]["vof_reference"] == "gate_flow_vof/vof_cell0.625mm_series.csv");
  }
  for (const char* key : {"vof_surge_front_rmse_m", "vof_gauge_x0.05_rmse_m", "vof_gauge_x0.09_rmse_m"}) {
    INFO(key);
    CHECK(r["0.002"][key].get<double>() < 0.75 * r["0.004"][key].get<double>());
  }
  CHECK(r["0.002"]["vof_surge_front_rmse_m"].get<double>() < 0.045);  // 35.8 mm
  CHECK(r["0.002"]["vof_surge_front_difference_end_m"].get<double>() < 0.0);  // behind, as measured
  CHECK(r["0.002"]["vof_gauge_x0.05_rmse_m"].get<double>() < 0.00125);  // 1.00 mm
  CHECK(r["0.002"]["vof_gauge_x0.09_rmse_m"].get<double>() < 0.0073);  // 5.82 mm
}

TEST_CASE("1 and 2 threads give identical output", "[regression]") {
  const std::vector<std::pair<std::string, std::string>> sets = {{"dx", "0.01"}, {"t_end", "0.05"}, {"frame_interval", "0.05"}};
  run_case("dam-break", sets, "threads-1", 1);
  run_case("dam-break", sets, "threads-2", 2);
  using sphfsi::testing::read_file;
  using sphfsi::testing::run_folder;
  CHECK(read_file(run_folder("threads-1") + "/probes.csv") == read_file(run_folder("threads-2") + "/probes.csv"));
  for (const char* frame : {"/frames/000000.h5", "/frames/000001.h5"}) {
    const std::string one = read_file(run_folder("threads-1") + frame);
    CHECK(!one.empty());
    CHECK(one == read_file(run_folder("threads-2") + frame));
  }
}

TEST_CASE("a diverging run stops with status failed and keeps its frames", "[regression]") {
  int code = 0;
  const auto r = run_case("dam-break", {{"dx", "0.01"}, {"dt", "0.002"}, {"t_end", "0.5"}, {"frame_interval", "0.01"}},
                          "diverge", 0, &code);
  CHECK(code == 3);
  CHECK(r["status"].get<std::string>().rfind("failed: ", 0) == 0);
  CHECK(r["frames"].get<int>() >= 1);
}
