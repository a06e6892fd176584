#pragma once
// TOML case files:
//   case = "dam-break"          # a built-in case
//   dx = 0.002                  # any of its parameters, by name
//   integrator = "erk:ARKODE_DORMAND_PRINCE_7_4_5"
#include <string>
#include <utility>
#include <toml++/toml.h>
#include <vector>

namespace sphfsi {

/// Parses TOML text; a syntax error becomes an InputError naming source:line:column.
toml::table parse_toml(const std::string& text, const std::string& source);
/// A number, boolean or string as the text `--set` would take; InputError otherwise.
std::string toml_value_text(const toml::node& node, const std::string& where);
/// The whole file; InputError if it cannot be read.
std::string read_text_file(const std::string& path);

/// `key=value` (a --set argument) split at the first '='; InputError without a key or '='.
std::pair<std::string, std::string> parse_setting(const std::string& setting);

struct CaseFile {
  std::string case_name;
  std::vector<std::pair<std::string, std::string>> settings;  // key, value as text
};

/// Throws InputError (with file and line) on a syntax error, a missing `case` or a value that
/// is not a number, boolean or string.
CaseFile read_case_file(const std::string& path);
CaseFile parse_case_text(const std::string& text, const std::string& source);

}  // namespace sphfsi
