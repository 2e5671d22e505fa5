// The scenario file (INTERFACES.md, "Scenario file"): YAML text -> tree -> `--set` overrides
// applied to the tree -> every key checked and converted. Validating the tree after the overrides
// means an override is held to exactly the rules of the file. The keys, their types, defaults and
// ranges come from the scenario schema (scenario_schema.cpp); this file holds the order in which
// the sections are read and the rules that relate one key to another.

#include "e2coop/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>

#include "e2coop/errors.hpp"
#include "e2coop/scenario_schema.hpp"
#include "yaml_paths.hpp"

namespace e2coop {

namespace {

using detail::childPath;

// The file name InputError carries for a problem in an override rather than in the file.
const char* const kSetFile = "--set";

constexpr double kPi = 3.14159265358979323846;
double degToRad(double deg) {
  return deg * kPi / 180.0;
}
double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}

// ---- Key tables, from the schema ----------------------------------------------------------------

// The declared key at `path`; every path the loader names is declared (a test parses each).
const ScenarioKeySpec& declared(const std::string& path) {
  const ScenarioKeySpec* key = findScenarioKey(path);
  if (key == nullptr) throw std::logic_error("scenario key not declared: " + path);
  return *key;
}

// The valid keys of one map level ("" the top level, "swarm", "obstacles[i]"); with `only` set,
// the keys valid when the sibling only.first has the value only.second (a static obstacle's type).
std::vector<std::string> levelKeys(const std::string& level,
                                   const std::pair<std::string, std::string>& only = {}) {
  std::vector<std::string> keys;
  for (const ScenarioKeySpec* k : scenarioSectionKeys(level)) {
    const bool valid =
        only.first.empty() || k->onlyKey.empty() ||
        (k->onlyKey == only.first && std::find(k->onlyValues.begin(), k->onlyValues.end(),
                                               only.second) != k->onlyValues.end());
    if (valid) keys.push_back(k->name());
  }
  return keys;
}

// The same tables by level path with list indices written "[]", for `--set` to reject unknown
// keys before touching the tree.
const detail::Schema& overrideSchema() {
  static const detail::Schema schema = [] {
    detail::Schema levels{{"", levelKeys("")}};
    for (const ScenarioKeySpec& k : scenarioSchema()) {
      if (!k.isSection()) continue;
      const std::string level = k.type == ScenarioKeyType::List ? k.path + "[i]" : k.path;
      levels[k.type == ScenarioKeyType::List ? k.path + "[]" : k.path] = levelKeys(level);
    }
    return levels;
  }();
  return schema;
}

// The most entries of a list (obstacles, static_obstacles): the world and every simulation step
// allocate in proportion to them.
constexpr std::size_t kMaxScenarioListLength = 10000;

// ---- Converting one value -------------------------------------------------------------------

using detail::formatNumber;

// The bounds of a number: a lower one (none, >= min or > min) and an upper one (none, <= max or
// < max).
struct Bound {
  double min = -std::numeric_limits<double>::infinity();
  bool open = false;
  double max = std::numeric_limits<double>::infinity();
  bool maxOpen = false;
  bool holds(double v) const { return open ? v > min : v >= min; }
  bool holdsMax(double v) const { return maxOpen ? v < max : v <= max; }
};
const Bound kUnbounded{};
Bound lowerBound(const ScenarioKeySpec& k) {
  return {k.min, k.minOpen, k.max, k.maxOpen};
}

// "[0, 1)", the interval of a number with both bounds ("<= 1000" with an upper one only).
std::string intervalText(Bound b) {
  if (!std::isfinite(b.min)) return (b.maxOpen ? "< " : "<= ") + formatNumber(b.max);
  return std::string(b.open ? "(" : "[") + formatNumber(b.min) + ", " + formatNumber(b.max) +
         (b.maxOpen ? ")" : "]");
}

std::string boundText(const Bound& bound) {
  if (!std::isfinite(bound.min)) return "a finite number";
  return std::string("a finite number ") + (bound.open ? "> " : ">= ") + formatNumber(bound.min);
}

// "[0, 1)", the interval of a key with both bounds.
std::string intervalText(const ScenarioKeySpec& k) {
  return std::string(k.minOpen ? "(" : "[") + formatNumber(k.min) + ", " + formatNumber(k.max) +
         (k.maxOpen ? ")" : "]");
}

// YAML's .nan and .inf convert to doubles; no quantity of a scenario may be either.
double toNumber(const YAML::Node& node, const std::string& path, const std::string& file,
                const Bound& bound) {
  double value = 0.0;
  const bool ok =
      YAML::convert<double>::decode(node, value) && std::isfinite(value) && bound.holds(value);
  if (!ok)
    throw InputError(file, path,
                     "expected " + boundText(bound) + ", got " + detail::describe(node));
  // The physical range (speeds, positions, sizes): a value beyond it would overflow in flight.
  if (!bound.holdsMax(value))
    throw InputError(file, path,
                     "expected a number in " + intervalText(bound) + ", got " + formatNumber(value));
  return value;
}

template <int N>
Eigen::Matrix<double, N, 1> toVector(const YAML::Node& node, const std::string& path,
                                     const std::string& file, const char* form, const Bound& bound) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
    throw InputError(file, path,
                     std::string("expected ") + form + " (" + std::to_string(N) +
                         " numbers), got " + detail::describe(node));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i)
    v[i] = toNumber(node[i], childPath(path, static_cast<std::size_t>(i)), file, bound);
  return v;
}

