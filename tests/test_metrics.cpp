// The one declaration of the flight metrics (metrics.hpp): every declared metric reaches the JSON,
// the OMPL log properties and the wire format under its declared name and type and comes back
// exactly; the output formats are what they were; docs/metrics.md is the generated table.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "e2coop/metrics.hpp"

namespace e2coop {
namespace {

/// Gives every declared (stored) field of `r` a value of its own: `salt` keeps records apart.
template <class Record>
void fill(Record& r, const std::vector<MetricDeclOf<Record>>& decls, int salt) {
  int i = salt;
  for (const auto& d : decls) {
    ++i;
    std::visit(
        [&](auto p) {
          if constexpr (!std::is_same_v<decltype(p), typename MetricDeclOf<Record>::Derived>) {
            auto& v = r.*p;
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>)
              v = true;  // the defaults are false
            else if constexpr (std::is_same_v<T, std::uint64_t>)
              v = 1234567890123456789ull + unsigned(i);
            else if constexpr (std::is_same_v<T, int>)
              v = 1000 + 7 * i;
            else if constexpr (std::is_same_v<T, double>)
              v = (i + 1) / 3.0 + std::ldexp(1.0, -40);
            else if constexpr (std::is_same_v<T, std::string>)
              v = std::string(d.name) + " 100% \"odd\"\n\tname\x01";
            else
              v = episodeKindDecls()[std::size_t(i) % episodeKindDecls().size()].kind;
          }
        },
        d.field);
  }
}

/// A flight with every field set, three members and one episode of each kind (two obstacle ones,
/// so that the longest is not the first).
FlightMetrics filledMetrics() {
  FlightMetrics m;
  fill(m, flightMetricDecls(), 0);
  for (int k = 0; k < 3; ++k) {
    UavMetrics u;
    fill(u, uavMetricDecls(), 100 * (k + 1));
    m.uavs.push_back(u);
  }
  m.uavs[2].min_uav_distance = kInfinity;  // written as null, comes back infinite
  int salt = 1000;
  for (const auto& k : episodeKindDecls()) {
    SafetyEpisode e;
    fill(e, episodeFieldDecls(), salt += 10);
    e.kind = k.kind;
    m.episodes.push_back(e);
  }
  SafetyEpisode longer = m.episodes.back();
  longer.kind = EpisodeKind::ObstacleViolation;
  longer.steps = 100000;  // longer than any filled one
  m.episodes.push_back(longer);
  return m;
}

/// The value of a declared field as the record holds it, for comparing two records.
template <class Record>
std::string bits(const MetricDeclOf<Record>& d, const Record& r) {
  return std::visit(
      [&](auto p) -> std::string {
        if constexpr (std::is_same_v<decltype(p), typename MetricDeclOf<Record>::Derived>) {
          return std::to_string(p(r));
        } else {
          const auto& v = r.*p;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::string>)
            return v;
          else if constexpr (std::is_same_v<T, EpisodeKind>)
            return episodeKindName(v);
          else if constexpr (std::is_same_v<T, double>) {
            std::uint64_t b;
            std::memcpy(&b, &v, sizeof b);
            return std::to_string(b);
          } else {
            return std::to_string(v);
          }
        }
      },
      d.field);
}

template <class Record>
void expectSame(const std::vector<MetricDeclOf<Record>>& decls, const Record& a, const Record& b,
                const std::string& where) {
  for (const auto& d : decls) EXPECT_EQ(bits(d, a), bits(d, b)) << where << d.name;
}

