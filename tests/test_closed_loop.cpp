// The closed loop end to end: scenario files in, flights out, metrics checked against the issue's
// acceptance criteria, plus the simulator's own rules with small fake planners.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "e2coop/arc.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "e2coop/vector_path.hpp"

namespace e2coop {
namespace {

std::string scenarioPath(const std::string& name) {
  return std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/" + name + ".yaml";
}

Flight fly(const std::string& scenario, const std::vector<std::string>& overrides = {},
           std::uint64_t seed = 1, const std::string& name = "E2Coop") {
  static PlannerRegistry registry;
  static PluginLoader loader;
  static const bool loaded = [] {
    loader.load("e2coop_planners", registry);  // the modules built next to this test
    loader.load("e2coop_baselines", registry);
    return true;
  }();
  (void)loaded;
  const Scenario s = loadScenario(scenarioPath(scenario), overrides);
  const auto config = loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  auto planner = instantiate(config, name, registry);
  Simulator sim(s, *planner, seed);
  return sim.run(name, name);
}

class DemoFlight : public ::testing::TestWithParam<std::string> {};

TEST_P(DemoFlight, ReachesTheDestinationKeepingMembersApartAndOutOfTheForbiddenArea) {
  const Flight f = fly(GetParam());
  const FlightMetrics& m = f.metrics;
  EXPECT_TRUE(m.reached_goal);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.uav_violations, 0) << "closest members " << m.min_uav_distance << " m";
  EXPECT_LE(m.longestEpisode(EpisodeKind::ObstacleViolation), 1)
      << "closest approach " << m.min_obstacle_distance;
  EXPECT_EQ(m.rejected_arcs, 0);
  // It did avoid: some member left the nominal guidance.
  int avoiding = 0;
  for (const auto& u : m.uavs) avoiding += u.avoiding_steps;
  EXPECT_GT(avoiding, 0);
}

INSTANTIATE_TEST_SUITE_P(PaperDemonstration, DemoFlight,
                         ::testing::Values("demo_single", "demo_double"));

class PaperScenario : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PaperScenario, ReachesTheDestinationWithoutCollision) {
  const auto& [name, speed] = GetParam();
  const Flight f = fly(name, {"obstacles[0].speed=" + std::to_string(speed)});
  EXPECT_TRUE(f.metrics.reached_goal);
  EXPECT_EQ(f.metrics.collisions, 0) << "closest approach " << f.metrics.min_obstacle_distance;
  EXPECT_EQ(f.metrics.rejected_arcs, 0);
}

INSTANTIATE_TEST_SUITE_P(FrontAndSide, PaperScenario,
                         ::testing::Combine(::testing::Values("obstacle_in_front",
                                                              "obstacle_on_side"),
                                            ::testing::Values(0, 5, 10)));

// Issue 13's reproducers: members ran ahead of an obstacle crossing faster than the swarm, turned
// some 80 deg off course and were caught from behind. At 6 m/s against the swarm's 5 m/s D_obs
// can be held, and E2Coop holds it; at 12 m/s it cannot (feasibility.hpp), and E2Coop comes no
// closer than the criterion's best manoeuvre would. Both times it uses less energy than PPSO.
TEST(ClosedLoop, ACrossingObstacleFasterThanTheSwarmIsPassedAtD_obsOrAsCloseAsUnavoidable) {
  for (const char* obstacle_speed : {"6", "12"}) {
    const std::vector<std::string> set = {"swarm.speed=5",
                                          std::string("obstacles[0].speed=") + obstacle_speed};
    const Flight f = fly("obstacle_on_side", set);
    const Flight ppso = fly("obstacle_on_side", set, 1, "PPSO");
    const FlightMetrics& m = f.metrics;
    SCOPED_TRACE(std::string("obstacle at ") + obstacle_speed + " m/s");
    EXPECT_TRUE(m.reached_goal);
    EXPECT_EQ(m.collisions, 0);
    EXPECT_EQ(m.feasible_obstacle_violations, 0) << "closest " << m.min_obstacle_distance;
    EXPECT_LE(m.infeasible_shortfall, 0.0);
    EXPECT_LT(m.avoidance_energy, ppso.metrics.avoidance_energy);
    EXPECT_LT(m.turning_energy, ppso.metrics.turning_energy);
  }
  // The 6 m/s crossing keeps D_obs outright.
  EXPECT_EQ(fly("obstacle_on_side", {"swarm.speed=5", "obstacles[0].speed=6"}).metrics.obstacle_violations, 0);
}