// "expected one of a, b, got 'x' (did you mean 'a'?)" for a text that must be one of `choices`.
std::string notOneOf(const YAML::Node& node, const std::vector<std::string>& choices) {
  const std::string nearest =
      node.IsDefined() && node.IsScalar() ? detail::nearestKey(node.Scalar(), choices) : "";
  return "expected one of " + detail::joinList(choices) + ", got " + detail::describe(node) +
         (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)");
}

// A key's default into its field (angles are declared in degrees and kept in radians).
void assignDefault(const ScenarioKeySpec& k, Scenario& sc, std::size_t index) {
  if (!k.field || std::holds_alternative<std::monostate>(k.value)) return;
  std::visit(
      [&](auto* field) {
        using T = std::remove_pointer_t<decltype(field)>;
        *field = std::get<T>(k.value);
        if constexpr (std::is_same_v<T, double>) {
          if (k.type == ScenarioKeyType::Angle) *field = degToRad(*field);
        }
      },
      k.field(sc, index));
}

// Every declared default of one level ("" with every section that is not a list entry).
void assignDefaults(const std::string& level, Scenario& sc, std::size_t index) {
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    const std::string parent = k.parent();
    const bool inLevel = level.empty() ? parent.find('[') == std::string::npos : parent == level;
    if (inLevel) assignDefault(k, sc, index);
  }
}

