// The scenario file: the documented example, defaults, every validation rule, `--set` overrides and
// the derived quantities (initial positions, obstacle velocity).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sys/stat.h>
#include <unistd.h>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "e2coop/errors.hpp"
#include "e2coop/scenario.hpp"
#include "yaml_paths.hpp"

namespace e2coop {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The example of INTERFACES.md, verbatim.
const char* const kExample = R"(name: obstacle_in_front
time_step: 0.2          # s, the planning period
max_time: 120           # s, the flight is cut off (reached_goal false) after this
swarm:
  count: 5              # N
  formation: circle     # members equally spaced on a circle (or `members:` with explicit positions)
  radius: 20            # tau, m
  center: [0, 0]
  heading_deg: 0
  speed: 10             # v_s, m/s
  destination: [400, 0]
  uav_radius: 0.3       # m, for collision checking
  vehicle: quad_industrial   # energy-model preset
obstacles:              # point-like dynamic obstacles
  - position: [200, 0]
    velocity: [-5, 0]   # or `speed:` plus `heading_deg:`
    radius: 0.5
static_obstacles: []    # boxes / cylinders / spheres for FCL (buildings), optional
sensing:
  detection_range: 50   # R_d
  avoid_distance: 30    # D_a
safety:
  d_obs: 16             # D_obs, safeguard distance to obstacles (also the violation threshold)
  d_v2v: 0.5            # D_v2v, safeguard distance between members
)";

// Runs `parse` expecting an InputError and returns its message.
template <typename F>
std::string errorOf(F parse) {
  try {
    parse();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

std::string parseError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return errorOf([&] { parseScenario(yaml, "test.yaml", overrides); });
}

// (The table is generated from the schema; test_scenario_schema checks it is the generated one.)
TEST(ScenarioKeys, DocsScenarioMdNamesEveryKeyTheLoaderAccepts) {
  std::ifstream in(std::string(E2COOP_SOURCE_DIR) + "/docs/scenario.md");
  ASSERT_TRUE(in) << "docs/scenario.md";
  std::set<std::string> documented;
  for (std::string line; std::getline(in, line);) {
    // Table rows whose first cell is a key in backticks: "| `swarm.count` | ...".
    if (line.rfind("| `", 0) != 0 && line.rfind("| **`", 0) != 0) continue;
    const auto open = line.find('`'), close = line.find('`', open + 1);
    const std::string key = line.substr(open + 1, close - open - 1);
    if (line.rfind("| **`", 0) == 0) continue;  // a section heading (swarm, obstacles[i], ...)
    documented.insert(key);
  }
  const auto keys = scenarioKeys();
  const std::set<std::string> accepted(keys.begin(), keys.end());
  for (const auto& k : accepted) EXPECT_TRUE(documented.count(k)) << k << " is not in docs/scenario.md";
  for (const auto& k : documented) EXPECT_TRUE(accepted.count(k)) << k << " is documented but not accepted";
  EXPECT_GE(accepted.size(), 40u) << accepted.size();  // 44 today
}

TEST(ScenarioParse, InterfacesExample) {
  const Scenario s = parseScenario(kExample, "scenarios/front.yaml");
  EXPECT_EQ(s.name, "obstacle_in_front");
  EXPECT_EQ(s.file, "scenarios/front.yaml");
  EXPECT_DOUBLE_EQ(s.time_step, 0.2);
  EXPECT_DOUBLE_EQ(s.max_time, 120.0);
  EXPECT_EQ(s.swarm.count, 5);
  EXPECT_EQ(s.swarm.formation, "circle");
  EXPECT_DOUBLE_EQ(s.swarm.radius, 20.0);
  EXPECT_EQ(s.swarm.center, Vec2(0, 0));
  EXPECT_DOUBLE_EQ(s.swarm.heading, 0.0);
  EXPECT_DOUBLE_EQ(s.swarm.speed, 10.0);
  EXPECT_EQ(s.swarm.destination, Vec2(400, 0));
  EXPECT_DOUBLE_EQ(s.swarm.uav_radius, 0.3);
  EXPECT_EQ(s.swarm.vehicle, "quad_industrial");
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].position, Vec2(200, 0));
  EXPECT_DOUBLE_EQ(s.obstacles[0].speed, 5.0);
  EXPECT_NEAR(s.obstacles[0].heading, kPi, 1e-12);
  EXPECT_NEAR((s.obstacles[0].velocity() - Vec2(-5, 0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius, 0.5);
  EXPECT_TRUE(s.static_obstacles.empty());
  EXPECT_DOUBLE_EQ(s.sensing.detection_range, 50.0);
  EXPECT_DOUBLE_EQ(s.sensing.avoid_distance, 30.0);
  EXPECT_DOUBLE_EQ(s.safety.d_obs, 16.0);
  EXPECT_DOUBLE_EQ(s.safety.d_v2v, 0.5);
}

TEST(ScenarioParse, DefaultsForEmptyDocument) {
  const Scenario defaults;
  for (const char* text : {"", "{}", "swarm:\nobstacles:\n"}) {
    SCOPED_TRACE(text);
    const Scenario s = parseScenario(text, "dir/my_case.yaml");
    EXPECT_EQ(s.name, "my_case");  // the file's stem
    EXPECT_DOUBLE_EQ(s.time_step, defaults.time_step);
    EXPECT_DOUBLE_EQ(s.max_time, defaults.max_time);
    EXPECT_EQ(s.swarm.count, defaults.swarm.count);
    EXPECT_EQ(s.swarm.formation, "circle");
    EXPECT_DOUBLE_EQ(s.swarm.radius, defaults.swarm.radius);
    EXPECT_EQ(s.swarm.destination, defaults.swarm.destination);
    EXPECT_EQ(s.swarm.vehicle, defaults.swarm.vehicle);
    EXPECT_TRUE(s.obstacles.empty());
    EXPECT_TRUE(s.static_obstacles.empty());
    EXPECT_DOUBLE_EQ(s.sensing.detection_range, defaults.sensing.detection_range);
    EXPECT_DOUBLE_EQ(s.safety.d_obs, defaults.safety.d_obs);
    EXPECT_DOUBLE_EQ(s.guidance.lookahead, defaults.guidance.lookahead);
    EXPECT_DOUBLE_EQ(s.guidance.max_turn_rate_deg, defaults.guidance.max_turn_rate_deg);
  }
}

TEST(ScenarioParse, GuidanceAndAnglesInDegrees) {
  const Scenario s = parseScenario(R"(
swarm: {heading_deg: 90, destination: [0, 400]}
guidance: {lookahead: 15, goal_tolerance: 2, speed_gain: 0.3, max_speed_ratio: 0.5,
           max_turn_rate_deg: 45}
)",
                                   "t.yaml");
  EXPECT_NEAR(s.swarm.heading, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.guidance.lookahead, 15);
  EXPECT_DOUBLE_EQ(s.guidance.goal_tolerance, 2);
  EXPECT_DOUBLE_EQ(s.guidance.speed_gain, 0.3);
  EXPECT_DOUBLE_EQ(s.guidance.max_speed_ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.guidance.max_turn_rate_deg, 45);  // stays in degrees, as its name says
}