TEST(ClosedLoop, SameSeedSameFlightDifferentSeedDifferentFlight) {
  const auto a = fly("obstacle_in_front", {}, 4), b = fly("obstacle_in_front", {}, 4),
             c = fly("obstacle_in_front", {}, 5);
  EXPECT_EQ(toJson(a.metrics, false), toJson(b.metrics, false));
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  bool differs = a.trajectory.size() != c.trajectory.size();
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].state.position, b.trajectory[i].state.position);
    if (!differs && a.trajectory[i].state.position != c.trajectory[i].state.position) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(ClosedLoop, EveryVectorPathFliesTheSameFlightToTheBit) {
  // The batched field kernel runs on the widest vector unit the CPU has (vector_path.hpp); every
  // path must fly the same flight, not a nearly equal one.
  const std::vector<VectorPath> paths = availableVectorPaths();
  if (paths.size() < 2) GTEST_SKIP() << "this CPU has one vector path only (baseline)";
  const VectorPath saved = vectorPath();
  for (const char* scenario : {"obstacle_in_front", "obstacle_on_side"}) {
    setVectorPath(paths.front());
    const Flight a = fly(scenario, {}, 3);
    for (std::size_t p = 1; p < paths.size(); ++p) {
      setVectorPath(paths[p]);
      const Flight b = fly(scenario, {}, 3);
      EXPECT_EQ(toJson(a.metrics, false), toJson(b.metrics, false))
          << scenario << ": " << vectorPathName(paths[p]);
      ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
      for (std::size_t i = 0; i < a.trajectory.size(); ++i)
        ASSERT_EQ(a.trajectory[i].state.position, b.trajectory[i].state.position)
            << scenario << ": " << vectorPathName(paths[p]) << " sample " << i;
    }
  }
  setVectorPath(saved);
}

// ----- the simulator's rules, with fake planners ---------------------------------------------

/// Records what it was asked and answers with a configurable arc.
class FakePlanner : public LocalPlanner {
 public:
  enum class Answer { Nominal, NaN, TooLong } answer = Answer::Nominal;
  int calls = 0;
  std::vector<SwarmView> views;

  const std::vector<ParamSpec>& paramSpecs() const override { return specs_; }
  void setParam(const std::string&, double) override {}
  double getParam(const std::string&) const override { return 0; }
  void reset(const PlanningContext&, std::uint64_t) override { calls = 0; }
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override {
    ++calls;
    if (views.size() < 3) views.push_back(view);
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      if (view.modes[i] != Mode::Avoiding) continue;
      if (answer == Answer::NaN) arcs[i].curvature = std::numeric_limits<double>::quiet_NaN();
      if (answer == Answer::TooLong) arcs[i].length *= 10;
    }
  }

 private:
  std::vector<ParamSpec> specs_;
};

const char* kBase = R"(
name: rules
time_step: 0.2
max_time: 60
swarm: {count: 3, radius: 10, speed: 10, destination: [300, 0]}
sensing: {detection_range: 50, avoid_distance: 30}
safety: {d_obs: 5, d_v2v: 0.5}
)";

/// Keeps what it is handed, in order.
struct RecordingSink final : SampleSink {
  std::vector<TrajectorySample> trajectory_samples;
  std::vector<ObstacleSample> obstacle_samples;
  void trajectory(const TrajectorySample& s) override { trajectory_samples.push_back(s); }
  void obstacle(const ObstacleSample& s) override { obstacle_samples.push_back(s); }
};