// Reads the values of one map level: its keys are checked against the level's table on
// construction, and each read leaves the default in place when the key is absent.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string& file,
            const std::vector<std::string>& keys)
      : node_(node), path_(std::move(path)), file_(file) {
    detail::checkKeys(node_, keys, file_, path_);
  }

  // A lookup of a missing key yields an invalid node whose type queries throw: test IsDefined
  // first.
  bool has(const std::string& key) const {
    return node_.IsDefined() && node_.IsMap() && node_[key].IsDefined();
  }
  YAML::Node at(const std::string& key) const { return node_[key]; }
  std::string path(const std::string& key) const { return childPath(path_, key); }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw InputError(file_, key.empty() ? path_ : path(key), expected);
  }

  /// The declared key `k` into its field in `sc` (list entry `index`), checked by its type and
  /// range. A PointList is read by its section (swarm.members).
  void read(const ScenarioKeySpec& k, Scenario& sc, std::size_t index = 0) const {
    const std::string key = k.name();
    if (!has(key) || !k.field) return;
    const ScenarioField field = k.field(sc, index);
    const YAML::Node node = at(key);
    switch (k.type) {
      case ScenarioKeyType::Text:
      case ScenarioKeyType::Choice: {
        if (!node.IsScalar() || node.Scalar().empty()) {
          fail(key, "expected a non-empty text, got " + detail::describe(node));
        }
        if (k.type == ScenarioKeyType::Choice &&
            std::find(k.choices.begin(), k.choices.end(), node.Scalar()) == k.choices.end()) {
          fail(key, notOneOf(node, k.choices));
        }
        *std::get<std::string*>(field) = node.Scalar();
        return;
      }
      case ScenarioKeyType::Integer: {
        int value = 0;
        if (!YAML::convert<int>::decode(node, value) || value < k.min || value > k.max) {
          fail(key, "expected an integer in [" + std::to_string(static_cast<int>(k.min)) + ", " +
                        std::to_string(static_cast<int>(k.max)) + "], got " +
                        detail::describe(node));
        }
        *std::get<int*>(field) = value;
        return;
      }
      case ScenarioKeyType::Number:
      case ScenarioKeyType::Angle: {
        const double value = toNumber(node, path(key), file_, lowerBound(k));
        if (k.hasMax() && !(k.maxOpen ? value < k.max : value <= k.max)) {
          fail(key, "expected a number in " + intervalText(k) + ", got " + formatNumber(value));
        }
        *std::get<double*>(field) = k.type == ScenarioKeyType::Angle ? degToRad(value) : value;
        return;
      }
      case ScenarioKeyType::Probability: {
        // In [0, 1) (1 would mean "never", which is no setting of a sensor or a link).
        double value = 0.0;
        if (!YAML::convert<double>::decode(node, value) || !(value >= k.min && value < k.max)) {
          fail(key, "expected a probability in " + intervalText(k) + ", got " +
                        detail::describe(node));
        }
        *std::get<double*>(field) = value;
        return;
      }
      case ScenarioKeyType::Point:
        if (!k.zKey.empty()) {
          readPointWithZ(k, node, sc, index);
          return;
        }
        *std::get<Vec2*>(field) = toVector<2>(node, path(key), file_, "[x, y]", lowerBound(k));
        return;
      case ScenarioKeyType::Vector3:
        *std::get<Eigen::Vector3d*>(field) =
            toVector<3>(node, path(key), file_, "[x, y, z]", lowerBound(k));
        return;
      case ScenarioKeyType::PointList:
      case ScenarioKeyType::Section:
      case ScenarioKeyType::List:
        return;
    }
  }

  /// A point of `k` given [x, y], or [x, y, z] with its z into the sibling key k.zKey (which the
  /// file must not give as well).
  void readPointWithZ(const ScenarioKeySpec& k, const YAML::Node& node, Scenario& sc,
                      std::size_t index) const {
    const std::string key = k.name();
    if (!node.IsSequence() || (node.size() != 2 && node.size() != 3))
      fail(key, "expected [x, y] or [x, y, z], got " + detail::describe(node));
    Vec2 xy;
    for (int i = 0; i < 2; ++i)
      xy[i] = toNumber(node[i], childPath(path(key), std::size_t(i)), file_, lowerBound(k));
    if (k.field) *std::get<Vec2*>(k.field(sc, index)) = xy;
    if (node.size() == 2) return;
    if (has(k.zKey)) {
      fail(key, "expected [x, y] with " + k.zKey + " given (the z once: as " + k.zKey +
                    " or as [x, y, z]), got " + detail::describe(node));
    }
    const ScenarioKeySpec& z = declared(childPath(k.parent(), k.zKey));
    *std::get<double*>(z.field(sc, index)) =
        toNumber(node[2], childPath(path(key), std::size_t(2)), file_, lowerBound(z));
  }

  /// Every declared key of level `level` in declaration order, except those in `skip`; `after`
  /// (when given) runs after each key, for the rules that relate it to the keys read before.
  void readAll(const std::string& level, Scenario& sc, std::size_t index,
               const std::vector<std::string>& skip = {},
               const std::function<void(const std::string& key)>& after = {}) const {
    for (const ScenarioKeySpec* k : scenarioSectionKeys(level)) {
      if (std::find(skip.begin(), skip.end(), k->name()) != skip.end()) continue;
      read(*k, sc, index);
      if (after) after(k->name());
    }
  }

  /// A list-valued key: its entries, or none when absent or null (`obstacles:` with every entry
  /// commented out is a common way to write "none"); at most `max` of them.
  std::vector<YAML::Node> list(const std::string& key,
                               std::size_t max = kMaxScenarioListLength) const {
    if (!has(key) || at(key).IsNull()) return {};
    if (!at(key).IsSequence()) fail(key, "expected a list, got " + detail::describe(at(key)));
    if (at(key).size() > max) {
      fail(key, "expected a list of at most " + std::to_string(max) + " entries, got " +
                    std::to_string(at(key).size()));
    }
    return {at(key).begin(), at(key).end()};
  }

 private:
  const YAML::Node node_;  // const: lookups must not create keys
  std::string path_;
  const std::string& file_;
};

void requireMap(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (!node.IsMap())
    throw InputError(file, path, "expected a map of keys, got " + detail::describe(node));
}

// ---- The sections ---------------------------------------------------------------------------

