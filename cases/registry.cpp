#include "cases/registry.hpp"

namespace sphfsi {

CaseInfo hydrostatic_tank_case();
CaseInfo dam_break_case();
CaseInfo gate_flow_case();
CaseInfo oscillating_plate_case();
CaseInfo plate_under_load_case();
CaseInfo elastic_gate_case();

const std::vector<CaseInfo>& all_cases() {
  static const std::vector<CaseInfo> cases = {hydrostatic_tank_case(), dam_break_case(), gate_flow_case(),
                                               oscillating_plate_case(), plate_under_load_case(),
                                               elastic_gate_case()};
  return cases;
}

const CaseInfo& find_case(const std::string& name) {
  for (const auto& c : all_cases())
    if (c.name == name) return c;
  std::string known;
  for (const auto& c : all_cases()) known += (known.empty() ? "" : ", ") + c.name;
  throw InputError("unknown case '" + name + "' (built-in cases: " + known + ")");
}

}  // namespace sphfsi
