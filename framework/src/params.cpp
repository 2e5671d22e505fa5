#include "e2coop/params.hpp"

#include <cstdio>

#include "yaml_paths.hpp"

namespace e2coop {
namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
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
  return detail::nearestKey(name, candidates);
}

}  // namespace e2coop