void readObstacle(const YAML::Node& node, const std::string& path, const std::string& file,
                  Scenario& sc, std::size_t i) {
  requireMap(node, path, file);
  const MapReader r(node, path, file, levelKeys("obstacles[i]"));
  ObstacleSpec& o = sc.obstacles[i];
  if (r.has("intercept_distance")) {
    // The start is derived from the swarm (see placeInterceptors); a position would be ignored.
    if (r.has("position")) r.fail("position", "expected no position with intercept_distance");
    r.read(declared("obstacles[i].intercept_distance"), sc, i);
  }
  r.read(declared("obstacles[i].position"), sc, i);
  r.read(declared("obstacles[i].radius"), sc, i);
  // Exactly one form of the motion; a direction is required even for speed 0 so that
  // `--set obstacles[i].speed=V` has a direction to keep.
  const bool velocityForm = r.has("velocity");
  const bool speedForm = r.has("speed") || r.has("heading_deg");
  if (velocityForm && speedForm) {
    r.fail("", "expected either velocity: [vx, vy] or speed: with heading_deg:, not both");
  }
  if (!velocityForm && !speedForm) {
    r.fail("",
           "expected velocity: [vx, vy] or speed: with heading_deg: (the motion of the obstacle)");
  }
  // 3-D: the body's shape (a cylinder needs its height) and the vertical motion.
  if (r.has("shape")) {
    const YAML::Node shape = r.at("shape");
    const std::vector<std::string>& shapes = declared("obstacles[i].shape").choices;
    if (!shape.IsScalar() || std::find(shapes.begin(), shapes.end(), shape.Scalar()) == shapes.end())
      r.fail("shape", notOneOf(shape, shapes));
    o.shape = shape.Scalar() == "cylinder" ? ObstacleSpec::Shape::Cylinder
                                           : ObstacleSpec::Shape::Sphere;
  }
  if (o.shape == ObstacleSpec::Shape::Cylinder && !r.has("height"))
    r.fail("height", "missing: a cylinder needs its height (m, > 0)");
  if (o.shape != ObstacleSpec::Shape::Cylinder && r.has("height"))
    r.fail("height", "expected shape: cylinder for a height (shape is sphere)");
  r.read(declared("obstacles[i].height"), sc, i);
  r.read(declared("obstacles[i].altitude"), sc, i);
  r.read(declared("obstacles[i].climb_rate"), sc, i);
  if (velocityForm) {
    const ScenarioKeySpec& velocity = declared("obstacles[i].velocity");
    const YAML::Node given = r.at("velocity");
    const bool withZ = given.IsSequence() && given.size() == 3;
    if (withZ && r.has("climb_rate")) {
      r.fail("velocity", "expected [vx, vy] with climb_rate given (the vertical speed once), got " +
                             detail::describe(given));
    }
    const Vec2 v = withZ ? Vec2(toVector<3>(given, r.path("velocity"), file, "[vx, vy, vz]",
                                            lowerBound(velocity))
                                    .head<2>())
                         : toVector<2>(given, r.path("velocity"), file, "[x, y]",
                                       lowerBound(velocity));
    if (withZ) o.climb_rate = given[2].as<double>();
    o.speed = v.norm();
    o.heading = o.speed > 0.0 ? std::atan2(v.y(), v.x()) : 0.0;
    return;
  }
  if (!r.has("speed")) r.fail("speed", "missing: heading_deg needs a speed (m/s, >= 0)");
  if (!r.has("heading_deg")) {
    r.fail("heading_deg",
           "missing: speed needs a direction of motion in degrees (also for speed 0)");
  }
  r.read(declared("obstacles[i].speed"), sc, i);
  r.read(declared("obstacles[i].heading_deg"), sc, i);
}

StaticObstacleSpec::Shape shapeOf(const std::string& type) {
  if (type == "box") return StaticObstacleSpec::Shape::Box;
  if (type == "cylinder") return StaticObstacleSpec::Shape::Cylinder;
  if (type == "sphere") return StaticObstacleSpec::Shape::Sphere;
  throw std::logic_error("static obstacle type without a shape: " + type);
}

void readStaticObstacle(const YAML::Node& node, const std::string& path, const std::string& file,
                        Scenario& sc, std::size_t i) {
  requireMap(node, path, file);
  const ScenarioKeySpec& typeKey = declared("static_obstacles[i].type");
  const YAML::Node typeNode = node["type"];
  const bool known = typeNode.IsDefined() && typeNode.IsScalar() &&
                     std::find(typeKey.choices.begin(), typeKey.choices.end(),
                               typeNode.Scalar()) != typeKey.choices.end();
  if (!known) throw InputError(file, childPath(path, "type"), notOneOf(typeNode, typeKey.choices));
  // A shape's keys are the declared keys valid with its type: `radius` on a box is unknown.
  const MapReader r(node, path, file,
                    levelKeys("static_obstacles[i]", {"type", typeNode.Scalar()}));
  sc.static_obstacles[i].shape = shapeOf(typeNode.Scalar());
  r.readAll("static_obstacles[i]", sc, i);
}

