#include "src/io/case_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "src/core/types.hpp"

namespace sphfsi {

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(source + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                     ": " + std::string(e.description()));
  }
}

std::string toml_value_text(const toml::node& node, const std::string& where) {
  if (auto s = node.as_string()) return s->get();
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto f = node.as_floating_point()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", f->get());
    return buf;
  }
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  throw InputError(where + ": only numbers, booleans and strings are allowed");
}

std::pair<std::string, std::string> parse_setting(const std::string& s) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + s + ": expected key=value");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

CaseFile parse_case_text(const std::string& text, const std::string& source) {
  const toml::table table = parse_toml(text, source);
  CaseFile file;
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    const std::string value = toml_value_text(node, source + ": " + name);
    if (name == "case") file.case_name = value;
    else file.settings.emplace_back(name, value);
  }
  if (file.case_name.empty()) throw InputError(source + ": missing `case = \"NAME\"`");
  return file;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

CaseFile read_case_file(const std::string& path) { return parse_case_text(read_text_file(path), path); }

}  // namespace sphfsi