TEST(ScenarioParse, StaticObstacles) {
  const Scenario s = parseScenario(R"(
static_obstacles:
  - {type: box, center: [10, 20], size: [4, 5, 30], yaw_deg: 90}
  - {type: cylinder, center: [-5, 0], radius: 3, height: 12}
  - {type: sphere, center: [1, 1], radius: 2}
)",
                                   "t.yaml");
  ASSERT_EQ(s.static_obstacles.size(), 3u);
  const auto& box = s.static_obstacles[0];
  EXPECT_EQ(box.shape, StaticObstacleSpec::Shape::Box);
  EXPECT_EQ(box.center, Vec2(10, 20));
  EXPECT_EQ(box.size, Eigen::Vector3d(4, 5, 30));
  EXPECT_NEAR(box.yaw, kPi / 2, 1e-12);
  const auto& cylinder = s.static_obstacles[1];
  EXPECT_EQ(cylinder.shape, StaticObstacleSpec::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(cylinder.radius, 3);
  EXPECT_DOUBLE_EQ(cylinder.height, 12);
  EXPECT_EQ(s.static_obstacles[2].shape, StaticObstacleSpec::Shape::Sphere);
  EXPECT_DOUBLE_EQ(s.static_obstacles[2].radius, 2);
}

TEST(ScenarioParse, VelocityAndSpeedHeadingAreEquivalent) {
  const Scenario a = parseScenario("obstacles: [{position: [1, 2], velocity: [3, 4]}]", "t.yaml");
  const double deg = std::atan2(4.0, 3.0) * 180.0 / kPi;
  const Scenario b = parseScenario(
      "obstacles: [{position: [1, 2], speed: 5, heading_deg: " + std::to_string(deg) + "}]",
      "t.yaml");
  EXPECT_NEAR(a.obstacles[0].speed, 5.0, 1e-12);
  EXPECT_NEAR(a.obstacles[0].heading, b.obstacles[0].heading, 1e-6);
  EXPECT_NEAR((a.obstacles[0].velocity() - b.obstacles[0].velocity()).norm(), 0.0, 1e-5);
  EXPECT_NEAR((a.obstacles[0].velocity() - Vec2(3, 4)).norm(), 0.0, 1e-12);

  // A standing obstacle keeps its stated direction.
  const Scenario c = parseScenario("obstacles: [{speed: 0, heading_deg: 180}]", "t.yaml");
  EXPECT_NEAR(c.obstacles[0].heading, kPi, 1e-12);
  EXPECT_EQ(c.obstacles[0].velocity().norm(), 0.0);
}

TEST(ScenarioPositions, CircleFormation) {
  const Scenario s = parseScenario(
      "swarm: {count: 4, radius: 10, center: [1, 2], heading_deg: 90, destination: [1, 400]}",
      "t.yaml");
  const std::vector<Vec2> p = s.initialPositions();
  ASSERT_EQ(p.size(), 4u);
  // Member 0 straight ahead of the centre (heading +y), the rest counter-clockwise.
  const std::vector<Vec2> expected = {{1, 12}, {-9, 2}, {1, -8}, {11, 2}};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR((p[i] - expected[i]).norm(), 0.0, 1e-9) << "member " << i;
  }
}

TEST(ScenarioPositions, SingleMemberIsAtTheCentre) {
  const Scenario s = parseScenario("swarm: {count: 1, radius: 0, center: [3, 4]}", "t.yaml");
  ASSERT_EQ(s.initialPositions().size(), 1u);
  EXPECT_EQ(s.initialPositions()[0], Vec2(3, 4));
}

