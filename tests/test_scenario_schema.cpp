// The scenario schema is the one declaration of the scenario keys: these tests fail when a key, its
// default, its range or docs/scenario.md drift from it (the loader and the struct defaults are held
// to the declaration, the docs table must be the generated one).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "e2coop/errors.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/scenario_schema.hpp"

namespace e2coop {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::string kDocs = std::string(E2COOP_SOURCE_DIR) + "/docs/scenario.md";
const std::string kBegin =
    "<!-- BEGIN scenario keys: generated from the schema by scenarioKeysMarkdown(), do not edit "
    "-->\n";
const std::string kEnd = "<!-- END scenario keys -->\n";

// One obstacle (speed form, no position: intercept_distance may be set) and one building of each
// shape, so that every list key has an entry it is valid in.
const char* const kBase = R"(
obstacles: [{speed: 1, heading_deg: 180}]
static_obstacles:
  - {type: box, center: [100, 50]}
  - {type: cylinder, center: [100, -50]}
  - {type: sphere, center: [300, 50]}
)";

// The entry of kBase in which a list key is valid ("obstacles[i].x" -> "obstacles[0].x").
std::string instancePath(const ScenarioKeySpec& k) {
  std::string path = k.path;
  const auto i = path.find("[i]");
  if (i == std::string::npos) return path;
  std::size_t index = 0;
  if (k.onlyKey == "type") {
    const std::vector<std::string> shapes = {"box", "cylinder", "sphere"};  // kBase's order
    for (index = 0; index < shapes.size(); ++index) {
      if (std::find(k.onlyValues.begin(), k.onlyValues.end(), shapes[index]) != k.onlyValues.end())
        break;
    }
  }
  return path.replace(i, 3, "[" + std::to_string(index) + "]");
}
std::size_t instanceIndex(const ScenarioKeySpec& k) {
  const std::string path = instancePath(k);
  const auto open = path.find('[');
  return open == std::string::npos ? 0 : std::stoul(path.substr(open + 1));
}

ScenarioValue valueOf(const ScenarioField& field) {
  return std::visit([](auto* p) { return ScenarioValue(*p); }, field);
}

// The declared default as the field holds it (angles in radians).
ScenarioValue declaredInField(const ScenarioKeySpec& k) {
  if (k.type == ScenarioKeyType::Angle) return std::get<double>(k.value) * kPi / 180.0;
  return k.value;
}

std::string show(const ScenarioValue& v) {
  std::ostringstream out;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          out << "none";
        } else if constexpr (std::is_same_v<T, Vec2> || std::is_same_v<T, Eigen::Vector3d>) {
          out << x.transpose();
        } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
          out << x.size() << " points";
        } else {
          out << x;
        }
      },
      v);
  return out.str();
}

std::string docsTable(const std::string& page, std::size_t* begin = nullptr,
                      std::size_t* end = nullptr) {
  const auto b = page.find(kBegin);
  const auto e = page.find(kEnd);
  if (b == std::string::npos || e == std::string::npos || e < b) return "(no markers)";
  if (begin) *begin = b + kBegin.size();
  if (end) *end = e;
  return page.substr(b + kBegin.size(), e - b - kBegin.size());
}