/// Checks the JSON object `node` against the declaration: the keys in the declared order (then
/// `extra`), each value the record's.
template <class Record>
void expectJson(const YAML::Node& node, const std::vector<MetricDeclOf<Record>>& decls,
                const Record& r, const std::vector<std::string>& extra, bool include_timing,
                const std::string& where) {
  std::vector<std::string> keys, expected;
  for (const auto& kv : node) keys.push_back(kv.first.as<std::string>());
  for (const auto& d : decls)
    if (include_timing || !d.timing()) expected.push_back(d.name);
  expected.insert(expected.end(), extra.begin(), extra.end());
  ASSERT_EQ(keys, expected) << where;
  for (const auto& d : decls) {
    if (!include_timing && d.timing()) continue;
    const YAML::Node v = node[d.name];
    std::visit(
        [&](auto p) {
          if constexpr (std::is_same_v<decltype(p), typename MetricDeclOf<Record>::Derived>) {
            EXPECT_EQ(v.as<long long>(), p(r)) << where << d.name;
          } else {
            const auto& want = r.*p;
            using T = std::decay_t<decltype(want)>;
            if constexpr (std::is_same_v<T, double>) {
              if (std::isfinite(want)) {
                EXPECT_EQ(v.as<double>(), want) << where << d.name;
              } else {
                EXPECT_TRUE(v.IsNull()) << where << d.name;
              }
            } else if constexpr (std::is_same_v<T, EpisodeKind>) {
              EXPECT_EQ(v.as<std::string>(), episodeKindName(want)) << where << d.name;
            } else if constexpr (std::is_same_v<T, std::uint64_t>) {
              EXPECT_EQ(v.as<long long>(), static_cast<long long>(want)) << where << d.name;
            } else {
              EXPECT_EQ(v.as<T>(), want) << where << d.name;
            }
          }
        },
        d.field);
  }
}

template <class Record>
void expectUniqueNames(const std::vector<MetricDeclOf<Record>>& decls) {
  std::set<std::string> names;
  for (const auto& d : decls) {
    EXPECT_TRUE(names.insert(d.name).second) << d.name << " is declared twice";
    EXPECT_STRNE(d.meaning, "") << d.name;
    if (d.derived()) {
      EXPECT_EQ(d.type(), MetricType::Integer) << d.name;
    }
  }
}

TEST(MetricsDecl, NamesAreUniqueAndEveryMetricHasAMeaning) {
  expectUniqueNames(flightMetricDecls());
  expectUniqueNames(uavMetricDecls());
  expectUniqueNames(episodeFieldDecls());
}

TEST(MetricsDecl, ToJsonWritesEveryDeclaredMetricUnderItsName) {
  const FlightMetrics m = filledMetrics();
  for (bool timing : {true, false}) {
    const std::string json = toJson(m, timing);
    const YAML::Node node = YAML::Load(json);  // JSON is YAML
    ASSERT_TRUE(node.IsMap());
    expectJson(node, flightMetricDecls(), m, {"uavs", "episodes"}, timing, "flight: ");
    ASSERT_EQ(node["uavs"].size(), m.uavs.size());
    for (std::size_t i = 0; i < m.uavs.size(); ++i)
      expectJson(node["uavs"][i], uavMetricDecls(), m.uavs[i], {}, true, "uavs[i]: ");
    ASSERT_EQ(node["episodes"].size(), m.episodes.size());
    for (std::size_t i = 0; i < m.episodes.size(); ++i)
      expectJson(node["episodes"][i], episodeFieldDecls(), m.episodes[i], {}, true,
                 "episodes[i]: ");
  }
  // The derived figures are the episodes' longest.
  EXPECT_EQ(YAML::Load(toJson(m))["longest_obstacle_violation_steps"].as<int>(), 100000);
}

