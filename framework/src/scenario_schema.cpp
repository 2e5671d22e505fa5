// The one declaration of the scenario file's keys (scenario_schema.hpp), and the texts derived from
// it: scenarioKeys() and the key table of docs/scenario.md (scenarioKeysMarkdown()).

#include "e2coop/scenario_schema.hpp"

#include <algorithm>

#include "e2coop/energy.hpp"
#include "yaml_paths.hpp"

namespace e2coop {

namespace {

using Type = ScenarioKeyType;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The largest swarm a scenario may describe: the loader and every simulation step allocate in
// proportion to it (and the steps are quadratic in it), so a mistyped count must not be taken.
constexpr int kMaxSwarmCount = 1000;

// ---- Where each section's fields live ----------------------------------------------------------

// A field of the scenario itself, of one of its sections, or of entry i of one of its lists.
template <auto M>
ScenarioField top(Scenario& s, std::size_t) {
  return &(s.*M);
}
template <auto Section, auto M>
ScenarioField in(Scenario& s, std::size_t) {
  return &((s.*Section).*M);
}
template <auto List, auto M>
ScenarioField entry(Scenario& s, std::size_t i) {
  return &((s.*List).at(i).*M);
}

// ---- Ranges ----------------------------------------------------------------------------------

struct Range {
  double min = -kInf;
  bool minOpen = false;
  double max = kInf;
  bool maxOpen = false;
};
const Range kAny{};
const Range kNonNegative{0.0, false, kInf, false};
const Range kPositive{0.0, true, kInf, false};
const Range kUnitInterval{0.0, false, 1.0, true};  // [0, 1)
// Physical ranges: beyond them a flight overflows (1e308 m/s, a centre at -1e308 m) long after
// the file was read, so the loader refuses such values (exit 2, the key named).
constexpr double kMaxSpeed = 1000.0;     // m/s, about Mach 3
constexpr double kMaxPosition = kMaxScenarioPosition;  // m, more than the Earth's radius
constexpr double kMaxSize = 1e5;         // m, a body's radius or a building's edge
constexpr double kMaxDistance = 1e5;     // m, a sensor's range, a tolerance, a margin
constexpr double kMaxDuration = 864000;  // s, ten days
constexpr double kMaxGain = 1e5;         // a gain or a noise density
const Range kPosition{-kMaxPosition, false, kMaxPosition, false};
const Range kVelocity{-kMaxSpeed, false, kMaxSpeed, false};
const Range kSpeed{0.0, true, kMaxSpeed, false};
const Range kSpeedOrZero{0.0, false, kMaxSpeed, false};
const Range kSize{0.0, true, kMaxSize, false};
const Range kDistance{0.0, true, kMaxDistance, false};
const Range kDistanceOrZero{0.0, false, kMaxDistance, false};
const Range kDuration{0.0, true, kMaxDuration, false};
const Range kDurationOrZero{0.0, false, kMaxDuration, false};
const Range kGain{0.0, false, kMaxGain, false};
const Range kNoiseAngle{0.0, false, 180.0, false};  // deg
const Range kTurnRate{0.0, true, 36000.0, false};   // deg/s, 100 turns a second

// ---- Entry builders ----------------------------------------------------------------------------

using Field = std::function<ScenarioField(Scenario&, std::size_t)>;

ScenarioKeySpec key(std::string path, Type type, Field field, ScenarioValue value, Range range,
                    std::string unit, std::string meaning) {
  ScenarioKeySpec k;
  k.path = std::move(path);
  k.type = type;
  k.field = std::move(field);
  k.value = std::move(value);
  k.min = range.min;
  k.minOpen = range.minOpen;
  k.max = range.max;
  k.maxOpen = range.maxOpen;
  k.unit = std::move(unit);
  k.meaning = std::move(meaning);
  return k;
}

ScenarioKeySpec section(std::string path, Type type, std::string meaning) {
  return key(std::move(path), type, nullptr, {}, kAny, "", std::move(meaning));
}

ScenarioKeySpec choice(std::string path, Field field, ScenarioValue value,
                       std::vector<std::string> choices, std::string meaning) {
  ScenarioKeySpec k = key(std::move(path), Type::Choice, std::move(field), std::move(value), kAny,
                          "", std::move(meaning));
  k.choices = std::move(choices);
  return k;
}

ScenarioKeySpec withDefaultText(ScenarioKeySpec k, std::string text) {
  k.defaultText = std::move(text);
  return k;
}
ScenarioKeySpec withRule(ScenarioKeySpec k, std::string rule) {
  k.rule = std::move(rule);
  return k;
}
ScenarioKeySpec onlyWith(ScenarioKeySpec k, std::string sibling, std::vector<std::string> values) {
  k.onlyKey = std::move(sibling);
  k.onlyValues = std::move(values);
  return k;
}
// A point that may carry its z (`sibling`, a 3-D key) as a third element.
ScenarioKeySpec withZ(ScenarioKeySpec k, std::string sibling) {
  k.zKey = std::move(sibling);
  return k;
}
ScenarioKeySpec threeD(ScenarioKeySpec k) {
  k.threeD = true;
  return k;
}

std::vector<std::string> vehicleNames() {
  std::vector<std::string> names;
  for (const VehicleParams& p : vehiclePresets()) names.push_back(p.name);
  return names;
}

// ---- The declaration -------------------------------------------------------------------------
// Order: the top level's keys, each section's keys right after it. Within a level it is the
// order of the loader's "valid keys" list and of the docs.

std::vector<ScenarioKeySpec> declare() {
  using S = Scenario;
  using W = SwarmSpec;
  using O = ObstacleSpec;
  using B = StaticObstacleSpec;
  using R = SensingSpec;
  using C = CommunicationSpec;
  using F = SafetySpec;
  using G = GuidanceSpec;
  using A = AltitudeSpec;
  const std::vector<std::string> box{"box"}, round{"cylinder", "sphere"}, cylinder{"cylinder"};
  return {
      withDefaultText(key("name", Type::Text, top<&S::name>, {}, kAny, "",
                          "the scenario's name in the metrics and logs"),
                      "the file's name without extension"),
      key("time_step", Type::Number, top<&S::time_step>, 0.2, kDuration, "s",
          "the planning period dt"),
      withRule(key("max_time", Type::Number, top<&S::max_time>, 120.0, kDuration, "s",
                   "the flight ends here if the goal was not reached"),
               "> time_step, at most 10^7 time steps"),
      withDefaultText(
          key("dimensions", Type::Integer, top<&S::dimensions>, {}, Range{2, false, 3, false}, "",
              "2: the plane z = 0, as the paper flies; 3: altitudes too (the keys marked 3-D)"),
          "2; 3 when any 3-D key or a z component is given"),

      section("swarm", Type::Section, "the swarm and its initial formation"),
      withRule(key("swarm.count", Type::Integer, in<&S::swarm, &W::count>, 5,
                   Range{1, false, double(kMaxSwarmCount), false}, "", "N, the number of members"),
               "with formation: members, the number of members if given"),
      choice("swarm.formation", in<&S::swarm, &W::formation>, std::string("circle"),
             {"circle", "members"}, "slots on a circle, or the explicit `members`"),
      withRule(onlyWith(key("swarm.radius", Type::Number, in<&S::swarm, &W::radius>, 20.0,
                            kNonNegative, "m", "tau, the circle's radius"),
                        "formation", {"circle"}),
               "neighbours at least 2 uav_radius apart; at most 1e+07 (the positions' range)"),
      withZ(onlyWith(key("swarm.center", Type::Point, in<&S::swarm, &W::center>, Vec2(0, 0),
                         kPosition, "m",
                         "the initial swarm centre (with formation: members, the members' "
                         "centroid)"),
                     "formation", {"circle"}),
            "altitude"),
      withRule(threeD(key("swarm.altitude", Type::Number, in<&S::swarm, &W::altitude>, 0.0,
                          kPosition, "m",
                          "3-D: every member's initial altitude (with members given [x, y, z]: "
                          "their mean)")),
               "within the altitude band; or as swarm.center's z; not with members given "
               "[x, y, z]"),
      key("swarm.heading_deg", Type::Angle, in<&S::swarm, &W::heading>, 0.0, kAny, "deg",
          "every member's initial heading"),
      key("swarm.speed", Type::Number, in<&S::swarm, &W::speed>, 10.0, kSpeed, "m/s",
          "v_s, the cruise speed"),
      withZ(withRule(key("swarm.destination", Type::Point, in<&S::swarm, &W::destination>,
                         Vec2(400, 0), kPosition, "m", "the destination of the swarm centre"),
                     "farther than guidance.goal_tolerance from the swarm centre (horizontally)"),
            "destination_altitude"),
      withDefaultText(
          withRule(threeD(key("swarm.destination_altitude", Type::Number,
                              in<&S::swarm, &W::destination_altitude>, {}, kPosition, "m",
                              "3-D: the destination's altitude")),
                   "within the altitude band; or as swarm.destination's z"),
          "swarm.altitude (the centroid's with members)"),
      key("swarm.uav_radius", Type::Number, in<&S::swarm, &W::uav_radius>, 0.3, kSize, "m",
          "a member's body radius (collision checking)"),
      choice("swarm.vehicle", in<&S::swarm, &W::vehicle>, std::string("quad_industrial"),
             vehicleNames(), "the energy model's preset"),
      withZ(withRule(onlyWith(key("swarm.members", Type::PointList, in<&S::swarm, &W::members>,
                                  std::vector<Vec2>{}, kAny, "m", "explicit initial positions"),
                              "formation", {"members"}),
                     "1..1000 members, at least 2 uav_radius apart, each coordinate in "
                     "[-1e+07, 1e+07]; all [x, y] or all [x, y, z] (3-D, within the altitude "
                     "band)"),
            "altitude"),

      threeD(section("altitude", Type::Section,
                     "3-D: the band of altitudes the members' centres must keep to")),
      threeD(key("altitude.floor", Type::Number, in<&S::altitude, &A::floor>, 0.0, kPosition, "m",
                 "the lowest altitude (the ground: 0)")),
      withDefaultText(withRule(threeD(key("altitude.ceiling", Type::Number,
                                          in<&S::altitude, &A::ceiling>, {}, kPosition, "m",
                                          "the highest altitude")),
                               "> altitude.floor"),
                      "none"),

      withRule(section("obstacles", Type::List, "dynamic obstacles, point-like with a body radius"),
               "at most 10000 entries"),
      withZ(withRule(key("obstacles[i].position", Type::Point, entry<&S::obstacles, &O::position>,
                         Vec2(0, 0), kPosition, "m", "the start"),
                     "not with intercept_distance"),
            "altitude"),
      withZ(withDefaultText(withRule(key("obstacles[i].velocity", Type::Point, nullptr, {},
                                         kVelocity, "m/s",
                                         "[vx, vy], instead of `speed` and `heading_deg`"),
                                     "either velocity or speed with heading_deg"),
                            "none"),
            "climb_rate"),
      withDefaultText(
          withRule(key("obstacles[i].speed", Type::Number, entry<&S::obstacles, &O::speed>, {},
                       kSpeedOrZero, "m/s", "the speed along `heading_deg`"),
                   "required with heading_deg"),
          "none"),
      withDefaultText(withRule(key("obstacles[i].heading_deg", Type::Angle,
                                   entry<&S::obstacles, &O::heading>, {}, kAny, "deg",
                                   "the direction of motion (also for speed 0, so that `--set "
                                   "obstacles[i].speed=V` keeps it)"),
                               "required with speed"),
                      "none"),
      key("obstacles[i].radius", Type::Number, entry<&S::obstacles, &O::radius>, 0.5, kSize,
          "m", "the body radius (collision checking)"),
      withDefaultText(
          withRule(key("obstacles[i].intercept_distance", Type::Number,
                       entry<&S::obstacles, &O::intercept_distance>, 0.0, kDistance, "m",
                       "start this far from the swarm centre, placed to meet the centre's "
                       "straight path when the centre gets there"),
                   "not with position"),
          "none (position)"),
      withDefaultText(withRule(threeD(key("obstacles[i].altitude", Type::Number,
                                          entry<&S::obstacles, &O::altitude>, {}, kPosition, "m",
                                          "3-D: the body centre's altitude at the start")),
                               "or as position's z"),
                      "the swarm's altitude"),
      withRule(threeD(key("obstacles[i].climb_rate", Type::Number,
                          entry<&S::obstacles, &O::climb_rate>, 0.0, kVelocity, "m/s",
                          "3-D: the vertical speed (positive up)")),
               "or as velocity's z"),
      threeD(choice("obstacles[i].shape", nullptr, std::string("sphere"), {"sphere", "cylinder"},
                    "3-D: the body, a sphere of `radius` or a vertical cylinder of it")),
      withDefaultText(
          onlyWith(threeD(key("obstacles[i].height", Type::Number,
                              entry<&S::obstacles, &O::height>, {}, kSize, "m",
                              "3-D: the cylinder's height, centred on its altitude")),
                   "shape", cylinder),
          "required"),

      withRule(section("static_obstacles", Type::List, "buildings in the FCL world"),
               "at most 10000 entries"),
      withDefaultText(choice("static_obstacles[i].type", nullptr, {}, {"box", "cylinder", "sphere"},
                             "the shape"),
                      "required"),
      withZ(key("static_obstacles[i].center", Type::Point, entry<&S::static_obstacles, &B::center>,
                Vec2(0, 0), kPosition, "m", "the footprint's centre"),
            "altitude"),
      withRule(threeD(key("static_obstacles[i].altitude", Type::Number,
                          entry<&S::static_obstacles, &B::altitude>, 0.0, kPosition, "m",
                          "3-D: the altitude of a box's or a cylinder's base, of a sphere's "
                          "centre (2-D scenarios centre every building on z = 0)")),
               "or as center's z"),
      onlyWith(key("static_obstacles[i].size", Type::Vector3, entry<&S::static_obstacles, &B::size>,
                   Eigen::Vector3d(1, 1, 1), kSize, "m", "a box's edge lengths (x, y, z)"),
               "type", box),
      onlyWith(key("static_obstacles[i].yaw_deg", Type::Angle, entry<&S::static_obstacles, &B::yaw>,
                   0.0, kAny, "deg", "a box's rotation"),
               "type", box),
      onlyWith(
          key("static_obstacles[i].radius", Type::Number, entry<&S::static_obstacles, &B::radius>,
              1.0, kSize, "m", "a cylinder's or a sphere's radius"),
          "type", round),
      onlyWith(
          key("static_obstacles[i].height", Type::Number, entry<&S::static_obstacles, &B::height>,
              10.0, kSize, "m", "a cylinder's height"),
          "type", cylinder),

      section("sensing", Type::Section, "what each member's Lidar measures (perfect by default)"),
      key("sensing.detection_range", Type::Number, in<&S::sensing, &R::detection_range>, 50.0,
          kDistance, "m", "R_d: an obstacle is seen when a member is this close, centre to centre"),
      withRule(
          key("sensing.avoid_distance", Type::Number, in<&S::sensing, &R::avoid_distance>, 30.0,
              kDistance, "m", "D_a: the swarm starts avoiding when a member is this close to an obstacle, surface to "
              "surface (once the obstacle is seen)"),
          "<= sensing.detection_range"),
      key("sensing.avoid_lead_time", Type::Number, in<&S::sensing, &R::avoid_lead_time>, 0.0,
          kDurationOrZero, "s",
          "D_a grows by this times the obstacle's perceived speed (a faster obstacle is avoided "
          "earlier; the paper's prototype: D_a = 60 m, 1 s); the obstacle must still be within "
          "R_d"),
      key("sensing.release_window", Type::Number, in<&S::sensing, &R::release_window>, 3.0,
          kDurationOrZero, "s",
          "a member that has an obstacle behind it and outside D_a stays avoiding while the "
          "obstacle, at its closing rate, would come within D_a within this time (a fast chaser); "
          "0: outside D_a is enough"),
      key("sensing.release_guided", Type::Integer, in<&S::sensing, &R::release_guided>, 1,
          Range{0, false, 1, false}, "",
          "1: a member is released only if the obstacle also recedes from the velocity its "
          "guidance would give it (it is not turned or sped back into it); 0: its present "
          "velocity alone"),
      key("sensing.range_noise", Type::Number, in<&S::sensing, &R::range_noise>, 0.0, kDistanceOrZero,
          "m", "standard deviation of a measured range"),
      key("sensing.bearing_noise_deg", Type::Angle, in<&S::sensing, &R::bearing_noise>, 0.0,
          kNoiseAngle, "deg", "standard deviation of a measured bearing"),
      key("sensing.dropout", Type::Probability, in<&S::sensing, &R::dropout>, 0.0, kUnitInterval,
          "", "probability that one measurement is missed"),
      key("sensing.process_noise", Type::Number, in<&S::sensing, &R::process_noise>, 1.0,
          kGain, "m/s²", "the Kalman filter's process noise (unmodelled acceleration)"),
      key("sensing.track_timeout", Type::Number, in<&S::sensing, &R::track_timeout>, 1.0, kDuration,
          "s", "a track not updated for longer is dropped"),

      section("safety", Type::Section,
              "safeguard distances (violations are counted, not collisions)"),
      key("safety.d_obs", Type::Number, in<&S::safety, &F::d_obs>, 16.0, kDistanceOrZero, "m",
          "D_obs, to obstacles, surface to surface"),
      key("safety.d_v2v", Type::Number, in<&S::safety, &F::d_v2v>, 0.5, kDistanceOrZero, "m",
          "D_v2v, between members, surface to surface"),
      withDefaultText(threeD(key("safety.d_obs_vertical", Type::Number,
                                 in<&S::safety, &F::d_obs_vertical>, {}, kDistance, "m",
                                 "3-D: the safeguard's vertical extent around an obstacle (a "
                                 "vertical offset counts d_obs / this times its metres)")),
                      "safety.d_obs"),

      section("guidance", Type::Section, "the shared NOMINAL guidance (docs/e2coop.md)"),
      key("guidance.lookahead", Type::Number, in<&S::guidance, &G::lookahead>, 20.0, kDistance, "m",
          "how far ahead of its slot a member steers"),
      key("guidance.goal_tolerance", Type::Number, in<&S::guidance, &G::goal_tolerance>, 5.0,
          kDistance, "m", "the flight ends when the swarm centre is this close to the destination"),
      key("guidance.speed_gain", Type::Number, in<&S::guidance, &G::speed_gain>, 0.1, kGain,
          "1/s", "along-track slot error to speed correction"),
      key("guidance.max_speed_ratio", Type::Number, in<&S::guidance, &G::max_speed_ratio>, 0.2,
          kUnitInterval, "", "the nominal speed stays within v_s (1 ± this)"),
      key("guidance.max_turn_rate_deg", Type::Number, in<&S::guidance, &G::max_turn_rate_deg>, 30.0,
          kTurnRate, "deg/s", "the nominal turn-rate limit"),
      key("guidance.separation_margin", Type::Number, in<&S::guidance, &G::separation_margin>, 2.0,
          kDistanceOrZero, "m",
          "members' centres keep D_v2v + 2 uav_radius + this apart (D_v2v is between "
          "surfaces), and this from buildings' surfaces"),
      key("guidance.separation_horizon", Type::Number, in<&S::guidance, &G::separation_horizon>,
          3.0, kDurationOrZero, "s", "how far ahead the guidance looks for crowding"),
      key("guidance.separation_gain", Type::Number, in<&S::guidance, &G::separation_gain>, 1.0,
          kGain, "", "weight of the crowding cost; 0 turns the separation off"),
      threeD(key("guidance.altitude_gain", Type::Number, in<&S::guidance, &G::altitude_gain>, 0.5,
                 kGain, "1/s",
                 "3-D: a member's altitude error to its slot, turned into a climb rate (within "
                 "the vehicle's limits)")),

      section("communication", Type::Section, "the members' broadcasts of state and measurements"),
      key("communication.loss", Type::Probability, in<&S::communication, &C::loss>, 0.0,
          kUnitInterval, "", "probability that one message is lost, per receiver"),
      withRule(key("communication.latency", Type::Number, in<&S::communication, &C::latency>, 0.0,
                   kDurationOrZero, "s", "delay of every message (rounded up to whole steps)"),
               "< max_time"),
  };
}

// ---- Texts -------------------------------------------------------------------------------------

using detail::formatNumber;
using detail::joinList;

// "> 0", ">= 0", "[0, 1)", "1..1000", "" (no bound).
std::string rangeText(const ScenarioKeySpec& k) {
  if (k.type == Type::Integer) return formatNumber(k.min) + ".." + formatNumber(k.max);
  if (k.hasMin() && k.hasMax()) {
    return std::string(k.minOpen ? "(" : "[") + formatNumber(k.min) + ", " + formatNumber(k.max) +
           (k.maxOpen ? ")" : "]");
  }
  if (k.hasMin()) return (k.minOpen ? "> " : ">= ") + formatNumber(k.min);
  if (k.hasMax()) return (k.maxOpen ? "< " : "<= ") + formatNumber(k.max);
  return "";
}

std::string vectorText(const double* v, int n) {
  std::string text = "[";
  for (int i = 0; i < n; ++i) text += (i ? ", " : "") + formatNumber(v[i]);
  return text + "]";
}

}  // namespace

std::string ScenarioKeySpec::parent() const {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string ScenarioKeySpec::name() const {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

const std::vector<ScenarioKeySpec>& scenarioSchema() {
  static const std::vector<ScenarioKeySpec> schema = declare();
  return schema;
}

const ScenarioKeySpec* findScenarioKey(const std::string& path) {
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (k.path == path) return &k;
  }
  return nullptr;
}

std::vector<const ScenarioKeySpec*> scenarioSectionKeys(const std::string& parent) {
  std::vector<const ScenarioKeySpec*> keys;
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (k.parent() == parent) keys.push_back(&k);
  }
  return keys;
}

std::string scenarioKeyTypeText(const ScenarioKeySpec& k) {
  switch (k.type) {
    case Type::Text:
      return "text";
    case Type::Choice:
      return "choice";
    case Type::Integer:
      return "integer";
    case Type::Number:
    case Type::Angle:
      return "number";
    case Type::Probability:
      return "probability";
    case Type::Point:
      return k.zKey.empty() ? "[x, y]" : "[x, y] or [x, y, z]";
    case Type::Vector3:
      return "[x, y, z]";
    case Type::PointList:
      return k.zKey.empty() ? "list of [x, y]" : "list of [x, y] or [x, y, z]";
    case Type::Section:
      return "map";
    case Type::List:
      return "list of maps";
  }
  return "";
}

std::string scenarioKeyDefaultText(const ScenarioKeySpec& k) {
  if (!k.defaultText.empty()) return k.defaultText;
  struct Text {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(int i) const { return std::to_string(i); }
    std::string operator()(double d) const { return formatNumber(d); }
    std::string operator()(const Vec2& v) const { return vectorText(v.data(), 2); }
    std::string operator()(const Eigen::Vector3d& v) const { return vectorText(v.data(), 3); }
    std::string operator()(const std::vector<Vec2>& v) const { return v.empty() ? "none" : "…"; }
  };
  return std::visit(Text{}, k.value);
}

std::string scenarioKeyValidText(const ScenarioKeySpec& k) {
  std::vector<std::string> parts;
  if (k.type == Type::Choice) parts.push_back(joinList(k.choices, ", "));
  const std::string range = rangeText(k);
  const bool vector =
      k.type == Type::Vector3 || k.type == Type::Point || k.type == Type::PointList;
  if (!range.empty()) parts.push_back(vector ? "each " + range : range);
  if (!k.rule.empty()) parts.push_back(k.rule);
  if (!k.onlyKey.empty())
    parts.push_back("only with " + k.onlyKey + ": " + joinList(k.onlyValues, ", "));
  if (!k.zKey.empty()) parts.push_back("z: " + k.zKey + " (3-D)");
  if (k.threeD) parts.push_back("3-D");
  return joinList(parts, "; ");
}

std::vector<std::string> scenarioKeys() {
  std::vector<std::string> keys;
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (!k.isSection()) keys.push_back(k.path);
  }
  return keys;
}

std::string scenarioKeysMarkdown() {
  std::string table =
      "| key | type | default | valid | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    const std::string path = k.type == Type::List ? k.path + "[i]" : k.path;
    const std::string cell = k.isSection() ? "**`" + path + "`**" : "`" + path + "`";
    table += "| " + cell + " | " + scenarioKeyTypeText(k) + " | " + scenarioKeyDefaultText(k) +
             " | " + scenarioKeyValidText(k) + " | " + k.unit + " | " + k.meaning + " |\n";
  }
  return table;
}

}  // namespace e2coop
