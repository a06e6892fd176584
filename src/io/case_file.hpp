#pragma once
// TOML case files:
//   case = "dam-break"          # a built-in case
//   dx = 0.002                  # any of its parameters, by name
//   integrator = "erk:ARKODE_DORMAND_PRINCE_7_4_5"
#include <string>
#include <utility>
#include <vector>

namespace sphfsi {

struct CaseFile {
  std::string case_name;
  std::vector<std::pair<std::string, std::string>> settings;  // key, value as text
};

/// Throws InputError (with file and line) on a syntax error, a missing `case` or a value that
/// is not a number, boolean or string.
CaseFile read_case_file(const std::string& path);
CaseFile parse_case_text(const std::string& text, const std::string& source);

}  // namespace sphfsi