void readSwarm(const MapReader& r, Scenario& sc) {
  SwarmSpec& s = sc.swarm;
  r.read(declared("swarm.formation"), sc);
  // Keys that only mean something in one formation.
  for (const ScenarioKeySpec* k : scenarioSectionKeys("swarm")) {
    if (k->onlyKey != "formation" || !r.has(k->name())) continue;
    if (std::find(k->onlyValues.begin(), k->onlyValues.end(), s.formation) ==
        k->onlyValues.end()) {
      r.fail(k->name(), "only with formation: " + detail::joinList(k->onlyValues) +
                            " (formation is " + s.formation + ")");
    }
  }
  r.readAll("swarm", sc, 0, {"formation"});

  const double minGap = 2.0 * s.uav_radius;  // closer than this, two members' bodies overlap
  if (s.formation == "members") {
    const auto maxCount = static_cast<std::size_t>(declared("swarm.count").max);
    const std::vector<YAML::Node> members = r.list("members");
    if (members.empty() || members.size() > maxCount) {
      r.fail("members", "expected a non-empty list of at most " + std::to_string(maxCount) +
                            " [x, y] with formation: members, got " +
                            std::to_string(members.size()));
    }
    // The positions' range (declared without a range: the schema's range is one number's).
    const Bound bound{-kMaxScenarioPosition, false, kMaxScenarioPosition, false};
    s.members.clear();
    s.member_altitudes.clear();
    // All [x, y], or all [x, y, z] (3-D: each member's altitude).
    const bool withZ = members[0].IsSequence() && members[0].size() == 3;
    if (withZ && r.has("altitude"))
      r.fail("altitude", "expected no swarm.altitude with members given as [x, y, z]");
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::string path = childPath(r.path("members"), i);
      if (withZ) {
        const Eigen::Vector3d p = toVector<3>(members[i], path, r.file(), "[x, y, z] (as member 0)", bound);
        s.members.push_back(p.head<2>());
        s.member_altitudes.push_back(p.z());
      } else {
        s.members.push_back(toVector<2>(members[i], path, r.file(), "[x, y]", bound));
      }
    }
    if (r.has("count") && static_cast<std::size_t>(s.count) != s.members.size()) {
      r.fail("count", "expected the number of swarm.members (" + std::to_string(s.members.size()) +
                          "), got " + std::to_string(s.count));
    }
    s.count = static_cast<int>(s.members.size());
    // The swarm centre the guidance flies to the destination is the members' centroid.
    s.center = Vec2::Zero();
    for (const Vec2& m : s.members) s.center += m;
    s.center /= static_cast<double>(s.members.size());
    if (!s.member_altitudes.empty()) {
      double sum = 0.0;
      for (double z : s.member_altitudes) sum += z;
      s.altitude = sum / static_cast<double>(s.member_altitudes.size());
    }
    for (std::size_t j = 1; j < s.members.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        const double gap = (s.members[j] - s.members[i]).norm();
        if (gap < minGap) {
          throw InputError(r.file(), childPath(r.path("members"), j),
                           "expected members at least 2 * uav_radius (" + formatNumber(minGap) +
                               " m) apart, got " + formatNumber(gap) + " m from " +
                               childPath(r.path("members"), i));
        }
      }
    }
  } else if (!(s.radius <= kMaxScenarioPosition)) {
    // Declared >= 0 only (a single member may have 0); the members' positions must stay in range.
    r.fail("radius", "expected a number in [0, " + formatNumber(kMaxScenarioPosition) + "], got " +
                         formatNumber(s.radius));
  } else if (s.count > 1) {
    // Neighbours on the circle are a chord 2 r sin(pi / N) apart: the closest pair.
    const double chord = 2.0 * s.radius * std::sin(kPi / s.count);
    if (chord < minGap) {
      r.fail("radius", "expected a radius of at least " +
                           formatNumber(s.uav_radius / std::sin(kPi / s.count)) + " m so that " +
                           std::to_string(s.count) + " members of uav_radius " +
                           formatNumber(s.uav_radius) + " m do not overlap, got " +
                           formatNumber(s.radius));
    }
  }
  const double toGo = (s.destination - s.center).norm();
  if (!(toGo > sc.guidance.goal_tolerance)) {
    r.fail("destination", "expected a destination farther than guidance.goal_tolerance (" +
                              formatNumber(sc.guidance.goal_tolerance) +
                              " m) from the swarm centre, got " + formatNumber(toGo) + " m");
  }
}

/// Obstacles given by intercept_distance start that far from the swarm centre, placed so that at
/// their speed and heading they reach the centre's straight path to the destination when the centre
/// does (a standing one waits on that path). This keeps "obstacle on side" a meeting at every
/// obstacle speed, as the paper's scenario means it.
void placeInterceptors(Scenario& sc, const std::string& file) {
  const auto positions = sc.initialPositions();
  Vec2 centre = Vec2::Zero();
  for (const auto& p : positions) centre += p;
  centre /= double(positions.size());
  const Vec2 travel = (sc.swarm.destination - centre).normalized() * sc.swarm.speed;
  for (std::size_t i = 0; i < sc.obstacles.size(); ++i) {
    ObstacleSpec& o = sc.obstacles[i];
    if (o.intercept_distance <= 0.0) continue;
    const Vec2 closing = travel - o.velocity();
    if (closing.norm() < 1e-9) {
      throw InputError(file, childPath(childPath("obstacles", i), "intercept_distance"),
                       "an obstacle moving like the swarm never meets it; expected another "
                       "speed or heading");
    }
    o.position = centre + closing.normalized() * o.intercept_distance;
  }
}

