// Continuous safety checking (docs/safety.md, "How distances and collisions are measured"):
// collisions and violations between the samples and at t = 0, surface-to-surface distances, and
// E2Coop keeping D_obs from an obstacle's surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "e2coop/arc.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "e2coop/world.hpp"
#include "blind_planner.hpp"

namespace e2coop {
namespace {

/// Leaves every arc as the guidance planned it (the scenarios below sense so little that nobody
/// avoids, but for an obstacle that starts on the member).
using testing::Blind;

/// One UAV (radius 0.3 m) at 10 m/s from (0, 0) toward (300, 0), sensing made tiny, the guidance
/// not steering round buildings; `rest` adds obstacles or buildings.
Flight flyBlind(const std::string& rest) {
  const Scenario s = parseScenario(R"(
name: continuous
time_step: 0.2
max_time: 40
swarm: {count: 1, center: [0, 0], heading_deg: 0, speed: 10, destination: [300, 0], uav_radius: 0.3}
sensing: {detection_range: 0.1, avoid_distance: 0.05}
safety: {d_obs: 5, d_v2v: 0.5}
guidance: {separation_gain: 0}
)" + rest, "continuous.yaml");
  Blind planner;
  Simulator sim(s, planner, 1);
  return sim.run();
}

int episodes(const FlightMetrics& m, EpisodeKind kind) {
  return int(std::count_if(m.episodes.begin(), m.episodes.end(),
                           [&](const SafetyEpisode& e) { return e.kind == kind; }));
}

/// The closest the step ends ever came, centre to centre.
double sampledCentreDistance(const Flight& f) {
  double d = kInfinity;
  for (const auto& t : f.trajectory)
    for (const auto& o : f.obstacles)
      if (o.t == t.t && t.t > 0.0) d = std::min(d, (t.state.position - o.position).norm());
  return d;
}

TEST(Continuous, AHeadOnThroughFlightBetweenSamplesIsACollision) {
  // 10 + 10 m/s head-on: 4 m closer per 0.2 s step, so the bodies (0.3 + 0.5 m) are never in
  // contact at a sample (they are 2 m apart at t = 7.4 s and 2 m past each other at 7.6 s).
  const Flight f = flyBlind(
      "obstacles: [{position: [150, 0], speed: 10, heading_deg: 180, radius: 0.5}]\n");
  EXPECT_NEAR(sampledCentreDistance(f), 2.0, 1e-9);
  EXPECT_EQ(f.metrics.collisions, 1);
  ASSERT_EQ(episodes(f.metrics, EpisodeKind::CollisionObstacle), 1);
  // Centre through centre: the least surface distance is minus both radii.
  EXPECT_NEAR(f.metrics.min_obstacle_distance, -0.8, 1e-9);
  for (const auto& e : f.metrics.episodes) {
    if (e.kind != EpisodeKind::CollisionObstacle) continue;
    EXPECT_NEAR(e.start, (150.0 - 0.8) / 20.0, 1e-9);  // the moment the surfaces touch
    EXPECT_NEAR(e.min_distance, -0.8, 1e-9);
  }
  // D_obs from the surface: entered when the centres are 5.8 m apart, at (150 - 5.8) / 20 s.
  ASSERT_EQ(episodes(f.metrics, EpisodeKind::ObstacleViolation), 1);
  for (const auto& e : f.metrics.episodes) {
    if (e.kind != EpisodeKind::ObstacleViolation) continue;
    EXPECT_NEAR(e.start, (150.0 - 5.8) / 20.0, 1e-9);
  }
}

TEST(Continuous, AnOverlapAtTheStartIsACollision) {
  // The obstacle starts on the member and leaves sideways at 10 m/s: apart after the first step.
  const Flight f =
      flyBlind("obstacles: [{position: [0, 0], speed: 10, heading_deg: 90, radius: 0.5}]\n");
  EXPECT_GT(sampledCentreDistance(f), 0.8);  // the step ends never see it
  EXPECT_EQ(f.metrics.collisions, 1);
  ASSERT_EQ(episodes(f.metrics, EpisodeKind::CollisionObstacle), 1);
  EXPECT_EQ(f.metrics.episodes.front().start, 0.0);
  EXPECT_NEAR(f.metrics.min_obstacle_distance, -0.8, 1e-9);
  EXPECT_EQ(f.metrics.uavs[0].collisions, 1);
}

TEST(Continuous, TwoBodiesPassingMidStepMeetAtTheirAnalyticClosestApproach) {
  // 1.5 m to the side, closing at 20 m/s: abreast at t = 2.05 s, a quarter into a step; the
  // samples see them 1 m before (centres 1.80 m apart) and 3 m after.
  const Flight f =
      flyBlind("obstacles: [{position: [41, 1.5], speed: 10, heading_deg: 180, radius: 0.5}]\n");
  EXPECT_NEAR(sampledCentreDistance(f), std::hypot(1.0, 1.5), 1e-9);
  EXPECT_NEAR(f.metrics.min_obstacle_distance, 1.5 - 0.3 - 0.5, 1e-9);
  EXPECT_NEAR(f.metrics.uavs[0].min_obstacle_distance, 0.7, 1e-9);
  EXPECT_EQ(f.metrics.collisions, 0);
  for (const auto& e : f.metrics.episodes) EXPECT_NEAR(e.min_distance, 0.7, 1e-9);
}

/// Flies every avoiding member on a tight circle (curvature 0.1 rad/m) and records the arcs.
class Circler : public Blind {
 public:
  struct Flown {
    double t;
    Arc arc;
  };
  std::vector<Flown> flown;
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override {
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      if (view.modes[i] != Mode::Avoiding) continue;
      arcs[i].curvature = 0.1;
      flown.push_back({view.time, arcs[i]});
    }
  }
};

TEST(Continuous, OnCurvedArcsTheClosestApproachIsThatOfTheArcsToAMillimetre) {
  // Avoiding from the start (D_a 30 m), the member circles round (0, 10) at radius 10 toward
  // (10, 10), where the obstacle drifting at 1 m/s arrives about when it does: the least
  // distance, checked densely along the arcs flown, is what the chords give to 1 mm.
  const Scenario s = parseScenario(R"(
name: curved
time_step: 0.2
max_time: 4
swarm: {count: 1, center: [0, 0], heading_deg: 0, speed: 10, destination: [300, 0], uav_radius: 0.3}
obstacles: [{position: [11.5, 10], speed: 1, heading_deg: 180, radius: 0.5}]
sensing: {detection_range: 50, avoid_distance: 30}
safety: {d_obs: 5, d_v2v: 0.5}
)", "curved.yaml");
  Circler planner;
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  ASSERT_GT(planner.flown.size(), 5u);
  double dense = kInfinity;
  for (const auto& [t0, arc] : planner.flown) {
    for (int k = 0; k <= 2000; ++k) {
      const double u = k / 2000.0;
      const Vec2 obstacle = Vec2(11.5, 10) + Vec2(-1, 0) * (t0 + u * 0.2);
      dense = std::min(dense, (arcPoint(arc, u * arc.length) - obstacle).norm() - 0.8);
    }
  }
  EXPECT_NEAR(f.metrics.min_obstacle_distance, dense, 1e-3);
  EXPECT_LT(dense, 1.0);  // it did come close, within a step: the chords matter
}

TEST(Continuous, AMemberClippingABuildingCornerBetweenSamplesCollides) {
  // A box over x in [150.5, 151.5], y in [0.1, 5]: the member's path (y = 0, radius 0.3) cuts
  // 0.2 m into it, but the samples (x = 150 and 152) are 0.51 m from its corners.
  const Flight f = flyBlind(
      "static_obstacles: [{type: box, center: [151, 2.55], size: [1, 4.9, 10], yaw_deg: 0}]\n");
  double sampled = kInfinity;
  for (const auto& t : f.trajectory)
    sampled = std::min(sampled, std::hypot(std::max(std::abs(t.state.position.x() - 151.0) - 0.5, 0.0),
                                           0.1 - t.state.position.y()));
  EXPECT_GT(sampled, 0.5);
  EXPECT_EQ(f.metrics.collisions, 1);
  ASSERT_EQ(episodes(f.metrics, EpisodeKind::CollisionStatic), 1);
  const SafetyEpisode& e = f.metrics.episodes.front();
  EXPECT_EQ(e.other, 0);
  // From x = 150.5 - sqrt(0.3^2 - 0.1^2) on, at 10 m/s.
  EXPECT_NEAR(e.start, (150.5 - std::sqrt(0.08)) / 10.0, 1e-3);
  // The least surface distance, found to within 1 cm (never above it by more).
  EXPECT_NEAR(f.metrics.min_static_distance, 0.1 - 0.3, 0.01);
}

TEST(Continuous, TheBuildingSweepMissesNoContactAndBoundsTheLeastDistance) {
  const Scenario s = parseScenario(R"(
name: sweep
swarm: {count: 1, center: [0, 0], speed: 10, destination: [300, 0], uav_radius: 0.3}
static_obstacles: [{type: cylinder, center: [10, 3], radius: 2, height: 10}]
)", "sweep.yaml");
  const World world(s);
  // Straight along y = 0 from x = 0 to 20: the cylinder's surface is 1 m from the path's
  // nearest point (10, 0), 0.7 m from the body's.
  const auto far = world.sweptClearance({{0, 0}, 0.0, 0.0, 20.0}, 0.3, kInfinity);
  EXPECT_TRUE(far.contacts.empty());
  EXPECT_LE(far.surface, 0.7 + 1e-9);
  EXPECT_GE(far.surface, 0.7 - 0.01);
  // Along y = 1.5 the body (centre 1.5 m from the axis) touches the cylinder from
  // x = 10 - sqrt(2.3^2 - 1.5^2): a contact between the ends, its start found to 1 mm.
  const auto hit = world.sweptClearance({{0, 1.5}, 0.0, 0.0, 20.0}, 0.3, kInfinity);
  ASSERT_EQ(hit.contacts.size(), 1u);
  EXPECT_EQ(hit.contacts[0].building, 0);
  EXPECT_NEAR(hit.contacts[0].s, 10.0 - std::sqrt(2.3 * 2.3 - 1.5 * 1.5), 1e-3);
  EXPECT_LT(hit.surface, 0.0);
}

// ----- E2Coop keeps D_obs from the obstacle's surface ------------------------------------------

Flight flyE2Coop(const std::vector<std::string>& overrides) {
  static PlannerRegistry registry;
  static PluginLoader loader;
  loader.load("e2coop_planners", registry);
  const Scenario s = loadScenario(
      std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/obstacle_in_front.yaml", overrides);
  const auto config =
      loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  auto planner = instantiate(config, "E2Coop", registry);
  Simulator sim(s, *planner, 1);
  return sim.run("E2Coop", "e2coop/E2Coop");
}

TEST(Continuous, E2CoopKeepsDObsFromALargeObstaclesSurface) {
  // An obstacle of radius 8 m coming head-on at the five-member circle, D_obs 16 m: the
  // forbidden radius is 16 + 8 + 0.3 m from its centre. D_a (centre to centre) is raised to 60 m
  // so that holding D_obs is feasible (from D_a = 30 m, 5.7 m outside the forbidden radius, it is
  // not at 15 m/s closing: 10.5 m are kept at v_obs 5 m/s, 6.1 m at 10 m/s).
  for (const char* speed : {"0", "5", "10"}) {
    const Flight f = flyE2Coop({"obstacles[0].radius=8", std::string("obstacles[0].speed=") + speed,
                                "sensing.detection_range=80", "sensing.avoid_distance=60"});
    SCOPED_TRACE(std::string("obstacle speed ") + speed);
    EXPECT_TRUE(f.metrics.reached_goal);
    EXPECT_EQ(f.metrics.collisions, 0);
    EXPECT_GE(f.metrics.min_obstacle_distance, 16.0 - 0.25) << "surface to surface";
  }
}

}  // namespace
}  // namespace e2coop
