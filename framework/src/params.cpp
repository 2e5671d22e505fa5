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
// ("cuont" is one edit from "count", not two). Only the last three rows of the matrix are kept
// (the transposition looks two rows back), each as long as the shorter text.
std::size_t editDistance(const std::string& longer, const std::string& shorter) {
  if (longer.size() < shorter.size()) return editDistance(shorter, longer);
  const std::string& a = longer;
  const std::string& b = shorter;
  const std::size_t m = b.size();
  std::vector<std::size_t> before(m + 1), previous(m + 1), current(m + 1);
  for (std::size_t j = 0; j <= m; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[m];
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
  // No name is this long: a longer text is no misspelling of one, and the distance's work grows
  // with the product of the lengths.
  if (key.size() > kMaxHintedNameLength) return "";
  const std::string wanted = lower(key);
  // About one edit in three characters still reads as a misspelling rather than another word.
  const std::size_t limit = std::max<std::size_t>(1, (key.size() + 2) / 3);
  std::string best;
  std::size_t bestDistance = limit + 1;
  for (const std::string& candidate : valid) {
    // The distance is at least the difference of the lengths.
    const std::size_t gap = candidate.size() > key.size() ? candidate.size() - key.size()
                                                          : key.size() - candidate.size();
    if (gap > limit) continue;
    const std::size_t distance = editDistance(wanted, lower(candidate));
    if (distance < bestDistance) {
      best = candidate;
      bestDistance = distance;
    }
  }
  return best;
}

}  // namespace e2coop
