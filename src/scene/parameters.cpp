#include "src/scene/parameters.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace sphfsi {
namespace {

std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || !std::isfinite(v)) return std::nullopt;
  return v;
}

const char* check_text(Parameters::Check c) {
  switch (c) {
    case Parameters::Check::positive: return "greater than zero";
    case Parameters::Check::non_negative: return "zero or more";
    case Parameters::Check::unit_interval: return "between 0 and 1";
    default: return "";
  }
}

bool passes(Parameters::Check c, double v) {
  switch (c) {
    case Parameters::Check::positive: return v > 0.0;
    case Parameters::Check::non_negative: return v >= 0.0;
    case Parameters::Check::unit_interval: return v >= 0.0 && v <= 1.0;
    default: return true;
  }
}

}  // namespace

Parameters::Entry& Parameters::declare(Entry e) {
  auto it = index_.find(e.name);
  if (it != index_.end()) {
    entries_[it->second] = std::move(e);
    return entries_[it->second];
  }
  index_[e.name] = entries_.size();
  entries_.push_back(std::move(e));
  return entries_.back();
}

void Parameters::real(const std::string& name, double value, const std::string& unit,
                      const std::string& description, Check check) {
  declare({name, description, unit, Type::real, check, {}, value, ""});
}
void Parameters::real_or_auto(const std::string& name, std::optional<double> value,
                              const std::string& unit, const std::string& description, Check check,
                              std::vector<std::string> words) {
  declare({name, description, unit, Type::real_or_auto, check, std::move(words), value.value_or(0.0),
           value ? "" : "auto"});
}
void Parameters::integer(const std::string& name, long value, const std::string& description,
                         Check check) {
  declare({name, description, "", Type::integer, check, {}, double(value), ""});
}
void Parameters::boolean(const std::string& name, bool value, const std::string& description) {
  declare({name, description, "", Type::boolean, Check::any, {}, value ? 1.0 : 0.0, ""});
}
void Parameters::text(const std::string& name, const std::string& value,
                      const std::string& description, std::vector<std::string> choices) {
  declare({name, description, "", Type::text, Check::any, std::move(choices), 0.0, value});
}

void Parameters::set_default(const std::string& name, const std::string& value) {
  set(name, value, "default");
}

const Parameters::Entry& Parameters::entry(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) throw std::logic_error("undeclared parameter '" + name + "'");
  return entries_[it->second];
}

void Parameters::set(const std::string& name, const std::string& value, const std::string& source) {
  auto it = index_.find(name);
  if (it == index_.end()) {
    std::ostringstream msg;
    msg << source << ": unknown parameter '" << name << "' (known:";
    for (const auto& e : entries_) msg << ' ' << e.name;
    msg << ')';
    throw InputError(msg.str());
  }
  Entry& e = entries_[it->second];
  auto fail = [&](const std::string& why) {
    throw InputError(source + ": " + name + " = '" + value + "': " + why);
  };
  switch (e.type) {
    case Type::real:
    case Type::real_or_auto: {
      if (e.type == Type::real_or_auto &&
          (value == "auto" || std::find(e.choices.begin(), e.choices.end(), value) != e.choices.end())) {
        e.text = value;
        break;
      }
      auto v = parse_number(value);
      if (!v) {
        std::string words = "'auto'";
        for (const auto& w : e.choices) words += ", '" + w + "'";
        fail(e.type == Type::real ? "not a number" : "not a number or " + words);
      }
      if (!passes(e.check, *v)) fail(std::string("must be ") + check_text(e.check));
      e.number = *v;
      e.text.clear();
      break;
    }
    case Type::integer: {
      auto v = parse_number(value);
      if (!v || std::floor(*v) != *v || std::abs(*v) > 1e15) fail("not an integer");
      if (!passes(e.check, *v)) fail(std::string("must be ") + check_text(e.check));
      e.number = *v;
      break;
    }
    case Type::boolean:
      if (value == "true" || value == "1") e.number = 1.0;
      else if (value == "false" || value == "0") e.number = 0.0;
      else fail("not true or false");
      break;
    case Type::text:
      if (!e.choices.empty() &&
          std::find(e.choices.begin(), e.choices.end(), value) == e.choices.end()) {
        std::string list;
        for (const auto& c : e.choices) list += (list.empty() ? "" : ", ") + c;
        fail("must be one of " + list);
      }
      e.text = value;
      break;
  }
}

void Parameters::set_from_json(const nlohmann::json& values, const std::string& source) {
  for (const auto& [name, v] : values.items()) {
    // Numbers as JSON writes them (shortest text that reads back to the same double).
    const std::string text = v.is_string() ? v.get<std::string>() : v.is_boolean() ? (v.get<bool>() ? "true" : "false") : v.dump();
    set(name, text, source);
  }
}

double Parameters::get_real(const std::string& name) const { return entry(name).number; }
std::optional<double> Parameters::get_real_or_auto(const std::string& name) const {
  const Entry& e = entry(name);
  if (!e.text.empty()) return std::nullopt;
  return e.number;
}
long Parameters::get_integer(const std::string& name) const { return long(entry(name).number); }
bool Parameters::get_bool(const std::string& name) const { return entry(name).number != 0.0; }
const std::string& Parameters::get_text(const std::string& name) const { return entry(name).text; }

std::string Parameters::value_string(const Entry& e) const {
  switch (e.type) {
    case Type::real_or_auto:
      if (!e.text.empty()) return e.text;
      [[fallthrough]];
    case Type::real: {
      // The shortest text that reads back as the same double: 0.2, not 0.20000000000000001.
      char text[32];
      return std::string(text, std::to_chars(text, text + sizeof text, e.number).ptr);
    }
    case Type::integer: return std::to_string(long(e.number));
    case Type::boolean: return e.number != 0.0 ? "true" : "false";
    case Type::text: return e.text;
  }
  return "";
}

nlohmann::json Parameters::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries_) {
    switch (e.type) {
      case Type::real_or_auto:
        if (!e.text.empty()) { j[e.name] = e.text; break; }
        [[fallthrough]];
      case Type::real: j[e.name] = e.number; break;
      case Type::integer: j[e.name] = long(e.number); break;
      case Type::boolean: j[e.name] = e.number != 0.0; break;
      case Type::text: j[e.name] = e.text; break;
    }
  }
  return j;
}

}  // namespace sphfsi