// The first key of the file, in the schema's order, that only a 3-D scenario has (a 3-D key, or a
// point given with its z), as a path with list indices ("obstacles[1].altitude"); "" when none.
// Read after the file's structure was checked (every section a map, every list a list of maps).
std::string firstThreeDKey(const YAML::Node& root) {
  if (!root.IsMap()) return "";
  auto givesZ = [](const ScenarioKeySpec& k, const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return false;
    if (k.threeD) return true;
    if (k.zKey.empty() || !n.IsSequence() || n.size() == 0) return false;
    if (k.type == ScenarioKeyType::PointList) return n[0].IsSequence() && n[0].size() == 3;
    return n.size() == 3;
  };
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (!k.threeD && k.zKey.empty()) continue;
    const std::string parent = k.parent(), name = k.name();
    const auto bracket = parent.find("[i]");
    if (bracket != std::string::npos) {
      const std::string list = parent.substr(0, bracket);
      const YAML::Node entries = root[list];
      if (!entries.IsDefined() || !entries.IsSequence()) continue;
      for (std::size_t j = 0; j < entries.size(); ++j) {
        const YAML::Node entry = entries[j];
        if (entry.IsMap() && givesZ(k, entry[name]))
          return childPath(childPath(list, j), name);
      }
      continue;
    }
    if (parent.empty()) {
      if (givesZ(k, root[name])) return name;
      continue;
    }
    const YAML::Node section = root[parent];
    if (section.IsDefined() && section.IsMap() && givesZ(k, section[name])) return k.path;
  }
  return "";
}

// The dimensions (given, or 3 when a 3-D key is), the 3-D defaults that depend on other keys,
// and the altitude band's rules.
void finishAltitudes(const YAML::Node& root, Scenario& sc, const std::string& file) {
  const std::string threeDKey = firstThreeDKey(root);
  const bool given = root.IsMap() && root["dimensions"].IsDefined();
  if (given && sc.dimensions == 2 && !threeDKey.empty())
    throw InputError(file, threeDKey, "only in a 3-D scenario: expected dimensions: 3 (it is 2)");
  if (!given) sc.dimensions = threeDKey.empty() ? 2 : 3;
  SwarmSpec& s = sc.swarm;
  if (!sc.threeD()) {
    // The plane z = 0 (nothing reads these in 2-D; they say where the bodies are).
    s.destination_altitude = 0.0;
    for (ObstacleSpec& o : sc.obstacles) o.altitude = 0.0;
    sc.safety.d_obs_vertical = sc.safety.d_obs;
    return;
  }
  // The tracks are in the plane: 3-D flights take perfect, shared sensing for now.
  if (!sc.perfectSensing()) {
    const std::pair<const char*, bool> imperfect[] = {
        {"sensing.range_noise", sc.sensing.range_noise != 0.0},
        {"sensing.bearing_noise_deg", sc.sensing.bearing_noise != 0.0},
        {"sensing.dropout", sc.sensing.dropout != 0.0},
        {"communication.loss", sc.communication.loss != 0.0},
        {"communication.latency", sc.communication.latency != 0.0}};
    for (const auto& [key, set] : imperfect)
      if (set)
        throw InputError(file, key,
                         "expected 0 in a 3-D scenario (its sensing is perfect and shared for "
                         "now: the tracks are in the plane)");
  }
  if (std::isnan(s.destination_altitude)) s.destination_altitude = s.altitude;
  for (ObstacleSpec& o : sc.obstacles)
    if (std::isnan(o.altitude)) o.altitude = s.altitude;
  if (std::isnan(sc.safety.d_obs_vertical)) sc.safety.d_obs_vertical = sc.safety.d_obs;
  const AltitudeSpec& band = sc.altitude;
  if (!(band.ceiling > band.floor)) {
    throw InputError(file, "altitude.ceiling",
                     "expected a ceiling above altitude.floor (" + formatNumber(band.floor) +
                         " m), got " + formatNumber(band.ceiling));
  }
  auto inBand = [&](double z, const std::string& key, const char* what) {
    if (z >= band.floor && z <= band.ceiling) return;
    const std::string where =
        std::isfinite(band.ceiling)
            ? "within the altitude band [" + formatNumber(band.floor) + ", " +
                  formatNumber(band.ceiling) + "] m"
            : "at or above altitude.floor (" + formatNumber(band.floor) + " m)";
    throw InputError(file, key,
                     std::string("expected ") + what + " " + where + ", got " + formatNumber(z));
  };
  if (s.member_altitudes.empty()) {
    inBand(s.altitude, "swarm.altitude", "the swarm's altitude");
  } else {
    for (std::size_t i = 0; i < s.member_altitudes.size(); ++i)
      inBand(s.member_altitudes[i], childPath("swarm.members", i), "every member's altitude");
  }
  inBand(s.destination_altitude, "swarm.destination_altitude", "the destination's altitude");
}

