// The scenario file (INTERFACES.md, "Scenario file"): YAML text -> tree -> `--set` overrides
// applied to the tree -> every key checked and converted. Validating the tree after the overrides
// means an override is held to exactly the rules of the file.

#include "e2coop/scenario.hpp"

#include "e2coop/energy.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "e2coop/errors.hpp"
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

// ---- Tables of valid keys, one per map level ------------------------------------------------

const std::vector<std::string> kTopKeys = {"name",    "time_step", "max_time",
                                           "swarm",   "obstacles", "static_obstacles",
                                           "sensing", "safety",    "guidance",
                                           "communication"};
const std::vector<std::string> kSwarmKeys = {
    "count", "formation",   "radius",     "center",  "heading_deg",
    "speed", "destination", "uav_radius", "vehicle", "members"};
const std::vector<std::string> kObstacleKeys = {"position", "velocity", "speed", "heading_deg",
                                                "radius",   "intercept_distance"};
const std::vector<std::string> kSensingKeys = {"detection_range", "avoid_distance",
                                               "avoid_lead_time", "range_noise",
                                               "bearing_noise_deg", "dropout",
                                               "process_noise",   "track_timeout"};
const std::vector<std::string> kCommunicationKeys = {"loss", "latency"};
const std::vector<std::string> kSafetyKeys = {"d_obs", "d_v2v"};
const std::vector<std::string> kGuidanceKeys = {
    "lookahead",         "goal_tolerance",     "speed_gain",     "max_speed_ratio",
    "max_turn_rate_deg", "separation_margin", "separation_horizon", "separation_gain"};

// A static obstacle's keys depend on its type; every optional field is read unconditionally,
// and the per-type key table is what keeps, say, `radius` off a box.
struct ShapeKeys {
  const char* type;
  StaticObstacleSpec::Shape shape;
  std::vector<std::string> keys;
};
const std::vector<ShapeKeys> kShapes = {
    {"box", StaticObstacleSpec::Shape::Box, {"type", "center", "size", "yaw_deg"}},
    {"cylinder", StaticObstacleSpec::Shape::Cylinder, {"type", "center", "radius", "height"}},
    {"sphere", StaticObstacleSpec::Shape::Sphere, {"type", "center", "radius"}},
};

// The largest swarm a scenario may describe: the loader and every simulation step allocate in
// proportion to it (and the steps are quadratic in it), so a mistyped count must not be taken.
constexpr int kMaxSwarmCount = 1000;

const std::vector<std::string> kFormations = {"circle", "members"};
// Swarm keys that only mean something in one formation, with that formation.
const std::vector<std::pair<std::string, std::string>> kFormationOnlyKeys = {
    {"radius", "circle"}, {"center", "circle"}, {"members", "members"}};

// The same tables by level path, for `--set` to reject unknown keys before touching the tree.
const detail::Schema& scenarioSchema() {
  static const detail::Schema schema = [] {
    std::vector<std::string> staticKeys;
    for (const ShapeKeys& s : kShapes) {
      for (const std::string& k : s.keys) {
        if (std::find(staticKeys.begin(), staticKeys.end(), k) == staticKeys.end()) {
          staticKeys.push_back(k);
        }
      }
    }
    return detail::Schema{{"", kTopKeys},
                          {"swarm", kSwarmKeys},
                          {"obstacles[]", kObstacleKeys},
                          {"static_obstacles[]", staticKeys},
                          {"sensing", kSensingKeys},
                          {"communication", kCommunicationKeys},
                          {"safety", kSafetyKeys},
                          {"guidance", kGuidanceKeys}};
  }();
  return schema;
}

// ---- Converting one value -------------------------------------------------------------------

enum class Bound { Any, NonNegative, Positive };

std::string boundText(Bound bound) {
  switch (bound) {
    case Bound::NonNegative:
      return "a finite number >= 0";
    case Bound::Positive:
      return "a finite number > 0";
    case Bound::Any:
      break;
  }
  return "a finite number";
}

