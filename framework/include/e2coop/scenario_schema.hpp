#pragma once
// The scenario schema, declared once: every key a scenario file may hold, with its type, default,
// valid range (or allowed values), unit and meaning, and the field of `Scenario` it fills. The
// loader (its key tables, the values it reads, their bounds and defaults), the `--set` key check,
// scenarioKeys() and the key table of docs/scenario.md (scenarioKeysMarkdown()) all derive from
// this one table (framework/src/scenario_schema.cpp). Rules that relate two keys (max_time >
// time_step, avoid_distance <= detection_range, ...) are checked by the loader; the table carries
// their text for the docs (`rule`).

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "e2coop/scenario.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

/// The range of every position of a scenario (each coordinate, m): [-this, this].
constexpr double kMaxScenarioPosition = 1e7;

enum class ScenarioKeyType {
  Text,         ///< a non-empty text
  Choice,       ///< one text of `choices`
  Integer,      ///< an integer within [min, max]
  Number,       ///< a finite number within the range
  Angle,        ///< a finite number of degrees within the range, kept in radians
  Probability,  ///< a number in [min, max) read as a probability
  Point,        ///< [x, y], finite
  Vector3,      ///< [x, y, z], each within the range
  PointList,    ///< a list of [x, y]
  Section,      ///< a map of further keys ("swarm", "sensing", ...)
  List,         ///< a list of maps of further keys ("obstacles", "static_obstacles")
};

/// Where a key's value lives in a Scenario (for list keys, in entry `index` of the list).
using ScenarioField =
    std::variant<std::string*, int*, double*, Vec2*, Eigen::Vector3d*, std::vector<Vec2>*>;
/// A key's default in the file's own unit (degrees for an Angle); monostate: none (see
/// `defaultText`).
using ScenarioValue = std::variant<std::monostate, std::string, int, double, Vec2, Eigen::Vector3d,
                                   std::vector<Vec2>>;

struct ScenarioKeySpec {
  /// The key's path as `--set` takes it, list entries written [i]: "swarm.radius",
  /// "obstacles[i].speed"; a section is its own key ("swarm", "obstacles").
  std::string path;
  ScenarioKeyType type = ScenarioKeyType::Number;
  /// The valid range of a number (of each element of a Vector3; of an Integer, inclusive).
  double min = -std::numeric_limits<double>::infinity();
  bool minOpen = false;  ///< true: > min, false: >= min
  double max = std::numeric_limits<double>::infinity();
  bool maxOpen = false;              ///< true: < max, false: <= max
  std::vector<std::string> choices;  ///< the allowed values of a Choice
  ScenarioValue value;               ///< the default (applied by the loader when the key is absent)
  std::string defaultText;           ///< the docs' default when `value` is none or derived
  std::string unit;                  ///< "m", "s", "deg", "m/s", ... ("" for none)
  std::string meaning;               ///< one line
  std::string rule;                  ///< cross-key rules the loader checks, as the docs state them
  /// The key is valid only when its sibling `onlyKey` is one of `onlyValues` (swarm.radius only
  /// with formation: circle, static_obstacles[i].size only with type: box).
  std::string onlyKey;
  std::vector<std::string> onlyValues;
  /// A Point (or PointList) that may also be given [x, y, z]: the sibling key the z fills
  /// ("altitude" for swarm.center); empty: [x, y] only.
  std::string zKey;
  /// Valid only in a 3-D scenario: giving it makes the scenario 3-D (`dimensions`).
  bool threeD = false;
  /// The field the loader fills (empty for sections and for keys the loader converts itself:
  /// obstacles[i].velocity, static_obstacles[i].type).
  std::function<ScenarioField(Scenario&, std::size_t index)> field;

  bool hasMin() const { return min > -std::numeric_limits<double>::infinity(); }
  bool hasMax() const { return max < std::numeric_limits<double>::infinity(); }
  bool isSection() const {
    return type == ScenarioKeyType::Section || type == ScenarioKeyType::List;
  }
  /// The section this key belongs to ("" for the top level, "swarm", "obstacles[i]") and its
  /// name within it ("radius").
  std::string parent() const;
  std::string name() const;
};

/// Every scenario key, in the order of the file's levels (top level, then each section's keys).
const std::vector<ScenarioKeySpec>& scenarioSchema();

/// The key at `path` ("swarm.radius", "obstacles[i].speed"), or nullptr.
const ScenarioKeySpec* findScenarioKey(const std::string& path);

/// The keys directly in section `parent` ("" for the top level, "swarm", "obstacles[i]").
std::vector<const ScenarioKeySpec*> scenarioSectionKeys(const std::string& parent);

/// Docs texts of one key, as the generated table shows them.
std::string scenarioKeyTypeText(const ScenarioKeySpec& key);
std::string scenarioKeyDefaultText(const ScenarioKeySpec& key);
std::string scenarioKeyValidText(const ScenarioKeySpec& key);

}  // namespace e2coop