TEST(ScenarioPositions, ExplicitMembers) {
  const Scenario s = parseScenario(
      "swarm: {formation: members, members: [[0, 0], [2, 0], [1, 3]], destination: [100, 0]}",
      "t.yaml");
  EXPECT_EQ(s.swarm.count, 3);
  EXPECT_NEAR((s.swarm.center - Vec2(1, 1)).norm(), 0.0, 1e-12);  // the centroid
  const std::vector<Vec2> p = s.initialPositions();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[2], Vec2(1, 3));
  // count may be given when it agrees.
  EXPECT_EQ(
      parseScenario("swarm: {formation: members, count: 2, members: [[0, 0], [2, 0]]}", "t.yaml")
          .swarm.count,
      2);
}

TEST(ScenarioLoad, FromFileUsesStemAsDefaultName) {
  const std::string path = testing::TempDir() + "e2coop_stem_case.yaml";
  {
    std::ofstream out(path);
    out << "swarm:\n  count: 3\n";
  }
  const Scenario s = loadScenario(path, {"swarm.count=4"});
  EXPECT_EQ(s.name, "e2coop_stem_case");
  EXPECT_EQ(s.file, path);
  EXPECT_EQ(s.swarm.count, 4);

  {
    std::ofstream out(path);
    out << kExample;
  }
  EXPECT_EQ(loadScenario(path).name, "obstacle_in_front");
  std::remove(path.c_str());
}

TEST(ScenarioLoad, UnreadableFile) {
  EXPECT_EQ(errorOf([] { loadScenario("no/such.yaml"); }),
            "no/such.yaml: (file): cannot be read (No such file or directory)");
  const std::string dir = testing::TempDir();
  const std::string msg = errorOf([&] { loadScenario(dir); });
  EXPECT_NE(msg.find(dir + ": (file): expected a regular file, got a directory"),
            std::string::npos)
      << msg;
}

// Issue 15 item 4: /dev/zero grew until the kernel killed the process and a FIFO blocked for
// ever; a file over the cap was read whole.
TEST(ScenarioLoad, RefusesDevicesFifosAndOversizedFiles) {
  EXPECT_EQ(errorOf([] { loadScenario("/dev/zero"); }),
            "/dev/zero: (file): expected a regular file, got a device");
  const std::string fifo = testing::TempDir() + "e2coop_fifo_" + std::to_string(::getpid());
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(errorOf([&] { loadScenario(fifo); }),
            fifo + ": (file): expected a regular file, got a FIFO");
  std::remove(fifo.c_str());
  const std::string big = testing::TempDir() + "e2coop_big_" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream out(big, std::ios::binary);
    out << "name: x\n";
    out << std::string(kMaxInputFileBytes, '#');
  }
  EXPECT_EQ(errorOf([&] { loadScenario(big); }),
            big + ": (file): expected at most 16 MiB, got " +
                std::to_string(kMaxInputFileBytes + 8) + " bytes");
  std::remove(big.c_str());
}

// Issue 15 item 4: a 5 MB unknown key took 57 s and 858 MB (a full edit-distance matrix per
// candidate) and was echoed whole; control characters went to the terminal as they were.
TEST(ScenarioLoad, HugeUnknownKeyIsFastAndItsMessageShort) {
  const std::string key(5 << 20, 'k');
  // An explicit key: yaml-cpp refuses an implicit one over 1024 characters.
  const std::string msg = parseError("? " + key + "\n: 1\n");
  EXPECT_EQ(msg, "test.yaml: " + std::string(80, 'k') + "... (" + std::to_string(key.size()) +
                     " bytes): unknown key (valid keys: name, time_step, max_time, dimensions, swarm, "
                     "altitude, obstacles, static_obstacles, sensing, safety, guidance, "
                     "communication)");
  const std::string value(300, 'v');
  EXPECT_EQ(parseError("swarm: {formation: \"" + value + "\"}"),
            "test.yaml: swarm.formation: expected one of circle, members, got '" +
                std::string(80, 'v') + "... (300 bytes)'");
  const std::string escaped = parseError("swarm: {formation: \"a\\x1b[31mred\\u0007\"}\n");
  EXPECT_EQ(escaped.find('\x1b'), std::string::npos) << escaped;
  EXPECT_EQ(escaped.find('\x07'), std::string::npos) << escaped;
  EXPECT_NE(escaped.find("a\\x1b[31mred\\x07"), std::string::npos) << escaped;
  EXPECT_EQ(detail::nearestKey(std::string(300, 'c'), {"count"}), "");
  EXPECT_EQ(detail::nearestKey("cuont", {"count", std::string(100000, 'x')}), "count");
}

TEST(InputErrorFormat, QuotedInputIsCutAndEscaped) {
  EXPECT_EQ(quoteInput("abc"), "abc");
  EXPECT_EQ(quoteInput("a\tb\x7f"), "a\\x09b\\x7f");
  EXPECT_EQ(quoteInput(std::string(200, 'x')), std::string(200, 'x'));
  EXPECT_EQ(quoteInput(std::string(201, 'x')), std::string(80, 'x') + "... (201 bytes)");
  const InputError e(std::string(1000, 'f'), std::string(1000, 'k'), std::string(100000, 'e'));
  EXPECT_LT(std::string(e.what()).size(), 2500u);
}

