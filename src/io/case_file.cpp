#include "src/io/case_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "src/core/types.hpp"

namespace sphfsi {

CaseFile parse_case_text(const std::string& text, const std::string& source) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(source + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                     ": " + std::string(e.description()));
  }
  CaseFile file;
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    std::string value;
    if (auto s = node.as_string()) value = s->get();
    else if (auto i = node.as_integer()) value = std::to_string(i->get());
    else if (auto f = node.as_floating_point()) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", f->get());
      value = buf;
    } else if (auto b = node.as_boolean()) value = b->get() ? "true" : "false";
    else throw InputError(source + ": " + name + ": only numbers, booleans and strings are allowed");
    if (name == "case") file.case_name = value;
    else file.settings.emplace_back(name, value);
  }
  if (file.case_name.empty()) throw InputError(source + ": missing `case = \"NAME\"`");
  return file;
}

CaseFile read_case_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read case file " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_case_text(text.str(), path);
}

}  // namespace sphfsi
