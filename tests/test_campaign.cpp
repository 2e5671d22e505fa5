// The randomized safety campaign (docs/safety.md), CI-sized: the generator is deterministic and
// every case is a valid scenario file, E2Coop flies 40 cases with and without degraded sensing
// without a collision where the case is avoidable and without NaN/inf, and a replay of a case
// reproduces the campaign's record of it.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "e2coop/campaign.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/simulator.hpp"

namespace {

using namespace e2coop;
namespace fs = std::filesystem;

const std::string kBinary = std::string(E2COOP_BINARY_DIR) + "/bin/e2coop";
const std::string kConfig = std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml";

Flight fly(const Scenario& scenario, std::uint64_t seed,
           const std::vector<std::pair<std::string, double>>& overrides = {}) {
  static PlannerRegistry registry;
  static PluginLoader loader;
  static bool loaded = false;
  if (!loaded) loader.load("e2coop_planners", registry);
  loaded = true;
  const auto config = loadPlannerConfig(kConfig);
  auto planner = instantiate(config, "E2Coop", registry, overrides);
  Simulator sim(scenario, *planner, seed);
  return sim.run("E2Coop", "e2coop/E2Coop");
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tempDir(const std::string& stem) {
  return testing::TempDir() + "e2coop_campaign_" + std::to_string(::getpid()) + "_" + stem;
}

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CampaignGenerator, SameSeedSameScenarioText) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    EXPECT_EQ(randomScenarioYaml(seed, false), randomScenarioYaml(seed, false));
    EXPECT_EQ(randomScenarioYaml(seed, true), randomScenarioYaml(seed, true));
  }
  EXPECT_NE(randomScenarioYaml(1, false), randomScenarioYaml(2, false));
}

TEST(CampaignGenerator, EveryCaseParsesAndStaysInItsRanges) {
  int circles = 0, members = 0, statics = 0, standing = 0, avoidable = 0;
  for (std::uint64_t seed = 1; seed <= 500; ++seed) {
    for (bool degraded : {false, true}) {
      Scenario s;
      ASSERT_NO_THROW(s = randomScenario(seed, degraded)) << "seed " << seed;
      ASSERT_GE(s.swarm.count, 2);
      ASSERT_LE(s.swarm.count, 20);
      ASSERT_GE(s.obstacles.size(), 1u);
      ASSERT_LE(s.obstacles.size(), 5u);
      ASSERT_LE(s.static_obstacles.size(), 2u);
      for (const auto& o : s.obstacles) {
        ASSERT_GE(o.speed, 0.0);
        ASSERT_LE(o.speed, 10.0);
      }
      ASSERT_GE(s.safety.d_obs, 5.0);
      ASSERT_LE(s.safety.d_obs, 16.0);
      ASSERT_GE(s.safety.d_v2v, 0.5);
      ASSERT_LE(s.safety.d_v2v, 5.0);
      const auto p = s.initialPositions();
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) ASSERT_GE((p[i] - p[j]).norm(), 5.0 - 1e-3);
      EXPECT_EQ(s.perfectSensing(), !degraded);
      if (degraded) {
        EXPECT_DOUBLE_EQ(s.sensing.range_noise, kCampaignRangeNoise);
        EXPECT_DOUBLE_EQ(s.communication.loss, kCampaignLoss);
      } else {
        (s.swarm.formation == "circle" ? circles : members)++;
        statics += s.static_obstacles.empty() ? 0 : 1;
        for (const auto& o : s.obstacles) standing += o.speed == 0.0 ? 1 : 0;
        avoidable += assessAvoidability(s).avoidable ? 1 : 0;
      }
    }
  }
  // Every kind of case occurs.
  EXPECT_GT(circles, 100);
  EXPECT_GT(members, 100);
  EXPECT_GT(statics, 100);
  EXPECT_GT(standing, 20);
  EXPECT_GT(avoidable, 250);
}