// The sections in the order they are read (guidance before swarm: the swarm's destination is
// checked against the goal tolerance); the schema's `rule` texts state the checks made here.
Scenario buildScenario(const YAML::Node& root, const std::string& file) {
  Scenario sc;
  assignDefaults("", sc, 0);
  sc.file = file;
  sc.name = std::filesystem::path(file).stem().string();
  const MapReader top(root, "", file, levelKeys(""));
  top.readAll("", sc, 0);
  if (!(sc.max_time > sc.time_step)) {
    top.fail("max_time", "expected a duration > time_step (" + formatNumber(sc.time_step) +
                             " s), got " + formatNumber(sc.max_time));
  }
  // A flight is at most kMaxSteps planning steps: more would run for days and overflow the step
  // counters derived from the ratio (latency in steps, ...).
  constexpr double kMaxSteps = 1e7;
  if (sc.max_time / sc.time_step > kMaxSteps) {
    top.fail("time_step", "expected at most " + formatNumber(kMaxSteps) + " steps in max_time (" +
                              formatNumber(sc.max_time) + " s), got a step of " +
                              formatNumber(sc.time_step) + " s");
  }

  MapReader(top.at("guidance"), "guidance", file, levelKeys("guidance")).readAll("guidance", sc, 0);

  readSwarm(MapReader(top.at("swarm"), "swarm", file, levelKeys("swarm")), sc);

  const std::vector<YAML::Node> obstacles = top.list("obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    sc.obstacles.emplace_back();
    assignDefaults("obstacles[i]", sc, i);
    readObstacle(obstacles[i], childPath("obstacles", i), file, sc, i);
  }
  const std::vector<YAML::Node> statics = top.list("static_obstacles");
  for (std::size_t i = 0; i < statics.size(); ++i) {
    sc.static_obstacles.emplace_back();
    assignDefaults("static_obstacles[i]", sc, i);
    readStaticObstacle(statics[i], childPath("static_obstacles", i), file, sc, i);
  }

  const MapReader sensing(top.at("sensing"), "sensing", file, levelKeys("sensing"));
  sensing.readAll("sensing", sc, 0, {}, [&](const std::string& key) {
    if (key == "avoid_distance" && sc.sensing.avoid_distance > sc.sensing.detection_range) {
      sensing.fail("avoid_distance", "expected at most detection_range (" +
                                         formatNumber(sc.sensing.detection_range) + " m), got " +
                                         formatNumber(sc.sensing.avoid_distance));
    }
  });

  const MapReader communication(top.at("communication"), "communication", file,
                                levelKeys("communication"));
  communication.readAll("communication", sc, 0);
  // A latency beyond the flight delivers nothing; bounding it keeps its step count an int.
  if (!(sc.communication.latency < sc.max_time)) {
    communication.fail("latency", "expected a latency < max_time (" + formatNumber(sc.max_time) +
                                      " s), got " + formatNumber(sc.communication.latency));
  }

  MapReader(top.at("safety"), "safety", file, levelKeys("safety")).readAll("safety", sc, 0);
  MapReader(top.at("altitude"), "altitude", file, levelKeys("altitude")).readAll("altitude", sc, 0);
  finishAltitudes(root, sc, file);
  placeInterceptors(sc, file);
  return sc;
}

// `obstacles[i].speed` (or `.heading_deg`) on an obstacle given by `velocity:` keeps the other half
// of the motion: the velocity is first rewritten as speed plus heading_deg (heading 0 for a zero
// velocity, which has no direction). Setting `obstacles[i].velocity` drops speed and heading_deg.
void prepareObstacleOverride(YAML::Node& root, const detail::Assignment& a,
                             const std::string& file) {
  const auto& p = a.path;
  if (p.size() != 3 || p[0].key != "obstacles" || !p[1].isIndex() || p[2].isIndex()) return;
  const YAML::Node& constRoot = root;
  const YAML::Node list = constRoot["obstacles"];
  if (!list.IsDefined() || !list.IsSequence() || p[1].index >= list.size() ||
      !list[p[1].index].IsMap())
    return;
  YAML::Node obstacle = list[p[1].index];
  const YAML::Node& constObstacle = obstacle;
  const std::string& key = p[2].key;
  if (key == "velocity") {
    obstacle.remove("speed");
    obstacle.remove("heading_deg");
  } else if ((key == "speed" || key == "heading_deg") && constObstacle["velocity"].IsDefined()) {
    const std::string path = childPath(childPath("obstacles", p[1].index), "velocity");
    const Vec2 v = toVector<2>(constObstacle["velocity"], path, file, "[vx, vy]", kUnbounded);
    obstacle.remove("velocity");
    obstacle["speed"] = v.norm();
    obstacle["heading_deg"] = v.norm() > 0.0 ? radToDeg(std::atan2(v.y(), v.x())) : 0.0;
  }
}