// Issue 15 item 4: 3.7 M static obstacles ended in std::bad_alloc (exit 1, no file named).
TEST(ScenarioValidation, ListLengthsAreCapped) {
  std::string many = "static_obstacles:\n";
  for (int i = 0; i < 10001; ++i) many += "  - {type: sphere}\n";
  EXPECT_EQ(parseError(many),
            "test.yaml: static_obstacles: expected a list of at most 10000 entries, got 10001");
  std::string moving = "obstacles:\n";
  for (int i = 0; i < 10001; ++i) moving += "  - {speed: 0, heading_deg: 0}\n";
  EXPECT_EQ(parseError(moving),
            "test.yaml: obstacles: expected a list of at most 10000 entries, got 10001");
}

// Issue 15 item 5: swarm.speed=1e308 or a centre at -1e308 passed the loader and failed in flight
// (exit 1); obstacles[0].speed=1e308 gave a null distance.
TEST(ScenarioValidation, PhysicalRangesAreCheckedAtLoadTime) {
  EXPECT_EQ(parseError(kExample, {"swarm.speed=1e308"}),
            "--set: swarm.speed: expected a number in (0, 1000], got 1e+308");
  EXPECT_EQ(parseError(kExample, {"swarm.center=[-1e308, 0]"}),
            "--set: swarm.center[0]: expected a finite number >= -1e+07, got '-1e308'");
  EXPECT_EQ(parseError(kExample, {"obstacles[0].speed=1e308"}),
            "--set: obstacles[0].speed: expected a number in [0, 1000], got 1e+308");
  EXPECT_EQ(parseError(kExample, {"swarm.destination=[1e8, 0]"}),
            "--set: swarm.destination[0]: expected a number in [-1e+07, 1e+07], got 1e+08");
  EXPECT_EQ(parseError(kExample, {"swarm.radius=1e300"}),
            "--set: swarm.radius: expected a number in [0, 1e+07], got 1e+300");
  EXPECT_EQ(parseError(kExample, {"max_time=1e300"}),
            "--set: max_time: expected a number in (0, 864000], got 1e+300");
  EXPECT_EQ(parseError("obstacles: [{velocity: [1e308, 0]}]"),
            "test.yaml: obstacles[0].velocity[0]: expected a number in [-1000, 1000], got 1e+308");
  EXPECT_EQ(parseError("static_obstacles: [{type: box, size: [1, 1, 1e9]}]"),
            "test.yaml: static_obstacles[0].size[2]: expected a number in (0, 100000], got 1e+09");
  EXPECT_EQ(parseError("swarm: {formation: members, members: [[0, 0], [2e7, 0]]}"),
            "test.yaml: swarm.members[1][0]: expected a number in [-1e+07, 1e+07], got 2e+07");
  EXPECT_EQ(parseError("swarm: {formation: members, members: [[0, 0], [-2e7, 0]]}"),
            "test.yaml: swarm.members[1][0]: expected a finite number >= -1e+07, got '-2e7'");
  // The bounds themselves are valid.
  EXPECT_DOUBLE_EQ(parseScenario(kExample, "t.yaml", {"swarm.speed=1000"}).swarm.speed, 1000.0);
}

