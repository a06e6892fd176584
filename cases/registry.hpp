#pragma once
// The built-in cases (scenes). Each case declares its parameters, builds its scene in 2D (and
// 3D where it supports it) and computes its headline results from the probe history. All the
// parameters of a run of a case: case_parameters (app/run_settings.hpp).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/io/probes_csv.hpp"
#include "src/scene/parameters.hpp"
#include "src/scene/scene.hpp"

namespace sphfsi {

struct CaseInfo {
  std::string name;
  std::string description;
  std::function<void(Parameters&)> declare;  // adds/overrides the case's parameters
  std::function<Scene<2>(const Parameters&)> build_2d;
  std::function<Scene<3>(const Parameters&)> build_3d;  // empty: 2D only
  std::function<nlohmann::json(const ProbeTable&, const Parameters&)> results;
};

const std::vector<CaseInfo>& all_cases();
/// Throws InputError naming the known cases.
const CaseInfo& find_case(const std::string& name);

}  // namespace sphfsi