// A z given once: `--set` of a z key (swarm.altitude) drops the file's z of the point it belongs
// to (swarm.center: [0, 0, 50] -> [0, 0]), and `--set` of a point with its z drops the file's z
// key, so that an override replaces the file's z instead of contradicting it.
void prepareZOverride(YAML::Node& root, const detail::Assignment& a) {
  const auto& p = a.path;
  if (p.empty() || p.back().isIndex()) return;
  // The override's level in the tree (a map), and its schema path ("obstacles[i]").
  YAML::Node level = root;
  std::string parent;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    // (any path may come here: `--set` is checked against the schema after this)
    if (p[k].isIndex() ? !level.IsSequence() || p[k].index >= level.size() : !level.IsMap())
      return;
    const YAML::Node& constLevel = level;
    const YAML::Node next = p[k].isIndex() ? constLevel[p[k].index] : constLevel[p[k].key];
    if (!next.IsDefined()) return;
    level.reset(next);
    parent = p[k].isIndex() ? parent + "[i]" : (parent.empty() ? p[k].key : parent + "." + p[k].key);
  }
  if (!level.IsMap()) return;
  const std::string& name = p.back().key;
  const YAML::Node& constLevel = level;
  for (const ScenarioKeySpec* k : scenarioSectionKeys(parent)) {
    if (k->zKey.empty()) continue;
    if (k->zKey == name) {
      // The point whose z this key is: keep its x and y.
      const YAML::Node point = constLevel[k->name()];
      if (point.IsDefined() && point.IsSequence() && point.size() == 3 &&
          k->type == ScenarioKeyType::Point) {
        YAML::Node xy(YAML::NodeType::Sequence);
        xy.push_back(point[0]);
        xy.push_back(point[1]);
        level[k->name()] = xy;
      }
    } else if (k->name() == name && a.value.IsSequence() && a.value.size() == 3 &&
               constLevel[k->zKey].IsDefined()) {
      level.remove(k->zKey);
    }
  }
}

// The part of an InputError's message after "FILE: KEY: ", to re-issue it under another file.
std::string expectedPart(const InputError& e) {
  const std::string prefix = e.file() + ": " + e.key() + ": ";
  const std::string what = e.what();
  return what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
}

}  // namespace

Vec2 ObstacleSpec::velocity() const {
  return speed * Vec2(std::cos(heading), std::sin(heading));
}

std::vector<Vec2> Scenario::initialPositions() const {
  if (swarm.formation == "members") return swarm.members;
  if (swarm.count <= 1) return {swarm.center};
  std::vector<Vec2> positions;
  positions.reserve(swarm.count);
  for (int i = 0; i < swarm.count; ++i) {
    // Member 0 straight ahead of the centre, the rest counter-clockwise, equally spaced.
    const double angle = swarm.heading + 2.0 * kPi * i / swarm.count;
    positions.push_back(swarm.center + swarm.radius * Vec2(std::cos(angle), std::sin(angle)));
  }
  return positions;
}

std::vector<double> Scenario::initialAltitudes() const {
  const std::size_t n = swarm.formation == "members" ? swarm.members.size()
                                                     : std::size_t(std::max(swarm.count, 1));
  if (!threeD()) return std::vector<double>(n, 0.0);
  if (!swarm.member_altitudes.empty()) return swarm.member_altitudes;
  return std::vector<double>(n, swarm.altitude);
}

bool Scenario::perfectSensing() const {
  return sensing.range_noise == 0.0 && sensing.bearing_noise == 0.0 && sensing.dropout == 0.0 &&
         communication.loss == 0.0 && communication.latency == 0.0;
}

int Scenario::latencySteps() const {
  // Rounded up, with a little slack so that a latency of exactly k time steps is k steps.
  return static_cast<int>(std::ceil(communication.latency / time_step - 1e-9));
}

Scenario parseScenario(const std::string& yaml, const std::string& file,
                       const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, "(yaml)",
                     "invalid YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  // An empty document is a scenario of defaults; anything but a map cannot take overrides.
  if (!root.IsNull() && !root.IsMap()) {
    throw InputError(file, "(file)",
                     "expected a map of scenario keys, got " + detail::describe(root));
  }

  std::vector<std::string> overridden;
  for (const std::string& text : overrides) {
    const detail::Assignment a = detail::parseAssignment(text, kSetFile);
    prepareObstacleOverride(root, a, file);
    prepareZOverride(root, a);
    detail::applyOverride(root, a, kSetFile, &overrideSchema());
    overridden.push_back(a.key);
  }

  try {
    return buildScenario(root, file);
  } catch (const InputError& e) {
    // A bad value that came from --set is reported against --set, not against the file.
    for (const std::string& key : overridden) {
      if (detail::isUnder(e.key(), key)) throw InputError(kSetFile, e.key(), expectedPart(e));
    }
    throw;
  }
}

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parseScenario(readInputFile(path), path, overrides);
}

}  // namespace e2coop
