// 3-D scenarios (docs/scenario.md, "3-D"; issue 19, first part): the z components and altitude
// keys of the file, the altitude channel of the closed loop (the guidance's climb within the
// vehicle's limits), the 3-D bodies and their continuous checks, and 2-D flights left as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "e2coop/campaign.hpp"
#include "e2coop/energy.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/planners/e2coop_vertical.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "blind_planner.hpp"

namespace e2coop {
namespace {

std::string loadError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parseScenario(yaml, "t.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ----- The file --------------------------------------------------------------------------------

TEST(ThreeDScenario, ZComponentsMakeItThreeDAndFillTheAltitudes) {
  const Scenario s = parseScenario(R"(
swarm: {count: 3, center: [0, 0, 50], destination: [400, 0, 60]}
obstacles:
  - {position: [200, 0, 55], velocity: [-5, 0, 1]}
  - {position: [250, 10], speed: 0, heading_deg: 0, shape: cylinder, height: 30}
static_obstacles:
  - {type: box, center: [100, 30, 5], size: [10, 10, 20]}
)",
                                   "t.yaml");
  EXPECT_TRUE(s.threeD());
  EXPECT_EQ(s.swarm.altitude, 50.0);
  EXPECT_EQ(s.swarm.destination_altitude, 60.0);
  EXPECT_EQ(s.initialAltitudes(), std::vector<double>(3, 50.0));
  EXPECT_EQ(s.obstacles[0].altitude, 55.0);
  EXPECT_EQ(s.obstacles[0].climb_rate, 1.0);
  EXPECT_EQ(s.obstacles[0].speed, 5.0);
  // An obstacle without an altitude flies at the swarm's.
  EXPECT_EQ(s.obstacles[1].altitude, 50.0);
  EXPECT_EQ(s.obstacles[1].shape, ObstacleSpec::Shape::Cylinder);
  EXPECT_EQ(s.obstacles[1].height, 30.0);
  EXPECT_EQ(s.static_obstacles[0].altitude, 5.0);
  EXPECT_EQ(s.safety.d_obs_vertical, s.safety.d_obs);

  const Scenario members = parseScenario(
      "swarm: {formation: members, members: [[0, 0, 10], [5, 0, 20]]}\n", "t.yaml");
  EXPECT_TRUE(members.threeD());
  EXPECT_EQ(members.initialAltitudes(), (std::vector<double>{10.0, 20.0}));
  EXPECT_EQ(members.swarm.altitude, 15.0);
  EXPECT_EQ(members.swarm.destination_altitude, 15.0);
}

TEST(ThreeDScenario, ATwoDFileStaysTwoD) {
  const Scenario s = parseScenario(
      "obstacles: [{position: [200, 0], speed: 5, heading_deg: 180}]\n", "t.yaml");
  EXPECT_FALSE(s.threeD());
  EXPECT_EQ(s.initialAltitudes(), std::vector<double>(5, 0.0));
  EXPECT_EQ(s.obstacles[0].altitude, 0.0);
  // dimensions: 3 alone makes a 3-D scenario in the plane z = 0.
  EXPECT_TRUE(parseScenario("dimensions: 3\n", "t.yaml").threeD());
  EXPECT_TRUE(parseScenario("", "t.yaml", {"swarm.altitude=30"}).threeD());
}

TEST(ThreeDScenario, BadAltitudesNameTheFileAndTheKey) {
  EXPECT_EQ(loadError("dimensions: 2\nswarm: {altitude: 10}\n"),
            "t.yaml: swarm.altitude: only in a 3-D scenario: expected dimensions: 3 (it is 2)");
  EXPECT_EQ(
      loadError("dimensions: 2\nobstacles: [{position: [1, 2, 3], speed: 0, heading_deg: 0}]\n"),
      "t.yaml: obstacles[0].position: only in a 3-D scenario: expected dimensions: 3 (it is 2)");
  EXPECT_EQ(loadError("swarm: {center: [0, 0, 5], altitude: 5}\n"),
            "t.yaml: swarm.center: expected [x, y] with altitude given (the z once: as altitude "
            "or as [x, y, z]), got a list of 3");
  EXPECT_EQ(loadError("swarm: {altitude: 50}\naltitude: {ceiling: 40}\n"),
            "t.yaml: swarm.altitude: expected the swarm's altitude within the altitude band "
            "[0, 40] m, got 50");
  EXPECT_EQ(loadError("swarm: {altitude: 10, destination_altitude: -1}\n"),
            "t.yaml: swarm.destination_altitude: expected the destination's altitude at or above "
            "altitude.floor (0 m), got -1");
  EXPECT_EQ(loadError("altitude: {floor: 10, ceiling: 10}\nswarm: {altitude: 10}\n"),
            "t.yaml: altitude.ceiling: expected a ceiling above altitude.floor (10 m), got 10");
  EXPECT_EQ(
      loadError("obstacles: [{position: [1, 2], speed: 0, heading_deg: 0, shape: cylinder}]\n"),
      "t.yaml: obstacles[0].height: missing: a cylinder needs its height (m, > 0)");
  EXPECT_EQ(loadError("obstacles: [{position: [1, 2], speed: 0, heading_deg: 0, height: 3}]\n"),
            "t.yaml: obstacles[0].height: expected shape: cylinder for a height (shape is sphere)");
  EXPECT_EQ(loadError("obstacles: [{position: [1, 2], velocity: [1, 0, 2], climb_rate: 1}]\n"),
            "t.yaml: obstacles[0].velocity: expected [vx, vy] with climb_rate given (the "
            "vertical speed once), got a list of 3");
  EXPECT_EQ(loadError("swarm: {altitude: 10}\nsensing: {range_noise: 0.5}\n"),
            "t.yaml: sensing.range_noise: expected 0 in a 3-D scenario (its sensing is perfect "
            "and shared for now: the tracks are in the plane)");
  EXPECT_EQ(loadError("swarm: {formation: members, members: [[0, 0, 1], [5, 0]]}\n"),
            "t.yaml: swarm.members[1]: expected [x, y, z] (as member 0) (3 numbers), got a list "
            "of 2");
  EXPECT_EQ(loadError("", {"swarm.altitude=-3"}),
            "--set: swarm.altitude: expected the swarm's altitude at or above altitude.floor "
            "(0 m), got -3");
}

// ----- The closed loop -------------------------------------------------------------------------

/// Leaves every arc as the guidance planned it (nobody avoids here: sensing is made tiny).
using testing::Blind;

/// One UAV (radius 0.3 m) at 10 m/s from (0, 0, z) toward (300, 0, z), nobody avoiding; `rest`
/// adds obstacles, buildings or keys.
Flight flyBlind(double altitude, const std::string& rest, double y = 0.0,
                const std::vector<std::string>& overrides = {}) {
  const std::string at = std::to_string(altitude), side = std::to_string(y);
  const Scenario s = parseScenario(R"(
dimensions: 3
time_step: 0.2
max_time: 40
swarm: {count: 1, center: [0, )" + side + ", " + at + R"(], heading_deg: 0, speed: 10,
        destination: [300, )" + side + ", " + at + R"(], uav_radius: 0.3}
sensing: {detection_range: 0.1, avoid_distance: 0.05}
safety: {d_obs: 5, d_v2v: 0.5}
guidance: {separation_gain: 0}
)" + rest, "three_d.yaml", overrides);
  Blind planner;
  Simulator sim(s, planner, 1);
  return sim.run();
}

TEST(ThreeDFlight, AMemberOverAStandingSphereKeepsItsVerticalGap) {
  const std::string sphere = "obstacles: [{position: [150, 0, 0], speed: 0, heading_deg: 0}]\n";
  // 20 m above its centre: surfaces 20 - 0.3 - 0.5 m apart, met right above it (t = 15 s).
  const Flight high = flyBlind(20, sphere);
  EXPECT_NEAR(high.metrics.min_obstacle_distance, 19.2, 1e-9);
  EXPECT_EQ(high.metrics.collisions, 0);
  EXPECT_EQ(high.metrics.obstacle_violations, 0);
  // 0.6 m above it: the bodies (0.8 m of radii) touch on the way over.
  const Flight low = flyBlind(0.6, sphere);
  EXPECT_NEAR(low.metrics.min_obstacle_distance, -0.2, 1e-9);
  EXPECT_GT(low.metrics.collisions, 0);
}

TEST(ThreeDFlight, TheSafeguardCountsVerticalOffsetsByItsShape) {
  const std::string sphere = "obstacles: [{position: [150, 0, 0], speed: 0, heading_deg: 0}]\n";
  // 10 m above it, d_obs 16: a flat safeguard (8 m tall) is not entered, a tall one (20 m) is.
  const Flight flat = flyBlind(10, sphere, 0.0, {"safety.d_obs=16", "safety.d_obs_vertical=8"});
  EXPECT_EQ(flat.metrics.obstacle_violations, 0);
  const Flight tall = flyBlind(10, sphere, 0.0, {"safety.d_obs=16", "safety.d_obs_vertical=20"});
  EXPECT_GT(tall.metrics.obstacle_violations, 0);
  // The distance is the true one either way.
  EXPECT_NEAR(flat.metrics.min_obstacle_distance, 9.2, 1e-9);
  EXPECT_NEAR(tall.metrics.min_obstacle_distance, 9.2, 1e-9);
}

TEST(ThreeDFlight, CylinderObstaclesAreMeasuredFromTheirSurface) {
  // Radius 2 m, 30 m tall about z = 0: its top at 15 m.
  const std::string column =
      "obstacles: [{position: [150, 0, 0], speed: 0, heading_deg: 0, radius: 2, shape: cylinder, "
      "height: 30}]\n";
  const Flight over = flyBlind(20, column);
  EXPECT_NEAR(over.metrics.min_obstacle_distance, 20 - 15 - 0.3, 1e-6);
  EXPECT_EQ(over.metrics.collisions, 0);
  // Beside it at its mid height, 5 m from its axis.
  const Flight beside = flyBlind(0, column, 5.0);
  EXPECT_NEAR(beside.metrics.min_obstacle_distance, 5 - 2 - 0.3, 1e-6);
  // Through its top: a collision, found between the samples.
  const Flight through = flyBlind(14, column);
  EXPECT_GT(through.metrics.collisions, 0);
  // A sphere of the same radius at 14 m would have been cleared: the cylinder is tall.
  const Flight sphere = flyBlind(
      14, "obstacles: [{position: [150, 0, 0], speed: 0, heading_deg: 0, radius: 2}]\n");
  EXPECT_EQ(sphere.metrics.collisions, 0);
}

TEST(ThreeDFlight, BuildingsStandOnTheGround) {
  // A 20 m tall box on the ground across the path.
  const std::string box =
      "static_obstacles: [{type: box, center: [150, 0], size: [10, 40, 20]}]\n";
  const Flight over = flyBlind(30, box);
  EXPECT_EQ(over.metrics.collisions, 0);
  EXPECT_NEAR(over.metrics.min_static_distance, 30 - 20 - 0.3, 0.011);
  const Flight into = flyBlind(10, box);
  EXPECT_GT(into.metrics.collisions, 0);
  // Lifted on a base 25 m up, it spans 25-45 m: the flight at 10 m passes under it.
  const Flight under = flyBlind(
      10, "static_obstacles: [{type: box, center: [150, 0, 25], size: [10, 40, 20]}]\n");
  EXPECT_EQ(under.metrics.collisions, 0);
  EXPECT_NEAR(under.metrics.min_static_distance, 25 - 10 - 0.3, 0.011);
}

TEST(ThreeDFlight, TheGuidanceClimbsToTheDestinationWithinTheVehiclesLimits) {
  const Scenario s = parseScenario(R"(
swarm: {count: 5, center: [0, 0, 50], destination: [400, 0, 90], speed: 10}
)",
                                   "t.yaml");
  Blind planner;
  Simulator sim(s, planner, 1);
  const Flight f = sim.run();
  ASSERT_TRUE(f.metrics.reached_goal);
  const VehicleParams& v = vehiclePreset(s.swarm.vehicle);
  std::vector<double> rate(5, 0.0);
  double highest = 0.0;
  for (const TrajectorySample& t : f.trajectory) {
    EXPECT_LE(t.state.climb_rate, v.max_climb_rate + 1e-12);
    EXPECT_GE(t.state.climb_rate, -v.max_descent_rate - 1e-12);
    EXPECT_LE(std::abs(t.state.climb_rate - rate[std::size_t(t.uav)]),
              v.max_vertical_accel * s.time_step + 1e-12);
    rate[std::size_t(t.uav)] = t.state.climb_rate;
    highest = std::max(highest, t.state.climb_rate);
  }
  EXPECT_NEAR(highest, v.max_climb_rate, 1e-12);  // the 40 m climb is flown at the limit
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(sim.members()[i].altitude, 90.0, 0.5);
}

TEST(ThreeDFlight, TheBandKeepsTheMembersBelowTheCeiling) {
  // A stiff altitude gain climbs at the limit until the vertical acceleration can no longer stop
  // the climb at 70 m: with room above it overshoots, under a ceiling at 70 m it stops there.
  auto highest = [](const std::string& ceiling) {
    const Scenario s = parseScenario(
        "swarm: {count: 3, center: [0, 0, 50], destination: [400, 0, 70]}\n"
        "guidance: {altitude_gain: 5}\naltitude: {ceiling: " + ceiling + "}\n",
        "t.yaml");
    Blind planner;
    Simulator sim(s, planner, 1);
    double top = 0.0;
    for (const TrajectorySample& t : sim.run().trajectory) top = std::max(top, t.state.altitude);
    return top;
  };
  EXPECT_GT(highest("100"), 71.0);
  EXPECT_EQ(highest("70"), 70.0);
}

TEST(ThreeDFlight, ClimbingCostsWhatTheModelSays) {
  // The same swarm flown level and climbing 40 m: the difference is the power model's for the
  // climb rates flown (each step's power at its climb rate less the level power, over the step).
  auto fly = [](const std::string& destination) {
    const Scenario s = parseScenario("swarm: {count: 1, center: [0, 0, 50], destination: " +
                                         destination + "}\n",
                                     "t.yaml");
    Blind planner;
    Simulator sim(s, planner, 1);
    return sim.run();
  };
  const Flight level = fly("[400, 0, 50]"), climb = fly("[400, 0, 90]");
  const EnergyModel model(vehiclePreset("quad_industrial"));
  double predicted = 0.0;
  for (std::size_t k = 1; k < climb.trajectory.size(); ++k) {
    const UavState& u = climb.trajectory[k].state;
    predicted += (model.power(u.speed, 0.0, u.climb_rate) - model.power(u.speed, 0.0)) * 0.2;
  }
  const double extra = climb.metrics.flight_energy - level.metrics.flight_energy;
  EXPECT_NEAR(extra, predicted, 1e-6 * predicted);
  // About the potential energy over eta: the induced power changes little at 10 m/s.
  const VehicleParams& v = model.vehicle();
  const double potential = v.mass * EnergyModel::kGravity * 40.0 / v.efficiency;
  EXPECT_GT(extra, 0.9 * potential);
  EXPECT_LT(extra, 1.1 * potential);
}

/// A scenario of benchmarks/scenarios (the paper's front one by default) flown by `name` of
/// benchmarks/planners.yaml with `overrides`, its parameters `params` set.
Flight flyPlanner(const std::string& name, const std::vector<std::string>& overrides,
                  const std::vector<std::pair<std::string, double>>& params = {},
                  const std::string& file = "obstacle_in_front.yaml") {
  static PlannerRegistry registry;
  static PluginLoader loader;
  loader.load("e2coop_planners", registry);
  const Scenario s = loadScenario(
      std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/" + file, overrides);
  const auto config =
      loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  auto planner = instantiate(config, name, registry);
  for (const auto& [key, value] : params) planner->setParam(key, value);
  Simulator sim(s, *planner, 1);
  return sim.run(name, "");
}

Flight flyE2Coop(const std::vector<std::string>& overrides,
                 const std::vector<std::pair<std::string, double>>& params = {}) {
  return flyPlanner("E2Coop", overrides, params);
}

// A 3-D scenario in the plane z = 0 flies the 2-D flight to the bit (the 3-D checks and the
// energy at climb rate 0 reduce to the plane's), with E2Coop avoiding a head-on obstacle.
TEST(ThreeDFlight, AThreeDScenarioInThePlaneFliesTheTwoDFlight) {
  const auto fly = flyE2Coop;
  // (vertical_avoidance 0, the default: the named parameter that keeps E2Coop in the plane)
  const Flight plane = fly({}, {}), three = fly({"dimensions=3"}, {{"vertical_avoidance", 0}});
  ASSERT_EQ(plane.trajectory.size(), three.trajectory.size());
  for (std::size_t k = 0; k < plane.trajectory.size(); ++k) {
    const UavState &a = plane.trajectory[k].state, &b = three.trajectory[k].state;
    ASSERT_EQ(a.position, b.position) << k;
    ASSERT_EQ(a.heading, b.heading) << k;
    ASSERT_EQ(a.speed, b.speed) << k;
    ASSERT_EQ(b.altitude, 0.0) << k;
  }
  EXPECT_EQ(plane.metrics.flight_energy, three.metrics.flight_energy);
  EXPECT_EQ(plane.metrics.turning_energy, three.metrics.turning_energy);
  EXPECT_EQ(plane.metrics.min_obstacle_distance, three.metrics.min_obstacle_distance);
  EXPECT_EQ(plane.metrics.min_uav_distance, three.metrics.min_uav_distance);
  EXPECT_EQ(plane.metrics.avoidance_energy, three.metrics.avoidance_energy);
  EXPECT_GT(plane.metrics.avoidance_energy, 0.0);
}

// At its own altitude a 3-D swarm meets a 3-D obstacle as the 2-D one does; 60 m above it the
// obstacle is never within R_d (50 m), never in the swarm's view, and nobody avoids. (Within
// R_d it would be: the planners plan in the plane for now and may steer round it.)
TEST(ThreeDFlight, AnObstacleFarAboveIsNotAvoided) {
  const auto fly = flyE2Coop;
  const Flight same = fly({"swarm.altitude=50"}, {}),
               above = fly({"swarm.altitude=50", "obstacles[0].altitude=110"}, {});
  int avoiding = 0;
  for (const UavMetrics& u : above.metrics.uavs) avoiding += u.avoiding_steps;
  EXPECT_EQ(avoiding, 0);
  EXPECT_EQ(above.metrics.collisions, 0);
  EXPECT_NEAR(above.metrics.min_obstacle_distance, 60 - 0.8, 1e-6);
  int avoided = 0;
  for (const UavMetrics& u : same.metrics.uavs) avoided += u.avoiding_steps;
  EXPECT_GT(avoided, 0);
  EXPECT_EQ(same.metrics.collisions, 0);
}

// ----- E2Coop's vertical choice ----------------------------------------------------------------

VerticalLimits industrialLimits() {
  const VehicleParams& v = vehiclePreset("quad_industrial");
  VerticalLimits l;
  l.time_step = 0.2;
  l.d_obs = 16;
  l.d_obs_vertical = 8;
  l.uav_radius = 0.3;
  l.floor = 5;
  l.ceiling = 120;
  l.margin = 1.0;
  l.max_climb_rate = v.max_climb_rate;
  l.max_descent_rate = v.max_descent_rate;
  l.max_vertical_accel = v.max_vertical_accel;
  return l;
}

TEST(VerticalChoice, ReachTimeFollowsTheLimits) {
  VerticalLimits l;
  l.time_step = 0.2;
  l.max_climb_rate = 5;
  l.max_descent_rate = 3;
  l.max_vertical_accel = 2;
  // 0.4 m/s more each step up to 5 m/s: 6.24 m after 12 steps, then 1 m a step: 10 m at step 16.
  EXPECT_NEAR(verticalReachTime(10.0, 0.0, l), 3.2, 1e-9);
  // Down at up to 3 m/s, the same steps counted here.
  double z = 0.0, w = 0.0, t = 0.0;
  while (z < 10.0) {
    w = std::min(3.0, w + 0.4);
    z += w * 0.2;
    t += 0.2;
  }
  EXPECT_NEAR(verticalReachTime(-10.0, 0.0, l), t, 1e-9);
  // Already climbing at 5 m/s, descending starts by braking.
  EXPECT_GT(verticalReachTime(-10.0, 5.0, l), verticalReachTime(-10.0, 0.0, l) + 2.0);
  EXPECT_EQ(verticalReachTime(0.0, 1.0, l), 0.0);
}

TEST(VerticalChoice, OverOrUnderWhenThereIsTimeRoundWhenNot) {
  const EnergyModel model(vehiclePreset("quad_industrial"));
  const VerticalLimits l = industrialLimits();
  UavState m;
  m.position = Vec2(0, 0);
  m.heading = 0;
  m.speed = 10;
  m.altitude = 50;
  ObstacleState o;
  o.velocity = Vec2(-5, 0);
  o.radius = 0.5;
  o.altitude = 50;
  // 90 m ahead, closing at 15 m/s: the window opens after (90 - 16.8) / 15 = 4.9 s, time enough
  // to gain 9.8 m (3.4 s at the limits).
  o.position = Vec2(90, 0);
  const VerticalChoice far = chooseVertical(m, {o}, l, model);
  ASSERT_TRUE(far.conflict);
  EXPECT_NEAR(far.deadline, (90 - 16.8) / 15, 1e-9);
  EXPECT_TRUE(far.vertical);
  EXPECT_NEAR(std::abs(far.target - 50), 8 + 0.8 + 1.0, 1e-9);
  EXPECT_LT(far.vertical_energy, far.round_energy);
  EXPECT_GT(far.round_energy, 0.0);
  // 35 m ahead: 1.2 s, too soon to climb or descend that far: round.
  o.position = Vec2(35, 0);
  const VerticalChoice near = chooseVertical(m, {o}, l, model);
  EXPECT_TRUE(near.conflict);
  EXPECT_FALSE(near.vertical);
  // A band too narrow for either: round.
  VerticalLimits narrow = l;
  narrow.floor = 45;
  narrow.ceiling = 55;
  o.position = Vec2(90, 0);
  EXPECT_FALSE(chooseVertical(m, {o}, narrow, model).vertical);
  // Passing 30 m to the side: no conflict.
  o.position = Vec2(90, 30);
  EXPECT_FALSE(chooseVertical(m, {o}, l, model).conflict);
  // 12 m above already: nothing to climb, the vertical option costs nothing.
  o.position = Vec2(90, 0);
  o.altitude = 62;
  const VerticalChoice clear = chooseVertical(m, {o}, l, model);
  EXPECT_TRUE(clear.vertical);
  EXPECT_EQ(clear.target, 50.0);
  EXPECT_EQ(clear.vertical_energy, 0.0);
}

TEST(VerticalChoice, GoingRoundCostsMoreTheWiderAndTheSooner) {
  const EnergyModel model(vehiclePreset("quad_industrial"));
  EXPECT_EQ(roundEnergy(0.0, 10, 3, 0.2, model), 0.0);
  EXPECT_LT(roundEnergy(5.0, 10, 3, 0.2, model), roundEnergy(10.0, 10, 3, 0.2, model));
  EXPECT_LT(roundEnergy(10.0, 10, 4, 0.2, model), roundEnergy(10.0, 10, 2, 0.2, model));
  EXPECT_EQ(roundEnergy(60.0, 10, 1, 0.2, model), std::numeric_limits<double>::infinity());
}

// The head-on encounter 5 m above the swarm's plane, avoided from 60 m: E2Coop passes under (or
// over) it, keeping the safeguard, for a fraction of the energy of going round (vertical_avoidance
// 0 keeps it in the plane).
TEST(VerticalChoice, E2CoopPassesAHeadOnObstacleVertically) {
  const std::vector<std::string> encounter = {"obstacles[0].altitude=55",
                                              "sensing.detection_range=80",
                                              "sensing.avoid_distance=60"};
  const Flight vertical =
      flyPlanner("E2Coop", encounter, {{"vertical_avoidance", 1}}, "obstacle_in_front_3d.yaml");
  const Flight planar =
      flyPlanner("E2Coop", encounter, {{"vertical_avoidance", 0}}, "obstacle_in_front_3d.yaml");
  for (const Flight* f : {&vertical, &planar}) {
    EXPECT_TRUE(f->metrics.reached_goal);
    EXPECT_EQ(f->metrics.collisions, 0);
    EXPECT_EQ(f->metrics.obstacle_violations, 0);
    EXPECT_EQ(f->metrics.uav_violations, 0);
  }
  double lowest = 1e9, highest = -1e9, widest = 0.0, widest_planar = 0.0;
  for (const auto& t : vertical.trajectory) {
    lowest = std::min(lowest, t.state.altitude);
    highest = std::max(highest, t.state.altitude);
    widest = std::max(widest, std::abs(t.state.position.y()));
  }
  for (const auto& t : planar.trajectory)
    widest_planar = std::max(widest_planar, std::abs(t.state.position.y()));
  EXPECT_TRUE(lowest < 46.0 || highest > 64.0) << lowest << " " << highest;
  EXPECT_LT(widest, widest_planar);
  EXPECT_LT(vertical.metrics.avoidance_energy, 0.5 * planar.metrics.avoidance_energy);
}

// ----- The 3-D campaign --------------------------------------------------------------------------

TEST(ThreeDCampaign, ACaseIsTheTwoDCaseWithAltitudes) {
  for (std::uint64_t seed : {1u, 7u, 135u, 70501u}) {
    SCOPED_TRACE(seed);
    const Scenario flat = randomScenario(seed, false), high = randomScenario(seed, false, true);
    EXPECT_FALSE(flat.threeD());
    ASSERT_TRUE(high.threeD());
    EXPECT_EQ(flat.initialPositions(), high.initialPositions());
    EXPECT_EQ(flat.swarm.destination, high.swarm.destination);
    ASSERT_EQ(flat.obstacles.size(), high.obstacles.size());
    for (std::size_t j = 0; j < flat.obstacles.size(); ++j) {
      EXPECT_EQ(flat.obstacles[j].position, high.obstacles[j].position);
      EXPECT_EQ(flat.obstacles[j].velocity(), high.obstacles[j].velocity());
      EXPECT_LE(std::abs(high.obstacles[j].altitude - high.swarm.altitude), 15.0 + 1e-3);
      // Never into the ground within the flight's time (to the file's four decimals).
      EXPECT_GE(high.obstacles[j].altitude + high.obstacles[j].climb_rate * high.max_time,
                5.0 - 0.01);
    }
    EXPECT_GE(high.swarm.altitude, 40.0);
    EXPECT_LE(high.swarm.altitude, 80.0);
    EXPECT_LE(high.safety.d_obs_vertical, high.safety.d_obs + 1e-9);
  }
  EXPECT_EQ(randomScenarioYaml(5, false), randomScenarioYaml(5, false, false));
  EXPECT_NE(randomScenarioYaml(5, false, true).find("dimensions: 3"), std::string::npos);
}

// 3-D campaign case 135: a member passing one obstacle vertically flew its guidance arc into
// another the swarm perceived but did not yet avoid (9 steps inside D_obs where it was holdable)
// until the vertical choice and its check took every perceived obstacle.
TEST(ThreeDCampaign, TheVerticalChoiceChecksEveryPerceivedObstacle) {
  static PlannerRegistry registry;
  static PluginLoader loader;
  loader.load("e2coop_planners", registry);
  const auto config =
      loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  const Scenario s = randomScenario(135, false, true);
  auto planner = instantiate(config, "E2Coop", registry);
  planner->setParam("vertical_avoidance", 1);
  Simulator sim(s, *planner, 135);
  const Flight f = sim.run("E2Coop", "e2coop/E2Coop");
  EXPECT_EQ(f.metrics.collisions, 0);
  EXPECT_EQ(f.metrics.feasible_obstacle_violations, 0);
  EXPECT_EQ(f.metrics.obstacle_violations, 0);
  EXPECT_TRUE(f.metrics.reached_goal);
}

}  // namespace
}  // namespace e2coop