TEST(ScenarioSchema, DocsTableIsGenerated) {
  std::string page;
  {
    std::ifstream in(kDocs);
    ASSERT_TRUE(in) << kDocs;
    page.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::size_t begin = 0, end = 0;
  const std::string committed = docsTable(page, &begin, &end);
  ASSERT_NE(committed, "(no markers)") << "docs/scenario.md must hold the lines\n"
                                       << kBegin << kEnd << "around the key table";
  const std::string generated = scenarioKeysMarkdown();
  const char* update = std::getenv("E2COOP_UPDATE_DOCS");
  if (committed != generated && update != nullptr && std::string(update) == "1") {
    std::ofstream(kDocs) << page.substr(0, begin) << generated << page.substr(end);
    SUCCEED() << "docs/scenario.md regenerated";
    return;
  }
  // The first line that differs, rather than both tables.
  std::istringstream c(committed), g(generated);
  std::string cl, gl;
  int line = 0;
  while (true) {
    ++line;
    const bool moreC = static_cast<bool>(std::getline(c, cl));
    const bool moreG = static_cast<bool>(std::getline(g, gl));
    if (!moreC && !moreG) break;
    if (!moreC) cl = "(end of table)";
    if (!moreG) gl = "(end of table)";
    if (cl != gl) break;
  }
  EXPECT_TRUE(committed == generated)
      << "table line " << line << ":\n  docs/scenario.md: " << cl << "\n  generated:        " << gl
      << "\ndocs/scenario.md's key table is not the one the scenario schema "
         "(framework/src/scenario_schema.cpp) generates. Regenerate it with\n"
         "  E2COOP_UPDATE_DOCS=1 build/bin/test_scenario_schema "
         "--gtest_filter=ScenarioSchema.DocsTableIsGenerated\n"
         "(or change the schema, not the page).";
}

TEST(ScenarioSchema, DeclarationIsWellFormed) {
  std::set<std::string> paths, sections = {""};
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    SCOPED_TRACE(k.path);
    EXPECT_TRUE(paths.insert(k.path).second) << "declared twice";
    const std::string parent = k.parent();
    const std::string section =
        parent.size() > 3 && parent.compare(parent.size() - 3, 3, "[i]") == 0
            ? parent.substr(0, parent.size() - 3)
            : parent;
    EXPECT_TRUE(sections.count(section)) << "its section is not declared before it";
    if (k.isSection()) sections.insert(k.path);
    if (k.isSection()) {
      EXPECT_FALSE(k.field) << "a section has no field";
    }
    EXPECT_FALSE(k.meaning.empty());
    for (const std::string& cell :
         {k.meaning, k.unit, k.rule, scenarioKeyValidText(k), scenarioKeyDefaultText(k)}) {
      EXPECT_EQ(cell.find('|'), std::string::npos) << cell;
      EXPECT_EQ(cell.find('\n'), std::string::npos) << cell;
    }
    if (k.type == ScenarioKeyType::Choice) {
      EXPECT_FALSE(k.choices.empty());
      if (const auto* v = std::get_if<std::string>(&k.value)) {
        EXPECT_NE(std::find(k.choices.begin(), k.choices.end(), *v), k.choices.end()) << *v;
      }
    }
    if (!k.onlyKey.empty()) {
      const ScenarioKeySpec* sibling =
          findScenarioKey(parent.empty() ? k.onlyKey : parent + "." + k.onlyKey);
      ASSERT_NE(sibling, nullptr) << k.onlyKey;
      for (const std::string& v : k.onlyValues) {
        EXPECT_NE(std::find(sibling->choices.begin(), sibling->choices.end(), v),
                  sibling->choices.end())
            << v;
      }
    }
    // A declared default lies in the declared range (a default outside it, such as
    // intercept_distance's 0 for "not given", says so in its defaultText).
    if (const auto* d = std::get_if<double>(&k.value); d && k.defaultText.empty()) {
      EXPECT_TRUE(k.minOpen ? *d > k.min : *d >= k.min) << *d;
      EXPECT_TRUE(k.maxOpen ? *d < k.max : *d <= k.max) << *d;
    }
    if (const auto* i = std::get_if<int>(&k.value)) {
      EXPECT_TRUE(*i >= k.min && *i <= k.max) << *i;
    }
    // Everything the loader reads by declaration has a default or says why not.
    if (!k.isSection() && std::holds_alternative<std::monostate>(k.value)) {
      EXPECT_FALSE(k.defaultText.empty()) << "no default and no defaultText";
    }
  }
  // scenarioKeys() is the declaration without its sections.
  std::vector<std::string> expected;
  for (const ScenarioKeySpec& k : scenarioSchema())
    if (!k.isSection()) expected.push_back(k.path);
  EXPECT_EQ(scenarioKeys(), expected);
}