TEST(ScenarioLoad, YamlSyntaxErrorNamesLineAndColumn) {
  const std::string msg = parseError("swarm:\n  count: [1, 2\n");
  EXPECT_EQ(msg.rfind("test.yaml: (yaml): invalid YAML at line ", 0), 0u) << msg;
  EXPECT_NE(msg.find("column"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

// Every invalid input names the file and the key path, on one line.
TEST(ScenarioValidation, EachInvalidInputNamesFileAndKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  const std::vector<Case> cases = {
      {"[1, 2]", "(file)"},
      {"name: ''", "name"},
      {"name: [a]", "name"},
      {"time_step: 0", "time_step"},
      {"time_step: -0.1", "time_step"},
      {"time_step: .nan", "time_step"},
      {"max_time: .inf", "max_time"},
      {"max_time: 0.1", "max_time"},
      {"max_time: 0.2", "max_time"},
      {"swarm: 5", "swarm"},
      {"swarm: {count: abc}", "swarm.count"},
      {"swarm: {count: 0}", "swarm.count"},
      {"swarm: {count: 2.5}", "swarm.count"},
      {"swarm: {formation: line}", "swarm.formation"},
      {"swarm: {speed: 0}", "swarm.speed"},
      {"swarm: {speed: -3}", "swarm.speed"},
      {"swarm: {uav_radius: 0}", "swarm.uav_radius"},
      {"swarm: {radius: -1}", "swarm.radius"},
      {"swarm: {radius: 0}", "swarm.radius"},
      {"swarm: {count: 5, radius: 0.4, uav_radius: 0.3}", "swarm.radius"},  // members overlap
      {"swarm: {center: [1]}", "swarm.center"},
      {"swarm: {center: [1, 2, 3, 4]}", "swarm.center"},
      {"swarm: {center: 5}", "swarm.center"},
      {"swarm: {center: [1, x]}", "swarm.center[1]"},
      {"swarm: {destination: [0, .nan]}", "swarm.destination[1]"},
      {"swarm: {destination: [3, 0]}", "swarm.destination"},  // within goal_tolerance of the centre
      {"swarm: {destination: [0, 0]}", "swarm.destination"},
      {"swarm: {vehicle: ''}", "swarm.vehicle"},
      {"swarm: {formation: members}", "swarm.members"},
      {"swarm: {formation: members, members: []}", "swarm.members"},
      {"swarm: {formation: members, members: [[0, 0], [0.5, 0]]}", "swarm.members[1]"},
      {"swarm: {formation: members, members: [[0, 0], [5]]}", "swarm.members[1]"},
      {"swarm: {formation: members, count: 3, members: [[0, 0], [5, 0]]}", "swarm.count"},
      {"swarm: {formation: members, center: [0, 0], members: [[0, 0]]}", "swarm.center"},
      {"swarm: {members: [[0, 0]]}", "swarm.members"},  // members without formation: members
      {"obstacles: 3", "obstacles"},
      {"obstacles: [5]", "obstacles[0]"},
      {"obstacles: [{position: [0, 0]}]", "obstacles[0]"},                            // no motion
      {"obstacles: [{velocity: [1, 0], speed: 1, heading_deg: 0}]", "obstacles[0]"},  // both
      {"obstacles: [{velocity: [1, 0], heading_deg: 0}]", "obstacles[0]"},
      {"obstacles: [{heading_deg: 30}]", "obstacles[0].speed"},
      {"obstacles: [{speed: 2}]", "obstacles[0].heading_deg"},
      {"obstacles: [{speed: -1, heading_deg: 0}]", "obstacles[0].speed"},
      {"obstacles: [{velocity: [1, 0]}, {velocity: [1, 0, 0, 0]}]", "obstacles[1].velocity"},
      {"obstacles: [{velocity: [1, 0], radius: 0}]", "obstacles[0].radius"},
      {"obstacles: [{velocity: [1, 0], position: [.inf, 0]}]", "obstacles[0].position[0]"},
      {"static_obstacles: [{center: [0, 0]}]", "static_obstacles[0].type"},
      {"static_obstacles: [{type: cone}]", "static_obstacles[0].type"},
      {"static_obstacles: [{type: box, size: [1, 0, 1]}]", "static_obstacles[0].size[1]"},
      {"static_obstacles: [{type: box, radius: 1}]", "static_obstacles[0].radius"},
      {"static_obstacles: [{type: cylinder, radius: -1}]", "static_obstacles[0].radius"},
      {"static_obstacles: [{type: cylinder, height: 0}]", "static_obstacles[0].height"},
      {"static_obstacles: [{type: sphere, radius: 0}]", "static_obstacles[0].radius"},
      {"sensing: {detection_range: 0}", "sensing.detection_range"},
      {"sensing: {avoid_distance: 0}", "sensing.avoid_distance"},
      {"sensing: {detection_range: 20, avoid_distance: 30}", "sensing.avoid_distance"},
      {"sensing: {avoid_lead_time: -1}", "sensing.avoid_lead_time"},
      {"safety: {d_obs: -1}", "safety.d_obs"},
      {"safety: {d_v2v: -0.1}", "safety.d_v2v"},
      {"guidance: {lookahead: 0}", "guidance.lookahead"},
      {"guidance: {goal_tolerance: 0}", "guidance.goal_tolerance"},
      {"guidance: {max_speed_ratio: 1}", "guidance.max_speed_ratio"},
      {"guidance: {max_turn_rate_deg: 0}", "guidance.max_turn_rate_deg"},
      {"safety: {d_obs: 1, d_obs: 2}", "safety.d_obs"},  // duplicate key
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml);
    const std::string msg = parseError(c.yaml);
    EXPECT_EQ(msg.rfind(std::string("test.yaml: ") + c.key + ": ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(ScenarioValidation, MessagesSayWhatWasExpected) {
  EXPECT_EQ(parseError("swarm: {count: abc}"),
            "test.yaml: swarm.count: expected an integer in [1, 1000], got 'abc'");
  EXPECT_EQ(parseError("swarm: {speed: .nan}"),
            "test.yaml: swarm.speed: expected a finite number > 0, got '.nan'");
  EXPECT_EQ(parseError("swarm: {center: [1, 2, 3, 4]}"),
            "test.yaml: swarm.center: expected [x, y] or [x, y, z], got a list of 4");
  // The presets are the schema's choices (the energy model's vehiclePresets()).
  EXPECT_EQ(parseError("swarm: {vehicle: quad}"),
            "test.yaml: swarm.vehicle: expected one of quad_consumer, quad_industrial, got 'quad'");
}

TEST(ScenarioValidation, UnknownKeySuggestsNearest) {
  EXPECT_EQ(parseError("swarm:\n  cuont: 3\n"),
            "test.yaml: swarm.cuont: unknown key (did you mean 'count'?)");
  EXPECT_EQ(parseError("obstacles: [{velocity: [1, 0], radus: 1}]"),
            "test.yaml: obstacles[0].radus: unknown key (did you mean 'radius'?)");
  EXPECT_EQ(parseError("sensing: {detection_rnge: 3}"),
            "test.yaml: sensing.detection_rnge: unknown key (did you mean 'detection_range'?)");
  EXPECT_EQ(parseError("safety: {zzz: 3}"),
            "test.yaml: safety.zzz: unknown key (valid keys: d_obs, d_v2v, d_obs_vertical)");
  EXPECT_EQ(parseError("swarmm: {}"), "test.yaml: swarmm: unknown key (did you mean 'swarm'?)");
}

TEST(ScenarioOverride, ScalarNestedAndSequenceValues) {
  const Scenario s = parseScenario(kExample, "t.yaml",
                                   {"swarm.count=8", "safety.d_obs=12", "swarm.center=[1, 2]",
                                    " time_step = 0.1", "name=renamed", "obstacles[0].radius=2"});
  EXPECT_EQ(s.swarm.count, 8);
  EXPECT_DOUBLE_EQ(s.safety.d_obs, 12);
  EXPECT_EQ(s.swarm.center, Vec2(1, 2));
  EXPECT_DOUBLE_EQ(s.time_step, 0.1);
  EXPECT_EQ(s.name, "renamed");
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius, 2);
}

TEST(ScenarioOverride, CreatesAbsentSections) {
  const Scenario s = parseScenario("", "t.yaml", {"guidance.lookahead=7", "swarm.speed=4"});
  EXPECT_DOUBLE_EQ(s.guidance.lookahead, 7);
  EXPECT_DOUBLE_EQ(s.swarm.speed, 4);
}

TEST(ScenarioOverride, MemberAndElementIndices) {
  const Scenario s = parseScenario("swarm: {formation: members, members: [[0, 0], [2, 0]]}",
                                   "t.yaml", {"swarm.members[1]=[0, 5]", "swarm.members[0][0]=1"});
  EXPECT_EQ(s.swarm.members[0], Vec2(1, 0));
  EXPECT_EQ(s.swarm.members[1], Vec2(0, 5));
}

TEST(ScenarioOverride, SpeedKeepsTheDirectionOfAVelocity) {
  const Scenario s = parseScenario(kExample, "t.yaml", {"obstacles[0].speed=3"});
  EXPECT_DOUBLE_EQ(s.obstacles[0].speed, 3);
  EXPECT_NEAR((s.obstacles[0].velocity() - Vec2(-3, 0)).norm(), 0.0, 1e-9);

  const Scenario diagonal =
      parseScenario("obstacles: [{velocity: [3, 4]}]", "t.yaml", {"obstacles[0].speed=10"});
  EXPECT_NEAR((diagonal.obstacles[0].velocity() - Vec2(6, 8)).norm(), 0.0, 1e-9);

  // Changing the direction keeps the speed.
  const Scenario turned =
      parseScenario("obstacles: [{velocity: [3, 4]}]", "t.yaml", {"obstacles[0].heading_deg=90"});
  EXPECT_NEAR((turned.obstacles[0].velocity() - Vec2(0, 5)).norm(), 0.0, 1e-9);

  // And on the speed form it is a plain assignment.
  const Scenario plain =
      parseScenario("obstacles: [{speed: 1, heading_deg: 90}]", "t.yaml", {"obstacles[0].speed=2"});
  EXPECT_NEAR((plain.obstacles[0].velocity() - Vec2(0, 2)).norm(), 0.0, 1e-9);
}

TEST(ScenarioOverride, SpeedOnAZeroVelocityUsesDirectionZero) {
  const Scenario s =
      parseScenario("obstacles: [{velocity: [0, 0]}]", "t.yaml", {"obstacles[0].speed=2"});
  EXPECT_NEAR((s.obstacles[0].velocity() - Vec2(2, 0)).norm(), 0.0, 1e-12);
}

TEST(ScenarioOverride, VelocityReplacesSpeedAndHeading) {
  const Scenario s = parseScenario("obstacles: [{speed: 1, heading_deg: 90}]", "t.yaml",
                                   {"obstacles[0].velocity=[0, -2]"});
  EXPECT_NEAR((s.obstacles[0].velocity() - Vec2(0, -2)).norm(), 0.0, 1e-12);
}

TEST(ScenarioOverride, Errors) {
  EXPECT_EQ(parseError(kExample, {"obstacles[3].speed=1"}),
            "--set: obstacles[3].speed: no such entry (obstacles has 1)");
  EXPECT_EQ(parseError("", {"obstacles[0].speed=1"}),
            "--set: obstacles[0].speed: no such entry (obstacles has 0)");
  EXPECT_EQ(parseError(kExample, {"swarm.cuont=3"}),
            "--set: swarm.cuont: unknown key (did you mean 'count'?)");
  EXPECT_EQ(parseError(kExample, {"obstacles[0].sped=3"}),
            "--set: obstacles[0].sped: unknown key (did you mean 'speed'?)");
  EXPECT_EQ(parseError(kExample, {"swarm.count"}),
            "--set: swarm.count: expected KEY=VALUE (e.g. swarm.count=8)");
  EXPECT_EQ(parseError(kExample, {"swarm.count.x=1"}),
            "--set: swarm.count.x: unknown key (swarm.count is a value, not a map)");
  EXPECT_EQ(parseError(kExample, {"swarm..count=1"}),
            "--set: swarm..count: expected a key path like swarm.count or obstacles[0].speed");
  EXPECT_EQ(parseError(kExample, {"obstacles[x].speed=1"}).rfind("--set: obstacles[x].speed: ", 0),
            0u);
  EXPECT_EQ(parseError(kExample, {"swarm.center=[1, 2"})
                .rfind("--set: swarm.center: expected a YAML value", 0),
            0u);
  // A bad value from --set is reported against --set, by the rules of the file.
  EXPECT_EQ(parseError(kExample, {"swarm.count=abc"}),
            "--set: swarm.count: expected an integer in [1, 1000], got 'abc'");
  EXPECT_EQ(parseError(kExample, {"obstacles[0].speed=-1"}),
            "--set: obstacles[0].speed: expected a finite number >= 0, got '-1'");
  EXPECT_EQ(parseError(kExample, {"swarm.center=[1]"}),
            "--set: swarm.center: expected [x, y] or [x, y, z], got a list of 1");
}

TEST(InputErrorFormat, OneLineFileKeyExpected) {
  const InputError e("a\nb.yaml", "swarm.count", "expected\nsomething");
  EXPECT_STREQ(e.what(), "a b.yaml: swarm.count: expected something");
  EXPECT_EQ(e.file(), "a b.yaml");
  EXPECT_EQ(e.key(), "swarm.count");
  EXPECT_STREQ(InputError("f.yaml", "", "cannot be read").what(), "f.yaml: (file): cannot be read");
}

TEST(YamlPaths, NearestKey) {
  const std::vector<std::string> keys = {"count", "formation", "radius", "center"};
  EXPECT_EQ(detail::nearestKey("cuont", keys), "count");
  EXPECT_EQ(detail::nearestKey("Radius", keys), "radius");
  EXPECT_EQ(detail::nearestKey("centre", keys), "center");
  EXPECT_EQ(detail::nearestKey("velocity", keys), "");
}

TEST(YamlPaths, ApplyOverrideWithoutSchema) {
  YAML::Node root = YAML::Load("a: {b: [1, {c: 2}]}");
  detail::applyOverride(root, "a.b[1].c=5", "--set");
  detail::applyOverride(root, "x.y=[1, 2]", "--set");  // no schema: new keys are created
  EXPECT_EQ(root["a"]["b"][1]["c"].as<int>(), 5);
  EXPECT_EQ(root["x"]["y"][1].as<int>(), 2);
  EXPECT_THROW(detail::applyOverride(root, "a.b[2]=1", "--set"), InputError);
  EXPECT_THROW(detail::applyOverride(root, "a.b.c=1", "--set"), InputError);  // b is a list
}

TEST(YamlPaths, PathSyntax) {
  const auto steps = detail::parsePath("obstacles[12].speed", "--set");
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0].key, "obstacles");
  EXPECT_TRUE(steps[1].isIndex());
  EXPECT_EQ(steps[1].index, 12u);
  EXPECT_EQ(steps[2].key, "speed");
  for (const char* bad : {"", ".a", "a.", "a..b", "[0]", "a[]", "a[-1]", "a]b", "a[0]b"}) {
    EXPECT_THROW(detail::parsePath(bad, "--set"), InputError) << bad;
  }
  EXPECT_TRUE(detail::isUnder("obstacles[0].speed", "obstacles[0]"));
  EXPECT_TRUE(detail::isUnder("obstacles[0]", "obstacles[0]"));
  EXPECT_FALSE(detail::isUnder("obstacles[0]", "obstacle"));
}

}  // namespace
}  // namespace e2coop

