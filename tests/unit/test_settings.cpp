// Typed settings (src/scene/settings.hpp): one bind list declares a struct's parameters with its
// initial values as defaults and reads them back.
#include <catch2/catch.hpp>

#include "app/run_settings.hpp"
#include "cases/common.hpp"
#include "cases/solid_common.hpp"

using namespace sphfsi;

namespace {

struct Example {
  enum class Mode { first, second };
  Real length = 0.5;
  std::optional<Real> spacing;
  RealOrRule step{std::nullopt, "stable"};
  long count = 3;
  bool on = true;
  std::string note = "x";
  Mode mode = Mode::second;
  void bind(ParameterBinding& b) {
    using C = Parameters::Check;
    b.real(length, "length", "m", "a length", C::positive);
    b.real_or_auto(spacing, "spacing", "m", "a spacing");
    b.real_or_rule(step, "step", "s", "a step", C::positive, {"stable"});
    b.integer(count, "count", "a count");
    b.boolean(on, "on", "a switch");
    b.text(note, "note", "a note");
    b.choice(mode, "mode", "a mode", {{"first", Mode::first}, {"second", Mode::second}});
  }
};

}  // namespace

TEST_CASE("settings: the bind list declares the struct's defaults and reads back what was set", "[parameters]") {
  Parameters p;
  declare_settings<Example>(p);
  const nlohmann::json defaults = p.to_json();
  CHECK(defaults["length"] == 0.5);
  CHECK(defaults["spacing"] == "auto");
  CHECK(defaults["step"] == "stable");
  CHECK(defaults["count"] == 3);
  CHECK(defaults["on"] == true);
  CHECK(defaults["mode"] == "second");
  const Example unchanged = read_settings<Example>(p);
  CHECK(unchanged.step.rule == "stable");
  CHECK_FALSE(unchanged.step.value);
  CHECK(unchanged.mode == Example::Mode::second);

  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"length", "0.25"}, {"spacing", "0.001"}, {"step", "2e-6"}, {"count", "7"}, {"on", "false"},
           {"note", "y"}, {"mode", "first"}})
    p.set(k, v, "test");
  const Example e = read_settings<Example>(p);
  CHECK(e.length == 0.25);
  CHECK(e.spacing == 0.001);
  CHECK(e.step.value == 2e-6);
  CHECK(e.step.rule.empty());
  CHECK(e.count == 7);
  CHECK_FALSE(e.on);
  CHECK(e.note == "y");
  CHECK(e.mode == Example::Mode::first);
  CHECK_THROWS_AS(p.set("mode", "third", "test"), InputError);
}

TEST_CASE("settings: a case's own defaults reach its typed settings", "[parameters]") {
  // The elastic gate overrides dx and dt of the common settings and sets its rubber.
  const Parameters p = case_parameters(find_case("elastic-gate"));
  CHECK(read_settings<SphSettings>(p).dx == 0.001);
  CHECK(read_settings<TimeSteppingSettings>(p).dt == 5e-6);
  CHECK(read_settings<TimeSteppingSettings>(p).substeps == 0);
  const SolidSettings solid = read_settings<SolidSettings>(p);
  CHECK(solid.rho_solid == 1100.0);
  CHECK(solid.bulk_modulus == 2e7);
  CHECK(solid.shear_modulus == 4.27e6);
  // The plates' material and their zero gravity.
  const Parameters plate = case_parameters(find_case("oscillating-plate"));
  CHECK(read_settings<SolidSettings>(plate).bulk_modulus == 3.25e6);
  CHECK(read_settings<SphSettings>(plate).gravity == 0.0);
  CHECK(read_settings<FluidSettings>(plate).initial_pressure == FluidSettings::InitialPressure::zero);
}