// The struct initializers of scenario.hpp and the loader's defaults are the declared ones.
TEST(ScenarioSchema, DeclaredDefaultsAreTheStructsAndTheLoaders) {
  Scenario constructed;
  constructed.obstacles.resize(1);
  constructed.static_obstacles.resize(3);
  Scenario parsed = parseScenario(kBase, "t.yaml");
  const Scenario empty = parseScenario("", "t.yaml");
  int checked = 0;
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (!k.field || std::holds_alternative<std::monostate>(k.value)) continue;
    SCOPED_TRACE(k.path);
    const std::size_t i = instanceIndex(k);
    const ScenarioValue declared = declaredInField(k);
    const ScenarioValue fromStruct = valueOf(k.field(constructed, i));
    EXPECT_TRUE(fromStruct == declared) << "scenario.hpp initializes it to " << show(fromStruct)
                                        << ", the schema declares " << show(declared);
    // kBase sets only the buildings' centers and the obstacle's motion.
    if (k.name() != "center" || k.path.rfind("static_obstacles", 0) != 0) {
      const ScenarioValue loaded = valueOf(k.field(parsed, i));
      EXPECT_TRUE(loaded == declared) << "the loader gives " << show(loaded);
    }
    if (k.path.find('[') == std::string::npos) {
      Scenario copy = empty;
      EXPECT_TRUE(valueOf(k.field(copy, 0)) == declared) << "an empty file";
    }
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

// A valid non-default value for every declared key (several --set when the key needs others).
const std::map<std::string, std::vector<std::string>>& samples() {
  static const std::map<std::string, std::vector<std::string>> s = {
      {"name", {"name=other"}},
      {"time_step", {"time_step=0.1"}},
      {"max_time", {"max_time=60"}},
      {"swarm.count", {"swarm.count=4"}},
      {"swarm.formation", {"swarm.formation=members", "swarm.members=[[0, 0], [5, 0]]"}},
      {"swarm.radius", {"swarm.radius=25"}},
      {"swarm.center", {"swarm.center=[1, 2]"}},
      {"swarm.heading_deg", {"swarm.heading_deg=10"}},
      {"swarm.speed", {"swarm.speed=8"}},
      {"swarm.destination", {"swarm.destination=[300, 0]"}},
      {"swarm.uav_radius", {"swarm.uav_radius=0.4"}},
      {"swarm.vehicle", {"swarm.vehicle=quad_consumer"}},
      {"swarm.members", {"swarm.formation=members", "swarm.members=[[0, 0], [5, 0]]"}},
      {"obstacles[i].position", {"obstacles[0].position=[150, 0]"}},
      {"obstacles[i].velocity", {"obstacles[0].velocity=[0, -2]"}},
      {"obstacles[i].speed", {"obstacles[0].speed=2"}},
      {"obstacles[i].heading_deg", {"obstacles[0].heading_deg=90"}},
      {"obstacles[i].radius", {"obstacles[0].radius=1"}},
      {"obstacles[i].intercept_distance", {"obstacles[0].intercept_distance=100"}},
      {"static_obstacles[i].type", {"static_obstacles[0].type=cylinder"}},
      {"static_obstacles[i].center", {"static_obstacles[0].center=[1, 1]"}},
      {"static_obstacles[i].size", {"static_obstacles[0].size=[2, 2, 2]"}},
      {"static_obstacles[i].yaw_deg", {"static_obstacles[0].yaw_deg=30"}},
      {"static_obstacles[i].radius", {"static_obstacles[1].radius=2"}},
      {"static_obstacles[i].height", {"static_obstacles[1].height=5"}},
      {"sensing.detection_range", {"sensing.detection_range=60"}},
      {"sensing.avoid_distance", {"sensing.avoid_distance=20"}},
      {"sensing.avoid_lead_time", {"sensing.avoid_lead_time=1"}},
      {"sensing.release_window", {"sensing.release_window=1.5"}},
      {"sensing.release_guided", {"sensing.release_guided=0"}},
      {"sensing.range_noise", {"sensing.range_noise=0.1"}},
      {"sensing.bearing_noise_deg", {"sensing.bearing_noise_deg=1"}},
      {"sensing.dropout", {"sensing.dropout=0.1"}},
      {"sensing.process_noise", {"sensing.process_noise=2"}},
      {"sensing.track_timeout", {"sensing.track_timeout=2"}},
      {"safety.d_obs", {"safety.d_obs=10"}},
      {"safety.d_v2v", {"safety.d_v2v=1"}},
      {"guidance.lookahead", {"guidance.lookahead=10"}},
      {"guidance.goal_tolerance", {"guidance.goal_tolerance=3"}},
      {"guidance.speed_gain", {"guidance.speed_gain=0.2"}},
      {"guidance.max_speed_ratio", {"guidance.max_speed_ratio=0.3"}},
      {"guidance.max_turn_rate_deg", {"guidance.max_turn_rate_deg=20"}},
      {"guidance.separation_margin", {"guidance.separation_margin=1"}},
      {"guidance.separation_horizon", {"guidance.separation_horizon=2"}},
      {"guidance.separation_gain", {"guidance.separation_gain=0.5"}},
      {"communication.loss", {"communication.loss=0.1"}},
      {"communication.latency", {"communication.latency=0.4"}},
      // 3-D (each makes the scenario 3-D)
      {"dimensions", {"dimensions=3"}},
      {"swarm.altitude", {"swarm.altitude=50"}},
      {"swarm.destination_altitude", {"swarm.destination_altitude=20"}},
      {"altitude.floor", {"altitude.floor=-5"}},
      {"altitude.ceiling", {"altitude.ceiling=100"}},
      {"obstacles[i].altitude", {"obstacles[0].altitude=10"}},
      {"obstacles[i].climb_rate", {"obstacles[0].climb_rate=1"}},
      {"obstacles[i].shape", {"obstacles[0].shape=cylinder", "obstacles[0].height=5"}},
      {"obstacles[i].height", {"obstacles[0].shape=cylinder", "obstacles[0].height=5"}},
      {"static_obstacles[i].altitude", {"static_obstacles[0].altitude=2"}},
      {"safety.d_obs_vertical", {"safety.d_obs_vertical=5"}},
      {"guidance.altitude_gain", {"guidance.altitude_gain=1"}},
  };
  return s;
}

// Every declared field's value, the shapes and the motion: what a key may change.
std::string fingerprint(Scenario sc) {
  std::ostringstream out;
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (!k.field) continue;
    const bool inList = k.path.find('[') != std::string::npos;
    const std::size_t n = k.path.rfind("obstacles", 0) == 0 ? sc.obstacles.size()
                          : inList                          ? sc.static_obstacles.size()
                                                            : 1;
    for (std::size_t i = 0; i < n; ++i) out << k.path << i << '=' << show(valueOf(k.field(sc, i)));
  }
  for (const auto& b : sc.static_obstacles) out << int(b.shape);
  return out.str();
}