// A streamed flight (Simulator::streamSamplesTo, as `e2coop run --out` flies) hands over exactly
// the samples a kept flight holds, each once and in order, the start's included, and flies the
// same flight; a sink set mid-flight gets the samples kept so far first.
TEST(Simulator, StreamedSamplesAreTheKeptOnesAndTheFlightIsTheSame) {
  static PlannerRegistry registry;
  static PluginLoader loader;
  loader.load("e2coop_planners", registry);
  const Scenario s = loadScenario(scenarioPath("obstacle_on_side"));
  const auto config = loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  auto kept_planner = instantiate(config, "E2Coop", registry);
  const Flight kept = Simulator(s, *kept_planner, 3).run();
  ASSERT_GT(kept.trajectory.size(), 100u);
  ASSERT_GT(kept.obstacles.size(), 10u);
  auto same = [](const TrajectorySample& a, const TrajectorySample& b) {
    return a.t == b.t && a.uav == b.uav && a.state.position == b.state.position &&
           a.state.heading == b.state.heading && a.state.speed == b.state.speed &&
           a.mode == b.mode;
  };
  for (const int switch_at : {0, 17}) {  // streamed from the start; from step 17 on
    auto planner = instantiate(config, "E2Coop", registry);
    Simulator sim(s, *planner, 3);
    RecordingSink sink;
    for (int k = 0; k < switch_at; ++k) sim.step();
    sim.streamSamplesTo(&sink);
    while (sim.step()) {
    }
    const Flight streamed = sim.finish();
    EXPECT_TRUE(streamed.trajectory.empty());
    EXPECT_TRUE(streamed.obstacles.empty());
    ASSERT_EQ(sink.trajectory_samples.size(), kept.trajectory.size()) << switch_at;
    ASSERT_EQ(sink.obstacle_samples.size(), kept.obstacles.size()) << switch_at;
    for (std::size_t k = 0; k < kept.trajectory.size(); ++k)
      ASSERT_TRUE(same(sink.trajectory_samples[k], kept.trajectory[k])) << switch_at << " " << k;
    for (std::size_t k = 0; k < kept.obstacles.size(); ++k) {
      ASSERT_EQ(sink.obstacle_samples[k].t, kept.obstacles[k].t);
      ASSERT_EQ(sink.obstacle_samples[k].obstacle, kept.obstacles[k].obstacle);
      ASSERT_EQ(sink.obstacle_samples[k].position, kept.obstacles[k].position);
    }
    EXPECT_EQ(streamed.metrics.turning_energy, kept.metrics.turning_energy);
    EXPECT_EQ(streamed.metrics.flight_energy, kept.metrics.flight_energy);
    EXPECT_EQ(streamed.metrics.min_obstacle_distance, kept.metrics.min_obstacle_distance);
    EXPECT_EQ(streamed.metrics.steps, kept.metrics.steps);
  }
}

TEST(Simulator, WithoutObstaclesTheNominalGuidanceFliesStraightToTheDestination) {
  const Scenario s = parseScenario(kBase, "rules.yaml");
  FakePlanner planner;
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  EXPECT_TRUE(f.metrics.reached_goal);
  EXPECT_EQ(planner.calls, 0);
  EXPECT_NEAR(f.metrics.turning_energy, 0.0, 1e-9);
  EXPECT_NEAR(f.metrics.flight_time, (300.0 - 5.0) / 10.0, 0.3);
  EXPECT_EQ(f.trajectory.size(), 3u * std::size_t(f.metrics.steps + 1));
}

TEST(Simulator, AnObstacleBeyondDetectionRangeIsNeverAvoided) {
  const Scenario s = parseScenario(std::string(kBase) + R"(
obstacles: [{position: [150, 80], speed: 0, heading_deg: 0}]
)", "rules.yaml");
  FakePlanner planner;
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  EXPECT_EQ(planner.calls, 0);
  // R_d is centre to centre, the metric surface to surface (the member's radius 0.3 m off).
  EXPECT_GT(f.metrics.min_obstacle_distance, 50.0 - 0.3);
}

