#pragma once
// A case's parameters: typed, with defaults, units and checks. Case files and --set key=value
// fill them; unknown keys, wrong types and impossible values are InputErrors naming the key.
// Declared and read through the settings structs of each module (src/scene/settings.hpp).
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "src/core/types.hpp"

namespace sphfsi {

class Parameters {
 public:
  enum class Type { real, real_or_auto, integer, boolean, text };
  enum class Check { any, positive, non_negative, unit_interval };

  struct Entry {
    std::string name, description, unit;
    Type type;
    Check check = Check::any;
    std::vector<std::string> choices;  // text: allowed values (empty = any); real_or_auto: its words
    // Current value: a number (real, integer, boolean) or text ("auto" or a word for real_or_auto).
    double number = 0.0;
    std::string text;
  };

  void real(const std::string& name, double value, const std::string& unit,
            const std::string& description, Check check = Check::any);
  /// "auto" or a number; an empty default (std::nullopt) declares the default "auto". `words`
  /// are further rules a value may name instead of a number (get_word tells which).
  void real_or_auto(const std::string& name, std::optional<double> value, const std::string& unit,
                    const std::string& description, Check check = Check::positive,
                    std::vector<std::string> words = {});
  void integer(const std::string& name, long value, const std::string& description,
               Check check = Check::positive);
  void boolean(const std::string& name, bool value, const std::string& description);
  void text(const std::string& name, const std::string& value, const std::string& description,
            std::vector<std::string> choices = {});
  /// Changes a declared default (a case overriding a common parameter).
  void set_default(const std::string& name, const std::string& value);

  /// Sets from the textual form (as in --set key=value); `source` names where it came from.
  void set(const std::string& name, const std::string& value, const std::string& source);
  bool has(const std::string& name) const { return index_.count(name) > 0; }
  /// Sets every key of a record written by to_json() (a resumed run's parameters).
  void set_from_json(const nlohmann::json& values, const std::string& source);

  const std::vector<Entry>& entries() const { return entries_; }
  nlohmann::json to_json() const;
  std::string value_string(const Entry& e) const;

 private:
  // Values are read into typed settings structs (src/scene/settings.hpp), not looked up by name.
  friend class ParameterBinding;
  double get_real(const std::string& name) const;
  std::optional<double> get_real_or_auto(const std::string& name) const;
  long get_integer(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  const std::string& get_text(const std::string& name) const;
  /// A real_or_auto parameter's word ("auto" or one of its words), or "" when it is a number.
  const std::string& get_word(const std::string& name) const { return entry(name).text; }

  Entry& declare(Entry e);
  const Entry& entry(const std::string& name) const;
  std::vector<Entry> entries_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace sphfsi
