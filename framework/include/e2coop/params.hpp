#pragma once
// Typed, ranged parameters declared once (name, default, range, one-line meaning), in the manner of
// OMPL's declareParam: a planner core lists its parameters in one ParamTable; configuration files,
// `--set planner.X=V`, `e2coop planners` and OMPL's ParamSet all read that table.

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace e2coop {

struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  double min = 0.0;
  double max = 0.0;
  bool integer = false;
  std::string meaning;

  /// OMPL's range string "min:max" (integers) or "min:step:max" (reals).
  std::string rangeString() const;
  /// Formats a value of this parameter for people (integers without a decimal point).
  std::string format(double value) const;
};

/// Throws std::out_of_range with a one-line message when `value` is not valid for `spec`.
void checkParamValue(const ParamSpec& spec, double value);

/// The longest name nearestName looks a hint up for.
constexpr std::size_t kMaxHintedNameLength = 200;

/// Closest name by edit distance, for "did you mean" hints ("" when nothing is close, and for a
/// name longer than kMaxHintedNameLength). Memory is linear in the shorter name.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

template <class P>
class ParamTable {
 public:
  ParamTable& add(const char* name, double P::*member, double default_value, double min, double max,
                  const char* meaning) {
    entries_.push_back({{name, default_value, min, max, false, meaning},
                        [member](P& p, double v) { p.*member = v; },
                        [member](const P& p) { return p.*member; }});
    specs_.push_back(entries_.back().spec);
    return *this;
  }
  ParamTable& add(const char* name, int P::*member, int default_value, int min, int max,
                  const char* meaning) {
    entries_.push_back({{name, double(default_value), double(min), double(max), true, meaning},
                        [member](P& p, double v) { p.*member = static_cast<int>(std::lround(v)); },
                        [member](const P& p) { return double(p.*member); }});
    specs_.push_back(entries_.back().spec);
    return *this;
  }

  P defaults() const {
    P p{};
    for (const auto& e : entries_) e.set(p, e.spec.default_value);
    return p;
  }
  /// Throws std::invalid_argument for an unknown name, std::out_of_range for a bad value.
  void set(P& p, const std::string& name, double value) const {
    const Entry& e = find(name);
    checkParamValue(e.spec, value);
    e.set(p, value);
  }
  double get(const P& p, const std::string& name) const { return find(name).get(p); }
  bool has(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.spec.name == name) return true;
    return false;
  }
  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  struct Entry {
    ParamSpec spec;
    std::function<void(P&, double)> set;
    std::function<double(const P&)> get;
  };
  const Entry& find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.spec.name == name) return e;
    std::vector<std::string> names;
    for (const auto& e : entries_) names.push_back(e.spec.name);
    const std::string hint = nearestName(name, names);
    throw std::invalid_argument("unknown parameter '" + name + "'" +
                                (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  std::vector<Entry> entries_;
  std::vector<ParamSpec> specs_;
};

}  // namespace e2coop