TEST(Simulator, AvoidanceStartsWithinTheAvoidDistanceAndEveryoneShareOneSnapshot) {
  const Scenario s = parseScenario(std::string(kBase) + R"(
obstacles: [{position: [150, 0], speed: 0, heading_deg: 180}]
)", "rules.yaml");
  FakePlanner planner;
  Simulator sim(s, planner, 1);
  double first_avoid = -1;
  while (sim.step()) {
    if (first_avoid < 0 && planner.calls > 0) first_avoid = sim.time();
  }
  ASSERT_FALSE(planner.views.empty());
  const SwarmView& v = planner.views.front();
  // When the swarm started avoiding, some member was within D_a and none had been before (D_a is
  // measured from the obstacle's surface to the member's, as d_obs is).
  double nearest = 1e9;
  for (const auto& m : v.members)
    nearest = std::min(nearest, (m.position - Vec2(150, 0)).norm() - s.obstacles[0].radius -
                                    s.swarm.uav_radius);
  EXPECT_LT(nearest, 30.0);
  EXPECT_GT(nearest, 30.0 - 2 * 10 * 0.2);
  ASSERT_EQ(v.threats.size(), 1u);
  EXPECT_EQ(v.members.size(), 3u);
  EXPECT_EQ(v.previous_arcs.size(), 3u);
  EXPECT_EQ(v.nominal.size(), 3u);
}

TEST(Simulator, WithALeadTimeAFasterObstacleIsAvoidedFarther) {
  // A head-on obstacle at 10 m/s: with avoid_lead_time 2 s the swarm starts avoiding at
  // D_a + 2 s x 10 m/s = 50 m (D_a = 30 m, R_d raised to 80 m so that it is seen in time);
  // a standing one is avoided at D_a, as without the lead time.
  auto nearestAtStart = [](double obstacle_speed) {
    std::string text = std::string(kBase) + "obstacles: [{position: [250, 0], speed: " +
                       std::to_string(obstacle_speed) + ", heading_deg: 180}]\n";
    const std::string sensing = "sensing: {detection_range: 50, avoid_distance: 30}";
    text.replace(text.find(sensing), sensing.size(),
                 "sensing: {detection_range: 80, avoid_distance: 30, avoid_lead_time: 2}");
    const Scenario s = parseScenario(text, "rules.yaml");
    FakePlanner planner;
    Simulator sim(s, planner, 1);
    while (sim.step() && planner.calls == 0) {
    }
    EXPECT_FALSE(planner.views.empty());
    if (planner.views.empty()) return -1.0;
    const SwarmView& v = planner.views.front();
    double nearest = 1e9;  // surface to surface, as D_a is measured
    for (const auto& m : v.members)
      nearest = std::min(nearest, (m.position - v.obstacles.front().position).norm() -
                                      s.obstacles[0].radius - s.swarm.uav_radius);
    return nearest;
  };
  const double fast = nearestAtStart(10.0), standing = nearestAtStart(0.0);
  EXPECT_LT(fast, 50.0);
  EXPECT_GT(fast, 50.0 - 2 * 20 * 0.2);
  EXPECT_LT(standing, 30.0);
  EXPECT_GT(standing, 30.0 - 2 * 10 * 0.2);
}

class RejectedArcs : public ::testing::TestWithParam<FakePlanner::Answer> {};

TEST_P(RejectedArcs, ImpossibleArcsAreRefusedAndTheMemberHoldsItsCourse) {
  const Scenario s = parseScenario(std::string(kBase) + R"(
obstacles: [{position: [150, 15], speed: 0, heading_deg: 180}]
)", "rules.yaml");
  FakePlanner planner;
  planner.answer = GetParam();
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  EXPECT_GT(f.metrics.rejected_arcs, 0);
  for (const auto& t : f.trajectory) {
    ASSERT_TRUE(t.state.position.allFinite());
    ASSERT_LE(t.state.speed, 10.0 * 1.2 + 1e-9);
  }
  EXPECT_TRUE(std::isfinite(f.metrics.turning_energy));
}

INSTANTIATE_TEST_SUITE_P(Faults, RejectedArcs,
                         ::testing::Values(FakePlanner::Answer::NaN, FakePlanner::Answer::TooLong));

// LocalPlanner::claim: a planner may take over a member the guidance flies. The claimed member
// is Avoiding in the view plan() gets and in the record; unclaimed members stay with the
// guidance, and the planner is asked only at steps with a nominal member and a perceived
// obstacle.
class ClaimingPlanner final : public LocalPlanner {
 public:
  int claims = 0, plans = 0, claimed_planned = 0, others_avoiding = 0;
  const std::vector<ParamSpec>& paramSpecs() const override { return specs_; }
  void setParam(const std::string&, double) override {}
  double getParam(const std::string&) const override { return 0; }
  void reset(const PlanningContext&, std::uint64_t) override {}
  void claim(const SwarmView& view, std::vector<bool>& claimed) override {
    ++claims;
    EXPECT_FALSE(view.obstacles.empty());
    EXPECT_EQ(claimed.size(), view.members.size());
    claimed[0] = true;
  }
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override {
    ++plans;
    EXPECT_EQ(view.modes[0], Mode::Avoiding);
    claimed_planned += view.modes[0] == Mode::Avoiding;
    for (std::size_t i = 1; i < view.modes.size(); ++i)
      others_avoiding += view.modes[i] == Mode::Avoiding;
    arcs[0].curvature = 0.01;  // a gentle left turn
  }

