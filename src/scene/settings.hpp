#pragma once
// A module's settings as a typed struct. The struct's `bind` names each field once, with its
// parameter name, unit, description and check; the same list declares the parameters (the
// fields' initial values are the defaults) and reads them back, so a quantity has one name from
// the TOML key through the struct to run.json (Parameters::to_json).
//
//   struct FluidSettings {
//     Real rho0 = 1000.0;
//     void bind(ParameterBinding& b) { b.real(rho0, "rho0", "kg/m^3", "fluid rest density", Check::positive); }
//   };
//   declare_settings<FluidSettings>(p);                  // a case's declare
//   const auto fluid = read_settings<FluidSettings>(p);  // its build
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/scene/parameters.hpp"

namespace sphfsi {

/// A number, "auto" or one of a parameter's further words (e.g. barrier_dt = stable).
struct RealOrRule {
  std::optional<Real> value;  // the number; empty for a word
  std::string rule;           // "auto" or the word; empty for a number
};

class ParameterBinding {
 public:
  using Check = Parameters::Check;
  static ParameterBinding declaring(Parameters& p) { return ParameterBinding(&p, p); }
  static ParameterBinding reading(const Parameters& p) { return ParameterBinding(nullptr, p); }

  void real(Real& v, const std::string& name, const std::string& unit, const std::string& description,
            Check check = Check::any) {
    if (declare_) declare_->real(name, v, unit, description, check);
    else v = read_.get_real(name);
  }
  /// "auto" (empty) or a number.
  void real_or_auto(std::optional<Real>& v, const std::string& name, const std::string& unit,
                    const std::string& description, Check check = Check::positive) {
    if (declare_) declare_->real_or_auto(name, v, unit, description, check);
    else v = read_.get_real_or_auto(name);
  }
  /// "auto", one of `words` or a number; the default is v.value, or the word v.rule.
  void real_or_rule(RealOrRule& v, const std::string& name, const std::string& unit, const std::string& description,
                    Check check, std::vector<std::string> words) {
    if (declare_) {
      declare_->real_or_auto(name, v.value, unit, description, check, std::move(words));
      if (!v.value && v.rule != "auto") declare_->set_default(name, v.rule);
    } else {
      v.value = read_.get_real_or_auto(name);
      v.rule = read_.get_word(name);
    }
  }
  template <class Integer>
  void integer(Integer& v, const std::string& name, const std::string& description, Check check = Check::positive) {
    if (declare_) declare_->integer(name, long(v), description, check);
    else v = Integer(read_.get_integer(name));
  }
  void boolean(bool& v, const std::string& name, const std::string& description) {
    if (declare_) declare_->boolean(name, v, description);
    else v = read_.get_bool(name);
  }
  /// Free text (choices empty) or one of `choices`.
  void text(std::string& v, const std::string& name, const std::string& description,
            std::vector<std::string> choices = {}) {
    if (declare_) declare_->text(name, v, description, std::move(choices));
    else v = read_.get_text(name);
  }
  /// One of named values, e.g. {{"continuity", Density::continuity}, {"summation", ...}}.
  template <class E>
  void choice(E& v, const std::string& name, const std::string& description,
              const std::vector<std::pair<std::string, E>>& options) {
    if (declare_) {
      std::vector<std::string> names;
      std::string current;
      for (const auto& [n, e] : options) {
        names.push_back(n);
        if (e == v) current = n;
      }
      declare_->text(name, current, description, std::move(names));
    } else {
      for (const auto& [n, e] : options)
        if (n == read_.get_text(name)) v = e;
    }
  }

 private:
  ParameterBinding(Parameters* declare, const Parameters& read) : declare_(declare), read_(read) {}
  Parameters* declare_;
  const Parameters& read_;
};

/// Declares the parameters of S; `defaults` gives their default values.
template <class S> void declare_settings(Parameters& p, S defaults = {}) {
  auto b = ParameterBinding::declaring(p);
  defaults.bind(b);
}

/// S read from the parameters (each value already checked when it was set).
template <class S> S read_settings(const Parameters& p) {
  S s;
  auto b = ParameterBinding::reading(p);
  s.bind(b);
  return s;
}

}  // namespace sphfsi