std::string fmt(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// YAML's .nan and .inf convert to doubles; no quantity of a scenario may be either.
double toNumber(const YAML::Node& node, const std::string& path, const std::string& file,
                Bound bound) {
  double value = 0.0;
  const bool ok = YAML::convert<double>::decode(node, value) && std::isfinite(value) &&
                  (bound != Bound::Positive || value > 0.0) &&
                  (bound != Bound::NonNegative || value >= 0.0);
  if (!ok)
    throw InputError(file, path,
                     "expected " + boundText(bound) + ", got " + detail::describe(node));
  return value;
}

template <int N>
Eigen::Matrix<double, N, 1> toVector(const YAML::Node& node, const std::string& path,
                                     const std::string& file, const char* form, Bound bound) {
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
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  const std::string nearest =
      node.IsDefined() && node.IsScalar() ? detail::nearestKey(node.Scalar(), choices) : "";
  return "expected one of " + list + ", got " + detail::describe(node) +
         (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)");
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

  void read(const std::string& key, double& out, Bound bound) const {
    if (has(key)) out = toNumber(at(key), path(key), file_, bound);
  }
  void readDeg(const std::string& key, double& outRad, Bound bound = Bound::Any) const {
    if (has(key)) outRad = degToRad(toNumber(at(key), path(key), file_, bound));
  }
  /// A probability in [0, 1) (1 would mean "never", which is no setting of a sensor or a link).
  void readProbability(const std::string& key, double& out) const {
    if (!has(key)) return;
    double value = 0.0;
    if (!YAML::convert<double>::decode(at(key), value) || !(value >= 0.0 && value < 1.0)) {
      fail(key, "expected a probability in [0, 1), got " + detail::describe(at(key)));
    }
    out = value;
  }
  void read(const std::string& key, int& out, int min, int max) const {
    if (!has(key)) return;
    int value = 0;
    if (!YAML::convert<int>::decode(at(key), value) || value < min || value > max) {
      fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                    "], got " + detail::describe(at(key)));
    }
    out = value;
  }
  void read(const std::string& key, std::string& out) const {
    if (!has(key)) return;
    if (!at(key).IsScalar() || at(key).Scalar().empty()) {
      fail(key, "expected a non-empty text, got " + detail::describe(at(key)));
    }
    out = at(key).Scalar();
  }
  void read(const std::string& key, Vec2& out) const {
    if (has(key)) out = toVector<2>(at(key), path(key), file_, "[x, y]", Bound::Any);
  }
  void read(const std::string& key, Eigen::Vector3d& out, Bound bound) const {
    if (has(key)) out = toVector<3>(at(key), path(key), file_, "[x, y, z]", bound);
  }
  /// A text that must be one of `choices`.
  void read(const std::string& key, std::string& out,
            const std::vector<std::string>& choices) const {
    if (!has(key)) return;
    std::string value;
    read(key, value);
    if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
      fail(key, notOneOf(at(key), choices));
    }
    out = value;
  }

  /// A list-valued key: its entries, or none when absent or null (`obstacles:` with every entry
  /// commented out is a common way to write "none").
  std::vector<YAML::Node> list(const std::string& key) const {
    if (!has(key) || at(key).IsNull()) return {};
    if (!at(key).IsSequence()) fail(key, "expected a list, got " + detail::describe(at(key)));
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

ObstacleSpec readObstacle(const YAML::Node& node, const std::string& path,
                          const std::string& file) {
  requireMap(node, path, file);
  const MapReader r(node, path, file, kObstacleKeys);
  ObstacleSpec o;
  if (r.has("intercept_distance")) {
    // The start is derived from the swarm (see placeInterceptors); a position would be ignored.
    if (r.has("position")) r.fail("position", "expected no position with intercept_distance");
    r.read("intercept_distance", o.intercept_distance, Bound::Positive);
  }
  r.read("position", o.position);
  r.read("radius", o.radius, Bound::Positive);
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
  if (velocityForm) {
    Vec2 v;
    r.read("velocity", v);
    o.speed = v.norm();
    o.heading = o.speed > 0.0 ? std::atan2(v.y(), v.x()) : 0.0;
    return o;
  }
  if (!r.has("speed")) r.fail("speed", "missing: heading_deg needs a speed (m/s, >= 0)");
  if (!r.has("heading_deg")) {
    r.fail("heading_deg",
           "missing: speed needs a direction of motion in degrees (also for speed 0)");
  }
  r.read("speed", o.speed, Bound::NonNegative);
  r.readDeg("heading_deg", o.heading);
  return o;
}

StaticObstacleSpec readStaticObstacle(const YAML::Node& node, const std::string& path,
                                      const std::string& file) {
  requireMap(node, path, file);
  const YAML::Node typeNode = node["type"];
  const auto shape = std::find_if(kShapes.begin(), kShapes.end(), [&](const ShapeKeys& s) {
    return typeNode.IsDefined() && typeNode.IsScalar() && typeNode.Scalar() == s.type;
  });
  if (shape == kShapes.end()) {
    std::vector<std::string> types;
    for (const ShapeKeys& s : kShapes) types.emplace_back(s.type);
    throw InputError(file, childPath(path, "type"), notOneOf(typeNode, types));
  }
  const MapReader r(node, path, file, shape->keys);
  StaticObstacleSpec s;
  s.shape = shape->shape;
  r.read("center", s.center);
  r.read("size", s.size, Bound::Positive);
  r.readDeg("yaw_deg", s.yaw);
  r.read("radius", s.radius, Bound::Positive);
  r.read("height", s.height, Bound::Positive);
  return s;
}

void readSwarm(const MapReader& r, const GuidanceSpec& guidance, SwarmSpec& s) {
  r.read("formation", s.formation, kFormations);
  for (const auto& [key, formation] : kFormationOnlyKeys) {
    if (r.has(key) && s.formation != formation) {
      r.fail(key, "only with formation: " + formation + " (formation is " + s.formation + ")");
    }
  }
  r.read("count", s.count, 1, kMaxSwarmCount);
  r.read("radius", s.radius, Bound::NonNegative);
  r.read("center", s.center);
  r.readDeg("heading_deg", s.heading);
  r.read("speed", s.speed, Bound::Positive);
  r.read("destination", s.destination);
  r.read("uav_radius", s.uav_radius, Bound::Positive);
  r.read("vehicle", s.vehicle);
  try {
    vehiclePreset(s.vehicle);
  } catch (const std::invalid_argument& e) {
    r.fail("vehicle", e.what());
  }

  const double minGap = 2.0 * s.uav_radius;  // closer than this, two members' bodies overlap
  if (s.formation == "members") {
    const std::vector<YAML::Node> members = r.list("members");
    if (members.empty() || members.size() > std::size_t(kMaxSwarmCount)) {
      r.fail("members", "expected a non-empty list of at most " + std::to_string(kMaxSwarmCount) +
                            " [x, y] with formation: members, got " +
                            std::to_string(members.size()));
    }
    s.members.clear();
    for (std::size_t i = 0; i < members.size(); ++i) {
      s.members.push_back(
          toVector<2>(members[i], childPath(r.path("members"), i), r.file(), "[x, y]", Bound::Any));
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
    for (std::size_t j = 1; j < s.members.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        const double gap = (s.members[j] - s.members[i]).norm();
        if (gap < minGap) {
          throw InputError(r.file(), childPath(r.path("members"), j),
                           "expected members at least 2 * uav_radius (" + fmt(minGap) +
                               " m) apart, got " + fmt(gap) + " m from " +
                               childPath(r.path("members"), i));
        }
      }
    }
  } else if (s.count > 1) {
    // Neighbours on the circle are a chord 2 r sin(pi / N) apart: the closest pair.
    const double chord = 2.0 * s.radius * std::sin(kPi / s.count);
    if (chord < minGap) {
      r.fail("radius", "expected a radius of at least " +
                           fmt(s.uav_radius / std::sin(kPi / s.count)) + " m so that " +
                           std::to_string(s.count) + " members of uav_radius " + fmt(s.uav_radius) +
                           " m do not overlap, got " + fmt(s.radius));
    }
  }
  const double toGo = (s.destination - s.center).norm();
  if (!(toGo > guidance.goal_tolerance)) {
    r.fail("destination", "expected a destination farther than guidance.goal_tolerance (" +
                              fmt(guidance.goal_tolerance) + " m) from the swarm centre, got " +
                              fmt(toGo) + " m");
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

Scenario buildScenario(const YAML::Node& root, const std::string& file) {
  Scenario sc;
  sc.file = file;
  sc.name = std::filesystem::path(file).stem().string();
  const MapReader top(root, "", file, kTopKeys);
  top.read("name", sc.name);
  top.read("time_step", sc.time_step, Bound::Positive);
  top.read("max_time", sc.max_time, Bound::Positive);
  if (!(sc.max_time > sc.time_step)) {
    top.fail("max_time", "expected a duration > time_step (" + fmt(sc.time_step) + " s), got " +
                             fmt(sc.max_time));
  }
  // A flight is at most kMaxSteps planning steps: more would run for days and overflow the step
  // counters derived from the ratio (latency in steps, ...).
  constexpr double kMaxSteps = 1e7;
  if (sc.max_time / sc.time_step > kMaxSteps) {
    top.fail("time_step", "expected at most " + fmt(kMaxSteps) + " steps in max_time (" +
                              fmt(sc.max_time) + " s), got a step of " + fmt(sc.time_step) + " s");
  }

  // Guidance first: the swarm's destination is checked against its goal tolerance.
  const MapReader guidance(top.at("guidance"), "guidance", file, kGuidanceKeys);
  GuidanceSpec& g = sc.guidance;
  guidance.read("lookahead", g.lookahead, Bound::Positive);
  guidance.read("goal_tolerance", g.goal_tolerance, Bound::Positive);
  guidance.read("speed_gain", g.speed_gain, Bound::NonNegative);
  guidance.read("max_speed_ratio", g.max_speed_ratio, Bound::NonNegative);
  // At a ratio of 1 the nominal speed could reach 0 and the member would stop.
  if (!(g.max_speed_ratio < 1.0))
    guidance.fail("max_speed_ratio", "expected a number in [0, 1), got " + fmt(g.max_speed_ratio));
  guidance.read("max_turn_rate_deg", g.max_turn_rate_deg, Bound::Positive);
  guidance.read("separation_margin", g.separation_margin, Bound::NonNegative);
  guidance.read("separation_horizon", g.separation_horizon, Bound::NonNegative);
  guidance.read("separation_gain", g.separation_gain, Bound::NonNegative);

  readSwarm(MapReader(top.at("swarm"), "swarm", file, kSwarmKeys), sc.guidance, sc.swarm);

  const std::vector<YAML::Node> obstacles = top.list("obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    sc.obstacles.push_back(readObstacle(obstacles[i], childPath("obstacles", i), file));
  }
  const std::vector<YAML::Node> statics = top.list("static_obstacles");
  for (std::size_t i = 0; i < statics.size(); ++i) {
    sc.static_obstacles.push_back(
        readStaticObstacle(statics[i], childPath("static_obstacles", i), file));
  }

  const MapReader sensing(top.at("sensing"), "sensing", file, kSensingKeys);
  sensing.read("detection_range", sc.sensing.detection_range, Bound::Positive);
  sensing.read("avoid_distance", sc.sensing.avoid_distance, Bound::Positive);
  if (sc.sensing.avoid_distance > sc.sensing.detection_range) {
    sensing.fail("avoid_distance", "expected at most detection_range (" +
                                       fmt(sc.sensing.detection_range) + " m), got " +
                                       fmt(sc.sensing.avoid_distance));
  }
  sensing.read("avoid_lead_time", sc.sensing.avoid_lead_time, Bound::NonNegative);
  sensing.read("range_noise", sc.sensing.range_noise, Bound::NonNegative);
  sensing.readDeg("bearing_noise_deg", sc.sensing.bearing_noise, Bound::NonNegative);
  sensing.readProbability("dropout", sc.sensing.dropout);
  sensing.read("process_noise", sc.sensing.process_noise, Bound::NonNegative);
  sensing.read("track_timeout", sc.sensing.track_timeout, Bound::Positive);

  const MapReader communication(top.at("communication"), "communication", file,
                                kCommunicationKeys);
  communication.readProbability("loss", sc.communication.loss);
  communication.read("latency", sc.communication.latency, Bound::NonNegative);
  // A latency beyond the flight delivers nothing; bounding it keeps its step count an int.
  if (!(sc.communication.latency < sc.max_time)) {
    communication.fail("latency", "expected a latency < max_time (" + fmt(sc.max_time) +
                                      " s), got " + fmt(sc.communication.latency));
  }

  const MapReader safety(top.at("safety"), "safety", file, kSafetyKeys);
  safety.read("d_obs", sc.safety.d_obs, Bound::NonNegative);
  safety.read("d_v2v", sc.safety.d_v2v, Bound::NonNegative);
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
    const Vec2 v = toVector<2>(constObstacle["velocity"], path, file, "[vx, vy]", Bound::Any);
    obstacle.remove("velocity");
    obstacle["speed"] = v.norm();
    obstacle["heading_deg"] = v.norm() > 0.0 ? radToDeg(std::atan2(v.y(), v.x())) : 0.0;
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
    detail::applyOverride(root, a, kSetFile, &scenarioSchema());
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
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "(file)", std::string("cannot be read (") + std::strerror(EISDIR) + ")");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  const int openError = errno;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.is_open() || in.bad()) {
    throw InputError(
        path, "(file)",
        std::string("cannot be read (") + std::strerror(openError != 0 ? openError : EIO) + ")");
  }
  return parseScenario(text, path, overrides);
}

std::vector<std::string> scenarioKeys() {
  std::vector<std::string> keys;
  auto add = [&keys](const std::string& prefix, const std::vector<std::string>& table) {
    for (const auto& key : table) keys.push_back(prefix + key);
  };
  for (const auto& key : kTopKeys) {
    if (key == "swarm") add("swarm.", kSwarmKeys);
    else if (key == "obstacles") add("obstacles[i].", kObstacleKeys);
    else if (key == "sensing") add("sensing.", kSensingKeys);
    else if (key == "communication") add("communication.", kCommunicationKeys);
    else if (key == "safety") add("safety.", kSafetyKeys);
    else if (key == "guidance") add("guidance.", kGuidanceKeys);
    else if (key == "static_obstacles") {
      std::vector<std::string> shape_keys;
      for (const auto& shape : kShapes)
        for (const auto& k : shape.keys)
          if (std::find(shape_keys.begin(), shape_keys.end(), k) == shape_keys.end()) shape_keys.push_back(k);
      add("static_obstacles[i].", shape_keys);
    } else {
      keys.push_back(key);
    }
  }
  return keys;
}

}  // namespace e2coop