 private:
  std::vector<ParamSpec> specs_;
};

TEST(Simulator, AClaimedMemberIsPlannedAndRecordedAsAvoiding) {
  // An obstacle far off the route: detected (R_d 50 m) but never within D_a.
  const Scenario s = parseScenario(std::string(kBase) + R"(
obstacles: [{position: [150, 45], speed: 0, heading_deg: 0}]
)", "rules.yaml");
  ClaimingPlanner planner;
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  EXPECT_GT(planner.claims, 0);
  EXPECT_EQ(planner.plans, planner.claims);  // every claiming step planned the claimed member
  EXPECT_EQ(planner.others_avoiding, 0);     // nobody else left the guidance
  ASSERT_EQ(f.metrics.uavs.size(), 3u);
  EXPECT_EQ(f.metrics.uavs[0].avoiding_steps, planner.plans);
  EXPECT_EQ(f.metrics.uavs[1].avoiding_steps, 0);
  EXPECT_GT(f.metrics.uavs[0].turning_energy, f.metrics.uavs[1].turning_energy);
  // Without a perceived obstacle the planner is not asked.
  ClaimingPlanner idle;
  Simulator(parseScenario(kBase, "rules.yaml"), idle, 1).run();
  EXPECT_EQ(idle.claims, 0);
  EXPECT_EQ(idle.plans, 0);
}

TEST(Simulator, CollisionsAndViolationsAreCountedApart) {
  // Nominal flight straight through a standing obstacle on member 0's path; the fake planner keeps
  // the nominal arcs, so the member hits it.
  const Scenario s = parseScenario(std::string(kBase) + R"(
obstacles: [{position: [150, 0], speed: 0, heading_deg: 0, radius: 0.5}]
)", "rules.yaml", {"swarm.count=1"});
  FakePlanner planner;
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  EXPECT_GE(f.metrics.collisions, 1);
  EXPECT_GT(f.metrics.obstacle_violations, f.metrics.collisions);  // d_obs 5 >> bodies' 0.8
  // Surface to surface: the bodies overlapped (it was "< 0.8", centre to centre, before the
  // distances were measured between the surfaces).
  EXPECT_LT(f.metrics.min_obstacle_distance, 0.0);
  // 2 x 5.8 m inside d_obs (from the surfaces: centres 5 + 0.8 m apart) at 2 m per step
  EXPECT_GE(f.metrics.longestEpisode(EpisodeKind::ObstacleViolation), 5);
}

}  // namespace
}  // namespace e2coop