TEST(CampaignGenerator, DegradedCasesFlyTheSameGeometry) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Scenario a = randomScenario(seed, false), b = randomScenario(seed, true);
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
    for (std::size_t i = 0; i < a.obstacles.size(); ++i)
      EXPECT_EQ(a.obstacles[i].position, b.obstacles[i].position);
    EXPECT_EQ(a.initialPositions(), b.initialPositions());
  }
}

TEST(CampaignAvoidability, StatesWhyACaseCannotBeAvoided) {
  Scenario s = parseScenario(R"(
swarm: {count: 2, radius: 10, speed: 10, destination: [300, 0]}
sensing: {detection_range: 50, avoid_distance: 30}
obstacles:
  - {position: [200, 0], speed: 0, heading_deg: 0}
)", "t");
  EXPECT_TRUE(assessAvoidability(s).avoidable) << assessAvoidability(s).reason;
  // Head-on at 10 + 10 m/s from a start inside D_a.
  s.obstacles[0].position = Vec2(35, 0);
  s.obstacles[0].speed = 10;
  s.obstacles[0].heading = 3.14159265358979;
  EXPECT_FALSE(assessAvoidability(s).avoidable);
  EXPECT_NE(assessAvoidability(s).reason.find("within D_a"), std::string::npos);
  // A building on a member's start.
  s.obstacles.clear();
  StaticObstacleSpec b;
  b.shape = StaticObstacleSpec::Shape::Cylinder;
  b.center = Vec2(10, 0);
  b.radius = 3;
  s.static_obstacles.push_back(b);
  EXPECT_FALSE(assessAvoidability(s).avoidable);
}

TEST(CampaignAvoidability, TheLeadTimeGivesTheSwarmTheTimeItAddsToD_a) {
  // Head-on at 10 + 10 m/s: from D_a = 15 m the swarm has about 0.75 s, less than the escape
  // (about 1 s); with a lead time of 1 s D_a becomes 25 m (1.25 s).
  Scenario s = parseScenario(R"(
swarm: {count: 2, radius: 10, speed: 10, destination: [300, 0]}
sensing: {detection_range: 50, avoid_distance: 15}
obstacles:
  - {position: [200, 0], speed: 10, heading_deg: 180}
)", "t");
  EXPECT_FALSE(assessAvoidability(s).avoidable);
  s.sensing.avoid_lead_time = 1.0;
  EXPECT_TRUE(assessAvoidability(s).avoidable) << assessAvoidability(s).reason;
}

TEST(CampaignAvoidability, LateralEscapeTime) {
  EXPECT_DOUBLE_EQ(lateralEscapeTime(0.0, 10, 0.5), 0.0);
  // v / w (1 - cos w t) = width.
  const double t = lateralEscapeTime(2.0, 10.0, 0.5);
  EXPECT_NEAR(10.0 / 0.5 * (1 - std::cos(0.5 * t)), 2.0, 1e-9);
  EXPECT_TRUE(std::isinf(lateralEscapeTime(100.0, 10.0, 0.5)));
}

class CampaignE2Coop : public ::testing::TestWithParam<bool> {
 protected:
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer a flight is some ten times slower: the sanitizer run flies the first
  // ten seeds (memory errors show on any), the release suite all forty.
  static constexpr std::uint64_t kSeeds = 10;
#else
  static constexpr std::uint64_t kSeeds = 40;
#endif
  /// Flies seeds 1..kSeeds and returns the avoidable ones that collided; checks NaN/inf on the way.
  std::set<std::uint64_t> avoidableCollisions() {
    const bool degraded = GetParam();
    std::set<std::uint64_t> collided;
    int avoidable = 0;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const Scenario s = randomScenario(seed, degraded);
      const Avoidability a = assessAvoidability(s);
      const CaseOutcome c = judgeFlight(fly(s, seed));
      EXPECT_FALSE(c.non_finite) << "seed " << seed;
      if (!a.avoidable) continue;
      ++avoidable;
      if (c.collided) collided.insert(seed);
    }
    EXPECT_GE(avoidable, int(kSeeds / 2));
    return collided;
  }
  static std::string replay(std::uint64_t seed, bool degraded) {
    return "e2coop campaign --replay " + std::to_string(seed) + " --planner E2Coop" +
           (degraded ? " --degraded" : "") + " --out DIR";
  }
};