// Every declared key is accepted by the loader (in a file and by --set) and read into its field:
// a key declared but not read, or read into another field, fails here.
TEST(ScenarioSchema, EveryKeyIsReadIntoItsField) {
  Scenario base = parseScenario(kBase, "t.yaml");
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    if (k.isSection()) continue;
    SCOPED_TRACE(k.path);
    const auto sample = samples().find(k.path);
    ASSERT_NE(sample, samples().end()) << "add a sample value for the new key to samples()";
    Scenario set;
    try {
      set = parseScenario(kBase, "t.yaml", sample->second);
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    if (k.field) {
      const std::size_t i = instanceIndex(k);
      EXPECT_FALSE(valueOf(k.field(set, i)) == valueOf(k.field(base, i)))
          << "setting it left its field at " << show(valueOf(k.field(base, i)));
    } else {
      EXPECT_NE(fingerprint(set), fingerprint(base)) << "setting it changed nothing";
    }
  }
  for (const auto& [path, sets] : samples()) EXPECT_NE(findScenarioKey(path), nullptr) << path;
}

// The loader enforces each declared range: a value just outside it is an error naming the key.
TEST(ScenarioSchema, DeclaredRangesAreEnforced) {
  int checked = 0;
  for (const ScenarioKeySpec& k : scenarioSchema()) {
    SCOPED_TRACE(k.path);
    const std::string path = instancePath(k);
    std::vector<std::string> outside;
    const bool integer = k.type == ScenarioKeyType::Integer;
    auto number = [](double v) {
      std::ostringstream out;
      out << std::setprecision(17) << v;  // 1e7 + 1 must not print as 1e+07
      return out.str();
    };
    if (k.type == ScenarioKeyType::Choice) outside.push_back("not_a_" + k.name());
    if (k.hasMin()) {
      const double below = k.minOpen ? k.min : k.min - (integer ? 1.0 : 0.5);
      outside.push_back(k.type == ScenarioKeyType::Vector3 ? "[1, " + number(below) + ", 1]"
                                                           : number(below));
    }
    if (k.hasMax()) outside.push_back(number(k.maxOpen ? k.max : k.max + 1.0));
    for (const std::string& value : outside) {
      SCOPED_TRACE(value);
      try {
        parseScenario(kBase, "t.yaml", {path + "=" + value});
        ADD_FAILURE() << "accepted " << path << "=" << value;
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--set: " + path, 0), 0u) << e.what();
        EXPECT_NE(std::string(e.what()).find(": expected"), std::string::npos) << e.what();
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
}

// The header once said > 0 while the loader and the docs said >= 0: swarm.radius is >= 0 (a
// single member may have radius 0).
TEST(ScenarioSchema, SwarmRadiusMayBeZero) {
  const ScenarioKeySpec* radius = findScenarioKey("swarm.radius");
  ASSERT_NE(radius, nullptr);
  EXPECT_EQ(scenarioKeyValidText(*radius).rfind(">= 0", 0), 0u) << scenarioKeyValidText(*radius);
  EXPECT_DOUBLE_EQ(parseScenario("swarm: {count: 1, radius: 0}", "t.yaml").swarm.radius, 0.0);
}

}  // namespace
}  // namespace e2coop