namespace e2coop {
namespace {

TEST(Guidance, SeparationSteersConvergingMembersApartAndLeavesOthersAlone) {
  Scenario s;
  s.time_step = 0.2;
  s.swarm.speed = 10;
  std::vector<UavState> m(2);
  m[0].position = {0, 0};
  m[0].heading = 0.0;
  m[0].speed = 10;
  m[1].position = {10, 9};
  m[1].heading = -M_PI / 2;  // crossing member 0's way 10 m ahead, just behind it
  m[1].speed = 10;
  auto expected = [&] {
    return std::vector<Arc>{{m[0].position, m[0].heading, 0.0, 2.0}, {m[1].position, m[1].heading, 0.0, 2.0}};
  };
  const Arc straight{m[0].position, 0.0, 0.0, 2.0};
  const double separation = 3.0;
  const Arc a = separatedArc(0, straight, expected(), separation, s);
  EXPECT_TRUE(a.curvature != 0.0 || a.length != straight.length);  // turned or changed speed
  // The chosen arc keeps farther from member 1 over the next second than the straight one.
  auto closest = [&](const Arc& arc) {
    double d = 1e9;
    for (double t = 0.2; t <= 3.0 + 1e-9; t += 0.2)
      d = std::min(d, (arcPoint(arc, arc.length / 0.2 * t) - (m[1].position + Vec2(0, -10 * t))).norm());
    return d;
  };
  EXPECT_GT(closest(a), closest(straight));
  // Within the guidance's limits: no heading jump, turn rate and speed bounded.
  EXPECT_EQ(a.heading, m[0].heading);
  EXPECT_LE(std::abs(a.curvature * a.length), 30.0 * M_PI / 180.0 * 0.2 + 1e-12);
  EXPECT_LE(a.length, 10 * 1.2 * 0.2 + 1e-12);
  // Parallel members 20 m apart never come within 3 m: the desired arc stays.
  m[1].position = {0, 20};
  m[1].heading = 0.0;
  const Arc kept = separatedArc(0, straight, expected(), separation, s);
  EXPECT_EQ(kept.curvature, straight.curvature);
  EXPECT_EQ(kept.length, straight.length);
  // Gain 0 turns it off.
  m[1].position = {10, 9};
  m[1].heading = -M_PI / 2;
  s.guidance.separation_gain = 0.0;
  EXPECT_EQ(separatedArc(0, straight, expected(), separation, s).length, straight.length);
}

/// A dense swarm whose members turn back to their slots, crossing each other's way: `n` on a
/// circle of `radius`, flying +x at 10 m/s with headings a little off the course.
std::vector<Arc> crossingSwarm(int n, double radius, double dt) {
  std::vector<Arc> arcs;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const double heading = 0.25 * std::sin(3.0 * a + 0.5);
    arcs.push_back({radius * Vec2(std::cos(a), std::sin(a)), heading, -heading / (10.0 * dt * 4),
                    10.0 * dt});
  }
  return arcs;
}

/// The guidance's cost of `candidate` for member i, straight from its definition (simulator.hpp):
/// every other member, no shortcut.
double guidanceCost(const Arc& candidate, const Arc& desired, std::size_t i,
                    const std::vector<Arc>& expected, double separation, const Scenario& s,
                    double touch = 100.0, double touch_now = 1e6) {
  const GuidanceSpec& g = s.guidance;
  const double dt = s.time_step, vs = s.swarm.speed;
  const int samples = int(std::floor(g.separation_horizon / dt + 1e-9));
  const double max_turn = g.max_turn_rate_deg * M_PI / 180.0 * dt;
  const double dev_turn = (candidate.curvature * candidate.length - desired.curvature * desired.length) / max_turn;
  const double dev_speed = (candidate.length - desired.length) / dt / (vs * g.max_speed_ratio);
  auto path = [&](const Arc& arc, int turning, int k) {  // the end of step k (1-based)
    if (k <= turning) return arcPoint(arc, arc.length * k);
    const double end = arc.heading + arc.curvature * arc.length * turning;
    return Vec2(arcPoint(arc, arc.length * turning) +
                (k - turning) * arc.length * Vec2(std::cos(end), std::sin(end)));
  };
  // The closest approach of two points moving linearly from r0 apart to r1 apart.
  auto approach = [](const Vec2& r0, const Vec2& r1) {
    const Vec2 dr = r1 - r0;
    const double t = dr.squaredNorm() > 0 ? std::clamp(-r0.dot(dr) / dr.squaredNorm(), 0.0, 1.0) : 0.0;
    return (r0 + t * dr).norm();
  };
  const double contact = 2.0 * s.swarm.uav_radius;
  double crowd = 0.0;
  for (std::size_t j = 0; j < expected.size(); ++j) {
    if (j == i) continue;
    double worst = 0.0, mean = 0.0;
    bool touches = false, touches_now = false;
    Vec2 a = candidate.start, b = expected[j].start;
    // Within this step: the chords of four pieces each, within the contact plus twice both pieces'
    // sagittas (a sixteenth of each arc's, curvature length^2 / 8).
    const double sagittas = (std::abs(candidate.curvature) * candidate.length * candidate.length +
                             std::abs(expected[j].curvature) * expected[j].length *
                                 expected[j].length) / 8.0 / 16.0;
    for (int k = 1; k <= samples; ++k) {
      const Vec2 a1 = path(candidate, 5, k), b1 = path(expected[j], 1, k);
      // The closest approach over the step, both moving linearly.
      const double closest = approach(a - b, a1 - b1);
      if (closest < separation) worst = std::max(worst, 1.0 - closest / separation);
      // A touch: over the first step along the arcs themselves (four chords each), after it
      // between the samples.
      if (k > 1) touches = touches || closest < contact;
      for (int m = 1; k == 1 && m <= 4; ++m) {
        const Vec2 r0 = arcPoint(candidate, candidate.length * (m - 1) / 4.0) -
                        arcPoint(expected[j], expected[j].length * (m - 1) / 4.0);
        const Vec2 r1 = arcPoint(candidate, candidate.length * m / 4.0) -
                        arcPoint(expected[j], expected[j].length * m / 4.0);
        touches_now = touches_now || approach(r0, r1) < contact + 2.0 * sagittas;
      }
      const double d = (a1 - b1).norm();
      if (d < separation) mean += (1.0 - d / separation) * (1.0 - d / separation);
      a = a1;
      b = b1;
    }
    crowd += worst * worst + mean / samples + (touches_now ? touch_now : touches ? touch : 0.0);
  }
  return dev_turn * dev_turn + dev_speed * dev_speed + 20.0 * g.separation_gain * crowd;
}

TEST(Guidance, TheSearchsShortcutsChooseTheCheapestCandidate) {
  // The search skips members whose boxes are apart, candidates that can no longer win, and keeps
  // the others' predicted paths between calls: the arc it chooses is still the cheapest of the
  // candidates by the definition (within rounding), in a swarm dense enough to use them all.
  Scenario s;
  s.time_step = 0.2;
  s.swarm.speed = 10;
  const double separation = 3.5;
  std::vector<Arc> expected = crossingSwarm(40, 15.0, s.time_step);
  const std::vector<Arc> desired = expected;
  GuidancePredictions kept, moving;
  moving.setDrift(Vec2(2.0, 0.3));  // about the swarm's motion per step
  const double max_turn = s.guidance.max_turn_rate_deg * M_PI / 180.0 * s.time_step;
  int searched = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const Arc chosen = separatedArc(i, desired[i], expected, separation, s, {}, kept);
      // Kept predictions or fresh ones, culled in a frame moving with the swarm or not: the same
      // arc.
      const Arc fresh = separatedArc(i, desired[i], expected, separation, s);
      EXPECT_EQ(chosen.curvature, fresh.curvature);
      EXPECT_EQ(chosen.length, fresh.length);
      const Arc drifting = separatedArc(i, desired[i], expected, separation, s, {}, moving);
      EXPECT_EQ(drifting.curvature, chosen.curvature);
      EXPECT_EQ(drifting.length, chosen.length);
      // The desired arc when it is clear, else the cheapest of the candidates (it is not one).
      const bool clear = guidanceCost(desired[i], desired[i], i, expected, separation, s) == 0.0;
      double best = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 11 && !clear; ++a)
        for (int b = 0; b < 5; ++b) {
          const double turn = max_turn * (2.0 * a / 10 - 1.0);
          const double length = 10.0 * (1.0 + 0.2 * (2.0 * b / 4 - 1.0)) * s.time_step;
          best = std::min(best, guidanceCost({desired[i].start, desired[i].heading, turn / length, length},
                                             desired[i], i, expected, separation, s));
        }
      if (clear) {
        EXPECT_EQ(chosen.curvature, desired[i].curvature);
        EXPECT_EQ(chosen.length, desired[i].length);
      } else {
        ++searched;
        const double cost = guidanceCost(chosen, desired[i], i, expected, separation, s);
        EXPECT_NEAR(cost, best, 1e-9 * std::max(1.0, best)) << "member " << i << " pass " << pass;
      }
      expected[i] = chosen;
    }
  }
  EXPECT_GT(searched, 20);  // the shortcuts were exercised
}