// The issue's requirement on a CI-sized slice of the campaign (seeds 1..40; docs/safety.md has
// the 1000-case runs): no NaN/inf, and no collision in any avoidable case.
TEST_P(CampaignE2Coop, NoNaNAndZeroCollisionsInAvoidableCases) {
  for (std::uint64_t seed : avoidableCollisions())
    ADD_FAILURE() << "collision in avoidable seed " << seed << ": " << replay(seed, GetParam());
}

std::string sensingName(const ::testing::TestParamInfo<bool>& p) {
  return p.param ? "Degraded" : "Perfect";
}
INSTANTIATE_TEST_SUITE_P(PerfectAndDegraded, CampaignE2Coop, ::testing::Values(false, true),
                         sensingName);

// The 1000-case campaign's closest calls with the field-unit edge (docs/safety.md): seed 195, two
// members turning side by side, each predicting the other to fly straight on, touched (seed 522
// came to 0.68 m); seed 451 with degraded sensing, two members head-on in a dense swarm, both
// planning again against the other's previous plan, swerved to the same side and touched. With the
// turning prediction and the yield rule all keep well clear. The control: without the yield rule,
// seed 374 (degraded) brings two members within D_v2v of each other (0.38 m surface to surface,
// found by a 500-case degraded campaign with yield_rule: 0, which had no member collision since
// D_v2v is kept between the surfaces); if a later change makes that flight keep clear, the case
// no longer shows the failure and wants another seed from such a campaign (the control therefore
// flies the configuration of that campaign).
TEST(CampaignE2CoopRegression, MembersTurningSideBySideOrHeadOnKeepApart) {
  for (const auto& [seed, degraded] :
       {std::pair{195u, false}, {522u, false}, {451u, true}, {374u, true}}) {
    const Scenario s = randomScenario(seed, degraded);
    ASSERT_TRUE(assessAvoidability(s).avoidable) << seed;
    const Flight f = fly(s, seed);
    EXPECT_FALSE(judgeFlight(f).collided) << "seed " << seed;
    EXPECT_GT(f.metrics.min_uav_distance, 1.0) << "seed " << seed;
  }
  // The control flies the configuration the seed was found with (before the moving-obstacle
  // extensions of docs/e2coop.md, which happen to keep this pair apart too) without the yield rule.
  Scenario earlier = randomScenario(374, true);
  earlier.sensing.release_window = 0.0;  // the framework's earlier release rule
  earlier.sensing.release_guided = 0;
  const Flight without =
      fly(earlier, 374,
          {{"yield_rule", 0.0}, {"speed_choice", 0.0}, {"power_energy", 0.0}, {"keep_d_obs", 0.0},
           {"release_clear", 0.0}, {"pass_behind", 0.0}, {"obstacle_horizon", 4.0},
           {"turn_reference_deg", 360.0}, {"safeguard_shield", 0.0}, {"linger_weight", 0.0}});
  EXPECT_LT(without.metrics.min_uav_distance, earlier.safety.d_v2v);
  EXPECT_GT(without.metrics.uav_violations, 0);
}