TEST(MetricsDecl, TheOutputFormatsAreUnchanged) {
  // Frozen: metrics.json's keys and the OMPL log's property names are read by scripts and by
  // existing logs. A change here is a change of format (2026-12-15: reference_flight_energy,
  // avoidance_energy and feasible_obstacle_violations added; issue 13: infeasible_shortfall, then
  // jointly_feasible_obstacle_violations).
  std::vector<std::string> json_keys;
  for (const auto& kv : YAML::Load(toJson(filledMetrics())))
    json_keys.push_back(kv.first.as<std::string>());
  EXPECT_EQ(json_keys, (std::vector<std::string>{"scenario",
                                                 "planner",
                                                 "planner_type",
                                                 "seed",
                                                 "reached_goal",
                                                 "collisions",
                                                 "obstacle_violations",
                                                 "feasible_obstacle_violations",
                                                 "jointly_feasible_obstacle_violations",
                                                 "infeasible_shortfall",
                                                 "uav_violations",
                                                 "min_obstacle_distance",
                                                 "min_uav_distance",
                                                 "min_static_distance",
                                                 "turning_energy",
                                                 "flight_energy",
                                                 "reference_flight_energy",
                                                 "avoidance_energy",
                                                 "total_turning",
                                                 "path_length",
                                                 "flight_time",
                                                 "steps",
                                                 "rejected_arcs",
                                                 "longest_obstacle_violation_steps",
                                                 "longest_uav_violation_steps",
                                                 "plan_time_mean_us",
                                                 "plan_time_p99_us",
                                                 "wall_time_s",
                                                 "uavs",
                                                 "episodes"}));
  std::vector<std::string> properties;
  for (const auto& f : scalarMetricFields()) properties.push_back(f.name + " " + f.type);
  EXPECT_EQ(properties,
            (std::vector<std::string>{
                "reached_goal BOOLEAN", "collisions INTEGER", "obstacle_violations INTEGER",
                "feasible_obstacle_violations INTEGER",
                "jointly_feasible_obstacle_violations INTEGER", "infeasible_shortfall REAL",
                "uav_violations INTEGER", "min_obstacle_distance REAL", "min_uav_distance REAL",
                "turning_energy REAL", "flight_energy REAL", "reference_flight_energy REAL",
                "avoidance_energy REAL", "total_turning REAL",
                "path_length REAL", "flight_time REAL", "steps INTEGER", "rejected_arcs INTEGER",
                "plan_time_mean_us REAL", "plan_time_p99_us REAL", "wall_time_s REAL"}));
  FlightMetrics m;
  m.episodes = {SafetyEpisode(EpisodeKind::CollisionStatic, 1, 2, 0.5, 3, 0.0)};
  EXPECT_EQ(toJson(m, false),
            R"({"scenario": "", "planner": "", "planner_type": "", "seed": 0, )"
            R"("reached_goal": false, "collisions": 0, "obstacle_violations": 0, )"
            R"("feasible_obstacle_violations": 0, "jointly_feasible_obstacle_violations": 0, )"
            R"("infeasible_shortfall": 0, )"
            R"("uav_violations": 0, "min_obstacle_distance": null, "min_uav_distance": null, )"
            R"("min_static_distance": null, "turning_energy": 0, "flight_energy": 0, )"
            R"("reference_flight_energy": 0, "avoidance_energy": 0, )"
            R"("total_turning": 0, "path_length": 0, "flight_time": 0, "steps": 0, )"
            R"("rejected_arcs": 0, "longest_obstacle_violation_steps": 0, )"
            R"("longest_uav_violation_steps": 0, "uavs": [], "episodes": [{"kind": )"
            R"("collision_static", "uav": 1, "other": 2, "start": 0.5, "steps": 3, )"
            R"("min_distance": 0}]})");
}

TEST(MetricsDecl, TheOmplLogHasTheFlaggedMetricsWithTheirTypes) {
  const FlightMetrics m = filledMetrics();
  const auto& fields = scalarMetricFields();
  const auto values = scalarMetricValues(m);
  ASSERT_EQ(values.size(), fields.size());
  std::size_t i = 0;
  for (const auto& d : flightMetricDecls()) {
    if (!d.omplLog()) continue;
    ASSERT_LT(i, fields.size());
    EXPECT_EQ(fields[i].name, d.name);
    EXPECT_EQ(fields[i].type, omplTypeName(d.type())) << d.name;
    const std::string v = values[i];
    switch (d.type()) {
      case MetricType::Boolean:
        EXPECT_EQ(v, "1") << d.name;
        break;
      case MetricType::Integer:
        EXPECT_EQ(v, bits(d, m)) << d.name;
        break;
      case MetricType::Real:
        EXPECT_EQ(std::strtod(v.c_str(), nullptr), m.*std::get<double FlightMetrics::*>(d.field))
            << d.name;
        break;
      case MetricType::String:
        EXPECT_EQ(v, bits(d, m)) << d.name;
        break;
    }
    ++i;
  }
  EXPECT_EQ(i, fields.size());
  // A distance never measured is an empty property (SQL NULL), not a number.
  FlightMetrics none;
  const auto empty = scalarMetricValues(none);
  for (std::size_t k = 0; k < fields.size(); ++k)
    if (fields[k].name == "min_obstacle_distance") {
      EXPECT_EQ(empty[k], "");
    }
}