TEST(Guidance, ACandidateThatTouchesAnotherMemberLosesToOneThatDoesNot) {
  // Member 0 flies into a packed pair: one 0.66 m ahead of it, slower, one behind. Every
  // candidate falls far short of the separation, and by the shortfall alone the cheapest one runs
  // into the member ahead within this step (found by search; it does without the touch's cost).
  Scenario s;
  s.time_step = 0.2;
  s.swarm.speed = 10;
  s.swarm.uav_radius = 0.3;
  const double separation = 3.1;
  const Arc desired{{0, 0}, 0.0, 0.0405159, 2.0};
  const std::vector<Arc> expected{desired,
                                  {{0.663204, 0.0135668}, -0.0945482, 0.0114821, 1.69649},
                                  {{-0.892617, -0.222728}, -0.139231, -0.0254253, 1.82131}};
  const Arc chosen = separatedArc(0, desired, expected, separation, s);
  // Its arc of this step keeps the bodies apart from both (sampled finely along the arcs).
  for (std::size_t j = 1; j < expected.size(); ++j) {
    double least = 1e9;
    for (int m = 0; m <= 1000; ++m) {
      const double f = m / 1000.0;
      least = std::min(least, (arcPoint(chosen, chosen.length * f) -
                               arcPoint(expected[j], expected[j].length * f)).norm());
    }
    EXPECT_GE(least, 2.0 * s.swarm.uav_radius) << "member " << j;
  }
  // The cheapest by the definition without the touch's cost touches the member ahead.
  const double max_turn = s.guidance.max_turn_rate_deg * M_PI / 180.0 * s.time_step;
  double best = std::numeric_limits<double>::infinity();
  Arc by_shortfall = desired;
  for (int a = 0; a < 11; ++a)
    for (int b = 0; b < 5; ++b) {
      const double turn = max_turn * (2.0 * a / 10 - 1.0);
      const double length = 10.0 * (1.0 + 0.2 * (2.0 * b / 4 - 1.0)) * s.time_step;
      const Arc c{desired.start, desired.heading, turn / length, length};
      const double cost = guidanceCost(c, desired, 0, expected, separation, s, /*touch=*/0.0,
                                     /*touch_now=*/0.0);
      if (cost < best) {
        best = cost;
        by_shortfall = c;
      }
    }
  double least = 1e9;
  for (int m = 0; m <= 1000; ++m) {
    const double f = m / 1000.0;
    least = std::min(least, (arcPoint(by_shortfall, by_shortfall.length * f) -
                             arcPoint(expected[1], expected[1].length * f)).norm());
  }
  EXPECT_LT(least, 2.0 * s.swarm.uav_radius);
}