namespace e2coop {
namespace {

TEST(ScenarioIntercept, TheObstacleMeetsTheSwarmsPathWhenTheSwarmGetsThere) {
  const std::string yaml = R"(
swarm: {count: 3, radius: 10, speed: 10, destination: [400, 0]}
obstacles: [{intercept_distance: 200, speed: 10, heading_deg: -90}]
)";
  const Scenario s = parseScenario(yaml, "side.yaml");
  EXPECT_NEAR(s.obstacles[0].position.x(), 200 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.obstacles[0].position.y(), 200 / std::sqrt(2.0), 1e-9);
  // Both reach (141.4, 0) after 14.1 s.
  const double t = s.obstacles[0].position.x() / 10.0;
  EXPECT_NEAR((s.obstacles[0].position + s.obstacles[0].velocity() * t - Vec2(10.0 * t, 0)).norm(),
              0.0, 1e-9);
  // --set of the speed moves the start so the meeting still happens; a standing one waits ahead.
  const Scenario standing = parseScenario(yaml, "side.yaml", {"obstacles[0].speed=0"});
  EXPECT_NEAR((standing.obstacles[0].position - Vec2(200, 0)).norm(), 0.0, 1e-9);
}

TEST(ScenarioIntercept, PositionAndInterceptDistanceTogetherAreAnError) {
  try {
    parseScenario("obstacles: [{position: [1, 2], intercept_distance: 50, speed: 1, heading_deg: 0}]\n",
                  "side.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("side.yaml: obstacles[0].position"), std::string::npos)
        << e.what();
  }
}

// ----- Perception: sensing noise, dropout, communication (docs/e2coop.md, "Perception") -------

TEST(ScenarioPerception, PerfectSensingByDefault) {
  const Scenario s = parseScenario(kExample, "front.yaml");
  EXPECT_TRUE(s.perfectSensing());
  EXPECT_DOUBLE_EQ(s.sensing.range_noise, 0.0);
  EXPECT_DOUBLE_EQ(s.sensing.bearing_noise, 0.0);
  EXPECT_DOUBLE_EQ(s.sensing.dropout, 0.0);
  EXPECT_DOUBLE_EQ(s.communication.loss, 0.0);
  EXPECT_DOUBLE_EQ(s.communication.latency, 0.0);
  EXPECT_EQ(s.latencySteps(), 0);
  // The tracking keys alone leave sensing perfect: they only tune the filter.
  EXPECT_TRUE(parseScenario("sensing: {process_noise: 3, track_timeout: 2}", "t.yaml").perfectSensing());
}

TEST(ScenarioPerception, EveryKeyAndItsUnit) {
  const Scenario s = parseScenario(R"(
sensing: {detection_range: 50, avoid_distance: 30, range_noise: 0.5, bearing_noise_deg: 2,
          dropout: 0.1, process_noise: 0.5, track_timeout: 2}
communication: {loss: 0.2, latency: 0.4}
)",
                                   "t.yaml");
  EXPECT_FALSE(s.perfectSensing());
  EXPECT_DOUBLE_EQ(s.sensing.range_noise, 0.5);
  EXPECT_NEAR(s.sensing.bearing_noise, 2 * kPi / 180, 1e-12);  // radians inside
  EXPECT_DOUBLE_EQ(s.sensing.dropout, 0.1);
  EXPECT_DOUBLE_EQ(s.sensing.process_noise, 0.5);
  EXPECT_DOUBLE_EQ(s.sensing.track_timeout, 2.0);
  EXPECT_DOUBLE_EQ(s.communication.loss, 0.2);
  EXPECT_DOUBLE_EQ(s.communication.latency, 0.4);
  EXPECT_EQ(s.latencySteps(), 2);
  // Each model alone makes sensing imperfect.
  for (const char* key : {"sensing.range_noise=0.1", "sensing.bearing_noise_deg=1",
                          "sensing.dropout=0.1", "communication.loss=0.1",
                          "communication.latency=0.2"}) {
    SCOPED_TRACE(key);
    EXPECT_FALSE(parseScenario(kExample, "t.yaml", {key}).perfectSensing());
  }
}

TEST(ScenarioPerception, LatencyIsRoundedUpToWholeTimeSteps) {
  for (const auto& [latency, steps] :
       std::vector<std::pair<double, int>>{{0.0, 0}, {0.05, 1}, {0.2, 1}, {0.3, 2}, {0.4, 2},
                                           {0.6, 3}, {1.0, 5}}) {
    SCOPED_TRACE(latency);
    const Scenario s =
        parseScenario(kExample, "t.yaml", {"communication.latency=" + std::to_string(latency)});
    EXPECT_EQ(s.latencySteps(), steps);
  }
}

TEST(ScenarioPerception, InvalidValuesNameFileAndKey) {
  struct Case {
    const char* yaml;
    const char* key;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"sensing: {range_noise: -0.5}", "sensing.range_noise", "expected a finite number >= 0"},
      {"sensing: {range_noise: .inf}", "sensing.range_noise", "expected a finite number >= 0"},
      {"sensing: {range_noise: abc}", "sensing.range_noise", "expected a finite number >= 0"},
      {"sensing: {bearing_noise_deg: -1}", "sensing.bearing_noise_deg",
       "expected a finite number >= 0"},
      {"sensing: {dropout: 1}", "sensing.dropout", "expected a probability in [0, 1), got '1'"},
      {"sensing: {dropout: -0.1}", "sensing.dropout", "expected a probability in [0, 1)"},
      {"sensing: {dropout: .nan}", "sensing.dropout", "expected a probability in [0, 1)"},
      {"sensing: {dropout: often}", "sensing.dropout", "expected a probability in [0, 1)"},
      {"sensing: {process_noise: -1}", "sensing.process_noise", "expected a finite number >= 0"},
      {"sensing: {track_timeout: 0}", "sensing.track_timeout", "expected a finite number > 0"},
      {"communication: 3", "communication", "expected"},
      {"communication: {loss: 1.5}", "communication.loss", "expected a probability in [0, 1)"},
      {"communication: {loss: 1}", "communication.loss", "expected a probability in [0, 1)"},
      {"communication: {latency: -0.2}", "communication.latency",
       "expected a finite number >= 0"},
      {"communication: {latency: 120}", "communication.latency", "expected a latency < max_time"},
      {"communication: {latncy: 0.2}", "communication.latncy",
       "unknown key (did you mean 'latency'?)"},
      {"sensing: {range_nosie: 1}", "sensing.range_nosie",
       "unknown key (did you mean 'range_noise'?)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml);
    const std::string msg = parseError(c.yaml);
    EXPECT_EQ(msg.rfind(std::string("test.yaml: ") + c.key + ": " + c.expected, 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // From --set, reported against --set; an absent section is created.
  EXPECT_EQ(parseError(kExample, {"communication.loss=2"}),
            "--set: communication.loss: expected a probability in [0, 1), got '2'");
  EXPECT_EQ(parseError(kExample, {"communication.los=0.1"}),
            "--set: communication.los: unknown key (did you mean 'loss'?)");
  EXPECT_DOUBLE_EQ(parseScenario(kExample, "t.yaml", {"communication.loss=0.3"}).communication.loss,
                   0.3);
}

}  // namespace
}  // namespace e2coop