// The 1000-case campaign's two collisions with keep_d_obs (issue 13): slow swarms (4.6 and
// 5.4 m/s) among several faster obstacles, where keeping D_obs from one obstacle drew a member into
// another (seed 946: it held its course into an obstacle closing from 44 m). The contact share of
// the clearance term now outweighs any D_obs share (contact_weight 10); with the earlier weight 1
// (and without the safeguard shield and the lingering cost, which came later and keep these
// members clear too, under the framework's earlier release rule) both collide again.
TEST(CampaignE2CoopRegression, KeepingD_obsFromOneObstacleNeverBuysContactWithAnother) {
  for (unsigned seed : {690u, 946u}) {
    const Scenario s = randomScenario(seed, false);
    ASSERT_TRUE(assessAvoidability(s).avoidable) << seed;
    EXPECT_FALSE(judgeFlight(fly(s, seed)).collided) << "seed " << seed;
    Scenario earlier = s;
    earlier.sensing.release_guided = 0;
    EXPECT_TRUE(judgeFlight(fly(earlier, seed, {{"contact_weight", 1.0}, {"safeguard_shield", 0.0},
                                                {"linger_weight", 0.0}}))
                    .collided)
        << "seed " << seed << " no longer shows the failure without the contact weight";
  }
}

// The 1000-case campaign's closest call with the safeguard shield (seed 534: a 4.1 m/s swarm
// among obstacles at 7.6 and 8.2 m/s): the shield's escapes from the obstacles it guards led a
// member to 0.14 m of one it did not guard (not holdable for it). Guarding that one against contact
// too (shield_contact_unholdable, the default since 2026-12-21; benchmarks/RESULTS.md) keeps it
// 5.5 m away.
TEST(CampaignE2CoopRegression, TheShieldsEscapesKeepOffObstaclesItDoesNotGuard) {
  const Scenario s = randomScenario(534, false);
  ASSERT_TRUE(assessAvoidability(s).avoidable);
  const Flight guarded = fly(s, 534);
  EXPECT_FALSE(judgeFlight(guarded).collided);
  EXPECT_GT(guarded.metrics.min_obstacle_distance, 3.0);
  // The control: the configuration the close call was found with (without the contact guard, with
  // the shield's earlier lost tolerance, 1 m, and with the guidance flying every nominal member;
  // the lost tolerance 0.25 m or shield_nominal alone keeps this member 5.5 m away too).
  const Flight plain = fly(s, 534, {{"shield_contact_unholdable", 0.0},
                                    {"shield_lost_tolerance", 1.0},
                                    {"shield_nominal", 0.0}});
  EXPECT_FALSE(judgeFlight(plain).collided);
  EXPECT_LT(plain.metrics.min_obstacle_distance, 1.0)
      << "seed 534 no longer shows the close call without the contact guard: update this test";
}

// Two campaign pincers: a member between two obstacles converging on it from both sides. Each
// encounter alone could hold D_obs when it started, so its violations count as feasible; by the
// joint criterion (docs/safety.md) no manoeuvre held D_obs from both once the second was detected,
// and none counts. Seed 534 (two crossers at 7.6 and 8.2 m/s) with the shield's earlier lost
// tolerance (1 m; with 0.25 m its member keeps D_obs in the feasible encounter) and fresh seed
// 70581, both with the guidance flying every nominal member (with shield_nominal, the default
// since 2026-12-21, both keep D_obs throughout).
TEST(CampaignE2CoopRegression, APincerIsFeasibleAloneButNotJointly) {
  const std::vector<std::pair<unsigned, std::vector<std::pair<std::string, double>>>> pincers = {
      {534u, {{"shield_lost_tolerance", 1.0}, {"shield_nominal", 0.0}}},
      {70581u, {{"shield_nominal", 0.0}}}};
  for (const auto& [seed, params] : pincers) {
    const Flight f = fly(randomScenario(seed, false), seed, params);
    EXPECT_GT(f.metrics.feasible_obstacle_violations, 0)
        << "seed " << seed << " no longer breaks D_obs in an encounter feasible alone";
    EXPECT_EQ(f.metrics.jointly_feasible_obstacle_violations, 0) << "seed " << seed;
    int member_steps = 0, member_joint = 0;
    for (const auto& u : f.metrics.uavs) {
      member_steps += u.feasible_obstacle_violations;
      member_joint += u.jointly_feasible_obstacle_violations;
      EXPECT_LE(u.jointly_feasible_obstacle_violations, u.feasible_obstacle_violations);
    }
    EXPECT_GT(member_steps, 0) << "seed " << seed;
    EXPECT_EQ(member_joint, 0) << "seed " << seed;
  }
}