TEST(MetricsDecl, TheWireFormatCarriesEveryStoredFieldExactly) {
  const FlightMetrics m = filledMetrics();
  const std::string line = encodeMetrics(m);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const FlightMetrics back = decodeMetrics(line);
  expectSame(flightMetricDecls(), m, back, "flight: ");
  ASSERT_EQ(back.uavs.size(), m.uavs.size());
  for (std::size_t i = 0; i < m.uavs.size(); ++i)
    expectSame(uavMetricDecls(), m.uavs[i], back.uavs[i], "uavs[i]: ");
  ASSERT_EQ(back.episodes.size(), m.episodes.size());
  for (std::size_t i = 0; i < m.episodes.size(); ++i)
    expectSame(episodeFieldDecls(), m.episodes[i], back.episodes[i], "episodes[i]: ");
  EXPECT_EQ(encodeMetrics(back), line);
  EXPECT_EQ(toJson(back), toJson(m));
  // A seed above 2^63 comes back too.
  FlightMetrics big;
  big.seed = 18446744073709551557ull;
  EXPECT_EQ(decodeMetrics(encodeMetrics(big)).seed, big.seed);
}

TEST(MetricsDecl, TheWireFormatRejectsAnUnknownEpisodeKind) {
  FlightMetrics m;
  m.episodes = {SafetyEpisode(EpisodeKind::UavViolation, 1, 2, 3.2, 4, 0.45)};
  std::string line = encodeMetrics(m);
  const std::size_t at = line.find(" suav ");
  ASSERT_NE(at, std::string::npos) << line;
  line.replace(at, 6, " sufo ");
  EXPECT_THROW(decodeMetrics(line), std::invalid_argument);
}

TEST(EpisodeKinds, NamesRoundTripAndOrderAsTheNamesDo) {
  std::vector<std::string> names;
  for (const auto& k : episodeKindDecls()) {
    EXPECT_EQ(episodeKindName(k.kind), std::string(k.name));
    EXPECT_EQ(episodeKindFromName(k.name), k.kind);
    std::ostringstream os;
    os << k.kind;
    EXPECT_EQ(os.str(), k.name);
    names.push_back(k.name);
  }
  EXPECT_FALSE(episodeKindFromName("collision").has_value());
  EXPECT_FALSE(episodeKindFromName("").has_value());
  // The strings metrics.json has always had.
  EXPECT_EQ(names, (std::vector<std::string>{"collision_obstacle", "collision_static",
                                             "collision_uav", "obstacle", "uav"}));
  // Episodes are ordered by kind within a start: the enum's order must be the names'.
  for (std::size_t i = 1; i < episodeKindDecls().size(); ++i) {
    EXPECT_LT(episodeKindDecls()[i - 1].kind, episodeKindDecls()[i].kind);
    EXPECT_LT(std::string(episodeKindDecls()[i - 1].name), episodeKindDecls()[i].name);
  }
  EXPECT_TRUE(isCollision(EpisodeKind::CollisionObstacle));
  EXPECT_TRUE(isCollision(EpisodeKind::CollisionUav));
  EXPECT_TRUE(isCollision(EpisodeKind::CollisionStatic));
  EXPECT_FALSE(isCollision(EpisodeKind::ObstacleViolation));
  EXPECT_FALSE(isCollision(EpisodeKind::UavViolation));
}

TEST(MetricsDoc, TheCommittedDocsAreTheGeneratedTable) {
  const std::string path = std::string(E2COOP_SOURCE_DIR) + "/docs/metrics.md";
  const std::string generated = metricsMarkdown();
  if (std::getenv("E2COOP_WRITE_METRICS_DOC")) {
    std::ofstream(path) << generated;
    GTEST_SKIP() << "wrote " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << path << " is missing; write it with E2COOP_WRITE_METRICS_DOC=1 "
                  << "build/bin/test_metrics --gtest_filter='MetricsDoc.*'";
  std::ostringstream committed;
  committed << in.rdbuf();
  EXPECT_TRUE(committed.str() == generated)
      << "docs/metrics.md differs from the declaration of the metrics (metricsMarkdown()); "
      << "regenerate it with E2COOP_WRITE_METRICS_DOC=1 build/bin/test_metrics "
      << "--gtest_filter='MetricsDoc.*' and commit it";
  for (const auto& d : flightMetricDecls())
    EXPECT_NE(generated.find(std::string("| `") + d.name + "` |"), std::string::npos) << d.name;
}

}  // namespace
}  // namespace e2coop
