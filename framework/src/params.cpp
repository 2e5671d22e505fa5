#include "e2coop/params.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace e2coop {
namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions, the commonest typo
// ("cuont" is one edit from "count", not two).
std::size_t editDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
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

std::string nearestName(const std::string& key, const std::vector<std::string>& valid) {
  const std::string wanted = lower(key);
  // About one edit in three characters still reads as a misspelling rather than another word.
  const std::size_t limit = std::max<std::size_t>(1, (key.size() + 2) / 3);
  std::string best;
  std::size_t bestDistance = limit + 1;
  for (const std::string& candidate : valid) {
    const std::size_t distance = editDistance(wanted, lower(candidate));
    if (distance < bestDistance) {
      best = candidate;
      bestDistance = distance;
    }
  }
  return best;
}

}  // namespace e2coop