// Seed 628 (a 6.3 m/s swarm; a 0.8 m/s obstacle and a 9.1 m/s crosser): between the two
// encounters the shared guidance flew a released member toward the gap the crosser was closing,
// before the crosser came within D_a. When it did, the shield had no escape left, and the member
// came 2 m inside D_obs in an encounter that was jointly holdable. With shield_nominal (the
// default since 2026-12-21) E2Coop takes the member from the guidance at the step its arc would
// leave no escape, and D_obs is kept.
TEST(CampaignE2CoopRegression, AMemberTheGuidanceFliesIntoAClosingGapIsTakenOver) {
  const Scenario s = randomScenario(628, false);
  ASSERT_TRUE(assessAvoidability(s).avoidable);
  const Flight taken = fly(s, 628);
  EXPECT_FALSE(judgeFlight(taken).collided);
  EXPECT_EQ(taken.metrics.jointly_feasible_obstacle_violations, 0);
  EXPECT_EQ(taken.metrics.feasible_obstacle_violations, 0);
  EXPECT_TRUE(taken.metrics.reached_goal);
  const Flight guided = fly(s, 628, {{"shield_nominal", 0.0}});
  EXPECT_GT(guided.metrics.jointly_feasible_obstacle_violations, 0)
      << "seed 628 no longer breaks D_obs with the guidance flying the member: update this test";
}

// Degraded seeds 322 and 760: a member flies alongside a tracked obstacle at the edge of the
// shield's margin, and the track's jitter (0.1-0.3 m a step) puts it inside the margin; the
// fittest candidate that still kept an escape at D_obs rode D_obs's edge, and the next jump took
// it 0.14-0.30 m inside D_obs by the true distance. With shield_recover (the default since
// 2026-12-21) the shield takes the candidate that wins the margin back, and D_obs is kept.
TEST(CampaignE2CoopRegression, AMemberANoisyTrackPutsInsideTheMarginWinsItBack) {
  for (unsigned seed : {322u, 760u}) {
    const Scenario s = randomScenario(seed, true);
    const Flight recovering = fly(s, seed);
    EXPECT_EQ(recovering.metrics.feasible_obstacle_violations, 0) << "seed " << seed;
    EXPECT_FALSE(judgeFlight(recovering).collided) << "seed " << seed;
    // The control flies the configuration the cases were found with (member conflicts judged at
    // the step ends, before continuous_conflicts, which changes these flights too and keeps 322
    // clear on its own): there shield_recover alone decides.
    const Flight found = fly(s, seed, {{"continuous_conflicts", 0.0}});
    EXPECT_EQ(found.metrics.feasible_obstacle_violations, 0) << "seed " << seed;
    const Flight riding = fly(s, seed, {{"shield_recover", 0.0}, {"continuous_conflicts", 0.0}});
    EXPECT_GT(riding.metrics.feasible_obstacle_violations, 0)
        << "degraded seed " << seed << " keeps D_obs without shield_recover: update this test";
  }
}