TEST(Guidance, APackedRingOpensWithoutContact) {
  // Twenty members on a 2 m circle, 2.6 cm between neighbouring bodies, far tighter than the
  // separation: the guidance opens the ring, and no two touch (before the touch's cost and the
  // second choices, 3 collisions in the first second, whatever the seed).
  const Flight f = fly("obstacle_in_front", {"swarm.count=20", "swarm.radius=2", "max_time=6"});
  EXPECT_EQ(f.metrics.collisions, 0);
  EXPECT_GT(f.metrics.min_uav_distance, 0.0);
}

TEST(Guidance, TwoHundredMembersPackedOnTheCircleStartWithoutContact) {
  // The 20 m circle with 200 members: 3 cm between neighbouring bodies. A touch within the step
  // being planned outweighs any number of touches predicted later, and a touch is judged along
  // the arcs, not only their chords: no two members touch while the ring opens (before, with one
  // cost for every touch and the chords alone, 9 pairs collided in its first 0.6 s).
  const Flight f = fly("obstacle_in_front", {"swarm.count=200", "max_time=1.2"});
  EXPECT_EQ(f.metrics.collisions, 0);
  EXPECT_GT(f.metrics.min_uav_distance, 0.0);
}

TEST(Guidance, SeparationKeepsMembersReturningToFormationFromColliding) {
  // Ten members on a tight circle (6 m between neighbours) meeting an obstacle head-on: after
  // avoiding, members cross each other's way back to their slots.
  for (std::uint64_t seed : {1, 2, 4}) {
    const Flight f = fly("obstacle_in_front", {"swarm.radius=10", "swarm.count=10"}, seed);
    EXPECT_TRUE(f.metrics.reached_goal);
    EXPECT_LE(f.metrics.collisions, 1) << "seed " << seed;  // 0 gain: 2, 1, 2 collisions
  }
}

}  // namespace
}  // namespace e2coop
