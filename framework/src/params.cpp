#include "e2coop/params.hpp"

#include <algorithm>
#include <cstdio>

namespace e2coop {
namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string ParamSpec::rangeString() const {
  if (integer) return number(min) + ":" + number(max);
  // OMPL reads "min:step:max"; a hundredth of the span is a useful sweep step for the GUI.
  return number(min) + ":" + number((max - min) / 100.0) + ":" + number(max);
}

std::string ParamSpec::format(double value) const {
  return integer ? std::to_string(std::lround(value)) : number(value);
}

void checkParamValue(const ParamSpec& spec, double value) {
  if (!std::isfinite(value) || value < spec.min || value > spec.max) {
    throw std::out_of_range("parameter '" + spec.name + "': expected " +
                            (spec.integer ? "an integer" : "a number") + " in [" +
                            spec.format(spec.min) + ", " + spec.format(spec.max) + "], got " +
                            number(value));
  }
  if (spec.integer && value != std::round(value)) {
    throw std::out_of_range("parameter '" + spec.name + "': expected an integer, got " +
                            number(value));
  }
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

}  // namespace e2coop