// Degraded seed 506: 18 members at 4-6 m/s, three of them 1 m apart, alternating between escaping
// and yielding. Two of them crossed each other within a step while their paths, judged at the step
// ends, kept 0.9 m (contact plus contact_margin) apart: 0.04 m of surface distance with the
// defaults of 2026-12-21 and a collision with shield_sigma_margin 1. Judged over each step as a
// whole (continuous_conflicts, the default) they keep apart.
TEST(CampaignE2CoopRegression, MembersCrossingWithinAStepAreSeenAsConflicts) {
  const Scenario s = randomScenario(506, true);
  ASSERT_TRUE(assessAvoidability(s).avoidable);
  const Flight continuous = fly(s, 506);
  EXPECT_FALSE(judgeFlight(continuous).collided);
  EXPECT_GT(continuous.metrics.min_uav_distance, 0.3);
  const Flight ends = fly(s, 506, {{"continuous_conflicts", 0.0}});
  EXPECT_LT(ends.metrics.min_uav_distance, 0.1)
      << "degraded seed 506 keeps apart with the step ends judged: update this test";
}

TEST(CampaignCommand, ReplayReproducesTheCampaignsRecord) {
  const std::string out = tempDir("run"), replay = tempDir("replay");
  fs::remove_all(out);
  fs::remove_all(replay);
  ASSERT_EQ(shell(kBinary + " campaign --count 3 --seed 7 --planners E2Coop --jobs 2 --degraded "
                            "--config " + kConfig + " --out " + out + " >/dev/null 2>&1"),
            0);
  std::istringstream csv(readFile(out + "/cases.csv"));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string cell; std::getline(cs, cell, ',');) cells.push_back(cell);
    return cells;
  };
  std::string header, row;
  std::getline(csv, header);
  ASSERT_TRUE(std::getline(csv, row));  // seed 7
  // The cells by column name (columns are added at the end of the header as metrics are added).
  const std::vector<std::string> names = split(header), values = split(row);
  ASSERT_EQ(values.size(), names.size()) << header << "\n" << row;
  std::map<std::string, std::string> cell;
  for (std::size_t k = 0; k < names.size(); ++k) cell[names[k]] = values[k];
  for (const char* name : {"seed", "collisions", "obstacle_violations", "uav_violations", "steps",
                           "min_obstacle_distance", "turning_energy",
                           "feasible_obstacle_violations", "avoidance_energy"})
    ASSERT_EQ(cell.count(name), 1u) << "no column " << name << " in " << header;
  ASSERT_EQ(cell["seed"], "7");
  ASSERT_EQ(shell(kBinary + " campaign --replay 7 --planner E2Coop --degraded --config " + kConfig +
                  " --out " + replay + " >/dev/null 2>&1"),
            0);
  EXPECT_EQ(readFile(replay + "/scenario.yaml"), randomScenarioYaml(7, true));
  const YAML::Node m = YAML::LoadFile(replay + "/metrics.json");
  for (const char* count : {"collisions", "obstacle_violations", "feasible_obstacle_violations",
                            "uav_violations", "steps"})
    EXPECT_EQ(m[count].as<std::string>(), cell[count]) << count;
  for (const char* real : {"min_obstacle_distance", "turning_energy", "avoidance_energy"})
    EXPECT_DOUBLE_EQ(m[real].as<double>(), std::stod(cell[real])) << real;
  // In process, the same flight again.
  const Flight f = fly(randomScenario(7, true), 7);
  EXPECT_EQ(std::to_string(f.metrics.steps), cell["steps"]);
  EXPECT_DOUBLE_EQ(f.metrics.turning_energy, std::stod(cell["turning_energy"]));
  EXPECT_DOUBLE_EQ(f.metrics.avoidance_energy, std::stod(cell["avoidance_energy"]));
  // --write-scenario writes the same file.
  const std::string file = replay + "/written.yaml";
  ASSERT_EQ(shell(kBinary + " campaign --write-scenario 7 " + file + " --degraded"), 0);
  EXPECT_EQ(readFile(file), randomScenarioYaml(7, true));
  // Bad input is exit status 2.
  EXPECT_EQ(shell(kBinary + " campaign --count x 2>/dev/null"), 2);
  EXPECT_EQ(shell(kBinary + " campaign --replay 3 2>/dev/null"), 2);
  fs::remove_all(out);
  fs::remove_all(replay);
}

}  // namespace
