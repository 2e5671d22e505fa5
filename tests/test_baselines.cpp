// The two baselines of the E2Coop paper (BASELINES.md), FFPSO and PPSO, as pure cores flown in the
// closed loop through CorePlanner: they reach the destination without collision in the paper's
// scenarios, their distinguishing terms act in the documented direction, flights are reproducible,
// and their parameters are declared once with defaults inside their ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "e2coop/arc.hpp"
#include "e2coop/local_planner.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/planners/ffpso.hpp"
#include "e2coop/planners/ppso.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace {

using next_position::Body;

std::string scenarioPath(const std::string& name) {
  return std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/" + name + ".yaml";
}

using Params = std::vector<std::pair<std::string, double>>;

/// One flight of `scenario` with the scenario `overrides` and the planner parameters `params`.
template <class Core>
Flight flight(const std::string& scenario, const std::vector<std::string>& overrides,
              const Params& params = {}, std::uint64_t seed = 1) {
  const Scenario s = loadScenario(scenarioPath(scenario), overrides);
  CorePlanner<Core> planner;
  for (const auto& [name, value] : params) planner.setParam(name, value);
  Simulator sim(s, planner, seed);
  return sim.run();
}

template <class Core>
FlightMetrics fly(const std::string& scenario, int obstacle_speed, std::uint64_t seed = 1,
                  const Params& params = {}) {
  return flight<Core>(scenario, {"obstacles[0].speed=" + std::to_string(obstacle_speed)}, params,
                      seed)
      .metrics;
}

/// The closest approach of any member to obstacle 0 over the flight's samples, measured here from
/// the trajectory (not from the framework's metrics): centre to centre, minus `minus` (the body
/// radii, for the distance between the surfaces).
double closestApproach(const Flight& f, double minus = 0.0) {
  std::map<double, Vec2> obstacle;
  for (const ObstacleSample& o : f.obstacles)
    if (o.obstacle == 0) obstacle[o.t] = o.position;
  double closest = std::numeric_limits<double>::infinity();
  for (const TrajectorySample& m : f.trajectory) {
    const auto o = obstacle.find(m.t);
    if (o != obstacle.end()) closest = std::min(closest, (m.state.position - o->second).norm());
  }
  return closest - minus;
}

/// The parameters of configuration `name` in benchmarks/planners.yaml, checked to be of `type`.
Params configured(const std::string& name, const std::string& type) {
  const PlannerConfig config =
      loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  const PlannerConfigEntry& entry = config.find(name);
  EXPECT_EQ(entry.type, type) << name;
  return entry.params;
}

// ----- closed loop -----------------------------------------------------------------------------

using Case = std::tuple<std::string, int>;

class FFPSOScenario : public ::testing::TestWithParam<Case> {};
class PPSOScenario : public ::testing::TestWithParam<Case> {};

TEST_P(FFPSOScenario, ReachesTheDestinationWithoutCollision) {
  const auto& [name, speed] = GetParam();
  const FlightMetrics m = fly<FFPSO>(name, speed);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_EQ(m.collisions, 0) << "closest approach " << m.min_obstacle_distance << " m, members "
                             << m.min_uav_distance << " m";
  EXPECT_EQ(m.rejected_arcs, 0);
}

TEST_P(PPSOScenario, ReachesTheDestinationWithoutCollision) {
  const auto& [name, speed] = GetParam();
  const FlightMetrics m = fly<PPSO>(name, speed);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_EQ(m.collisions, 0) << "closest approach " << m.min_obstacle_distance << " m, members "
                             << m.min_uav_distance << " m";
  EXPECT_EQ(m.rejected_arcs, 0);
}

const auto kCases = ::testing::Combine(::testing::Values("obstacle_in_front", "obstacle_on_side"),
                                       ::testing::Values(0, 5, 10));
INSTANTIATE_TEST_SUITE_P(FrontAndSide, FFPSOScenario, kCases);
INSTANTIATE_TEST_SUITE_P(FrontAndSide, PPSOScenario, kCases);

// ----- the safety requirement (fair configurations) and the paper's calibration ---------------

// A standing obstacle of radius 20 m on the swarm's path, D_obs = 26 m from its surface (46.3 m
// between centres with uav_radius 0.3). Avoidance starts at D_a = 80 m and R_d = 100 m (centre to
// centre): the default D_a = 30 m would start it inside the required distance.
const std::vector<std::string> kLargeBody = {"obstacles[0].speed=0", "obstacles[0].radius=20",
                                             "safety.d_obs=26", "sensing.avoid_distance=80",
                                             "sensing.detection_range=100"};

template <class Core>
void expectKeepsDObsFromTheSurfaceOfALargeBody() {
  const Scenario s = loadScenario(scenarioPath("obstacle_in_front"), kLargeBody);
  const double step = s.swarm.speed * s.time_step;
  const double bodies = 20.0 + s.swarm.uav_radius;
  const Flight f = flight<Core>("obstacle_in_front", kLargeBody);
  const double surface = closestApproach(f, bodies);
  EXPECT_TRUE(f.metrics.reached_goal);
  EXPECT_EQ(f.metrics.collisions, 0);
  EXPECT_GT(surface, 0.0);
  EXPECT_GE(surface, 26.0 - step) << "closest approach to the surface " << surface << " m";
  // And not by flying wide: within a few steps of the requirement.
  EXPECT_LE(surface, 26.0 + 3.0 * step) << "closest approach to the surface " << surface << " m";
}

TEST(FFPSO, KeepsDObsFromTheSurfaceOfARadius20Obstacle) {
  expectKeepsDObsFromTheSurfaceOfALargeBody<FFPSO>();
}
TEST(PPSO, KeepsDObsFromTheSurfaceOfARadius20Obstacle) {
  expectKeepsDObsFromTheSurfaceOfALargeBody<PPSO>();
}

// With the scenario's own sensing the body is seen late: D_a = 30 m is measured from its surface,
// but it is detected only within R_d = 50 m of its centre, 29.7 m from its surface. No member
// flies into the standing body. (With D_a measured between centres, 9.7 m from this body's
// surface, D_obs could not be held; now both fair baselines keep about 16.5 m, which this test
// does not assert. Against the same body coming head-on at 5 m/s a late start leaves little room
// at a closing speed of 15 m/s.)
template <class Core>
void expectNeverFliesIntoALargeBody() {
  const Flight f =
      flight<Core>("obstacle_in_front", {"obstacles[0].speed=0", "obstacles[0].radius=20"});
  EXPECT_EQ(f.metrics.collisions, 0);
  EXPECT_GT(closestApproach(f, 20.3), 0.0);
  EXPECT_TRUE(f.metrics.reached_goal);
}

TEST(FFPSO, NeverFliesIntoARadius20ObstacleSeenLate) {
  expectNeverFliesIntoALargeBody<FFPSO>();
}
TEST(PPSO, NeverFliesIntoARadius20ObstacleSeenLate) {
  expectNeverFliesIntoALargeBody<PPSO>();
}

// The fair configuration's flight depends on the obstacle's radius (its energy) and on D_obs (its
// clearance); the paper configuration's planning on neither (it is calibrated from the obstacle's
// centre). The framework's avoidance trigger D_a is measured from the obstacle's surface, though
// (D_a + obstacle radius + uav radius from the centre), so a larger body starts every planner's
// avoidance earlier, the paper's too: the honest assertion for the paper flight is that the radius
// reaches it only through that trigger. Its flight round a 20 m body is the flight round a 0.5 m
// body whose D_a is 19.5 m larger (the same trigger distance from the centre), and it differs from
// the 0.5 m body's flight at the same D_a. D_obs reaches it nowhere: the flight at D_obs 26 is the
// flight at 16.
template <class Core>
void expectTheSafetyRequirementDecidesTheFlight(const std::string& paper, const std::string& type) {
  auto fly = [](const Params& params, double radius, double d_obs, double avoid_distance = 30) {
    return flight<Core>("obstacle_in_front",
                        {"obstacles[0].speed=0", "obstacles[0].radius=" + std::to_string(radius),
                         "safety.d_obs=" + std::to_string(d_obs),
                         "sensing.avoid_distance=" + std::to_string(avoid_distance)},
                        params);
  };
  const Flight small = fly({}, 0.5, 16), large = fly({}, 20, 16), wide = fly({}, 0.5, 26);
  const double e = small.metrics.turning_energy;
  EXPECT_GT(std::abs(large.metrics.turning_energy - e), 0.05 * e)
      << e << " J at radius 0.5 m, " << large.metrics.turning_energy << " J at 20 m";
  EXPECT_GT(closestApproach(wide), closestApproach(small) + 5.0)
      << closestApproach(small) << " m at D_obs 16, " << closestApproach(wide) << " m at 26";
  // The same flight (the metrics' violation threshold and body sizes aside).
  auto expectSameFlight = [](const Flight& f, const Flight& reference, const char* what) {
    EXPECT_EQ(f.metrics.turning_energy, reference.metrics.turning_energy) << what;
    EXPECT_EQ(f.metrics.path_length, reference.metrics.path_length) << what;
    EXPECT_EQ(closestApproach(f), closestApproach(reference)) << what;
  };
  const Params p = configured(paper, type);
  const Flight reference = fly(p, 0.5, 16);
  expectSameFlight(fly(p, 0.5, 26), reference, "D_obs 26 against 16");
  const Flight big = fly(p, 20, 16);
  expectSameFlight(big, fly(p, 0.5, 16, 30 + 19.5), "radius 20 against 0.5 with D_a + 19.5 m");
  EXPECT_NE(big.metrics.turning_energy, reference.metrics.turning_energy)
      << "the 20 m body no longer starts the avoidance earlier (D_a from its surface)";
}

TEST(FFPSO, TheFairFlightDependsOnDObsAndTheRadiusThePaperFlightOnNeither) {
  expectTheSafetyRequirementDecidesTheFlight<FFPSO>("FFPSO-paper", "baselines/FFPSO");
}
TEST(PPSO, TheFairFlightDependsOnDObsAndTheRadiusThePaperFlightOnNeither) {
  expectTheSafetyRequirementDecidesTheFlight<PPSO>("PPSO-paper", "baselines/PPSO");
}

// The paper configurations keep the calibrated clearances (docs/baselines.md, "Calibration",
// tolerance 3 m at v_obs <= 4 m/s, centre to centre): FFPSO about 26 m, PPSO about 16 m.
template <class Core>
void expectCalibratedClearance(const std::string& paper, const std::string& type, double target,
                               const std::vector<int>& speeds) {
  const Params p = configured(paper, type);
  double sum = 0.0;
  for (int speed : speeds) {
    const Flight f =
        flight<Core>("obstacle_in_front", {"obstacles[0].speed=" + std::to_string(speed)}, p);
    const double d = closestApproach(f);
    EXPECT_NEAR(d, target, 3.0) << paper << " at v_obs " << speed;
    EXPECT_EQ(f.metrics.collisions, 0);
    sum += d;
  }
  EXPECT_NEAR(sum / double(speeds.size()), target, 1.5) << paper;
}

// FFPSO: 26.3 / 25.1 m at v_obs 0 / 2 (it falls to 22.7 m at 4 m/s, docs/baselines.md).
TEST(FFPSO, ThePaperConfigurationKeepsAbout26m) {
  expectCalibratedClearance<FFPSO>("FFPSO-paper", "baselines/FFPSO", 26.0, {0, 2});
}
TEST(PPSO, ThePaperConfigurationKeepsAbout16m) {
  expectCalibratedClearance<PPSO>("PPSO-paper", "baselines/PPSO", 16.0, {0, 2, 4});
}

// The candidates are ranked by the requirement first: inside D_j is infeasible, a body contact
// worse than any D_obs shortfall.
TEST(SafetyRequirement, MeasuresDObsFromTheSurfaceAndRanksContactsLast) {
  PlanningContext c;
  c.d_obs = 10.0;
  c.uav_radius = 0.5;
  const std::vector<Body> bodies = {{{0, 0}, 4.0}};
  EXPECT_DOUBLE_EQ(next_position::requiredDistance(c, 4.0), 14.5);
  const next_position::SafetyRequirement fair(c, bodies, true), paper(c, bodies, false);
  EXPECT_EQ(fair.violation({15, 0}), 0.0);
  EXPECT_NEAR(fair.violation({12, 0}), 2.5, 1e-12);
  EXPECT_GT(fair.violation({4, 0}), fair.violation({5, 0}) + 1e2);  // inside the body
  EXPECT_EQ(fair.rank({15, 0}, 7.0), 7.0);
  EXPECT_GT(fair.rank({12, 0}, 7.0), 1e9);
  EXPECT_LT(fair.rank({13, 0}, 1e6), fair.rank({14, 0}, -1.0) + 1e12);
  EXPECT_GT(fair.rank({13, 0}, 0.0), fair.rank({14, 0}, 0.0));
  EXPECT_EQ(paper.rank({12, 0}, 7.0), 7.0);
  // The fair field is the calibrated one moved out to D_j.
  EXPECT_DOUBLE_EQ(next_position::fieldShift(c, bodies[0], true, 16.0), -1.5);
  EXPECT_EQ(next_position::fieldShift(c, bodies[0], false, 16.0), 0.0);
}

// ----- the distinguishing terms ------------------------------------------------------------------

TEST(FFPSO, WithoutTheObstacleForceFieldTheSwarmPassesCloserToTheObstacle) {
  // Head-on, standing obstacle, paper configuration: the force field is all that turns the front
  // member away.
  const std::vector<std::string> standing = {"obstacles[0].speed=0"};
  const double with =
      closestApproach(flight<FFPSO>("obstacle_in_front", standing, {{"fair_safety", 0}}));
  const double without = closestApproach(
      flight<FFPSO>("obstacle_in_front", standing, {{"fair_safety", 0}, {"obstacle_gain", 0.0}}));
  EXPECT_LT(without, with - 5.0) << "with " << with << " m, without " << without;
  // The fair configuration keeps D_obs (16 m from the surface) without it too, by its constraint
  // alone, within one step (2 m).
  const Flight fair = flight<FFPSO>("obstacle_in_front", standing, {{"obstacle_gain", 0.0}});
  EXPECT_GE(closestApproach(fair, 0.8), 16.0 - 2.0);
}

TEST(FFPSO, TheForceFieldPushesParticlesAwayFromSourcesWithinRange) {
  FFPSO core;
  FFPSOParams p = FFPSO::parameters().defaults();
  p.fair_safety = 0;  // the law from the source's centre
  p.obstacle_gain = 10.0;
  p.obstacle_range = 20.0;
  p.member_gain = 1.0;
  p.member_range = 4.0;
  core.configure(p);
  const std::vector<Body> at_origin = {{{0, 0}, 0.0}};
  const Vec2 f = core.force({10, 0}, at_origin, {});
  EXPECT_NEAR(f.x(), 10.0 * (1.0 / 10 - 1.0 / 20), 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  EXPECT_EQ(core.force({25, 0}, at_origin, {}), Vec2(0, 0));  // beyond R_o
  const Vec2 g = core.force({0, 2}, {}, {{0, 0}});
  EXPECT_NEAR(g.y(), 1.0 * (1.0 / 2 - 1.0 / 4), 1e-12);
  // The distance floor keeps the field finite on the source itself.
  EXPECT_TRUE(core.force({0, 0}, at_origin, {}).allFinite());
}

// The smoothing field's effect is asserted where it acts, on one step. In the closed loop of the
// paper's scenarios it does not lower total_turning (measured: the well-converged PSO on a smooth
// field leaves no zigzag to remove; smoothing only spreads and delays the avoidance turn), so no
// closed-loop smoothness claim is tested here; see the report in ppso.hpp.
TEST(PPSO, TheSmoothingFieldKeepsTheStepCloserToTheCurrentHeading) {
  // Goal 60 deg to the left, nothing else around: the step turns toward it, less with smoothing.
  PlanningContext c;
  c.formation_offsets = {{0, 0}};
  const UavState m{0, {0, 0}, 0.0, 10.0};
  const Arc previous{{-2, 0}, 0.0, 0.0, 2.0};
  const Vec2 goal = 100.0 * Vec2(std::cos(M_PI / 3), std::sin(M_PI / 3));
  double turn[2];
  for (int k = 0; k < 2; ++k) {
    PPSO core;
    PPSOParams p = PPSO::parameters().defaults();
    p.smoothing_gain = k == 0 ? 0.0 : 3.0;
    core.configure(p);
    core.reset(c, 1);
    Rng rng(11);
    turn[k] = arcEndHeading(core.planMember(m, previous, goal, {}, {}, rng));
  }
  EXPECT_GT(turn[0], turn[1] + 0.05) << "without " << turn[0] << " rad, with " << turn[1];
  EXPECT_GT(turn[1], 0.0);
}

TEST(PPSO, TheFieldIsAttractionPlusRepulsionPlusSmoothing) {
  PPSOParams p = PPSO::parameters().defaults();
  p.attraction_gain = 2.0;
  p.obstacle_gain = 100.0;
  p.obstacle_range = 10.0;
  p.member_gain = 3.0;
  p.member_range = 2.0;
  p.smoothing_gain = 4.0;
  p.fair_safety = 0;  // U_obs from the obstacle's centre
  const std::vector<Body> obstacles = {{{5, 0}, 0.5}};
  const std::vector<Vec2> members = {{0, 1}};
  const PlanningContext context;
  const PPSOField field(p, context, {100, 0}, obstacles, members, {2, 0}, 2.0);
  const Vec2 q(0, 0);
  EXPECT_NEAR(field.attraction(q), 200.0, 1e-12);
  EXPECT_NEAR(field.obstacleRepulsion(q), 50.0 * std::pow(1.0 / 5 - 1.0 / 10, 2), 1e-12);
  EXPECT_NEAR(field.memberRepulsion(q), 1.5 * std::pow(1.0 - 0.5, 2), 1e-12);
  EXPECT_NEAR(field.smoothing(q), 2.0 * 4.0 / 4.0, 1e-12);
  EXPECT_NEAR(field(q), 200.0 + 0.5 + 0.375 + 2.0, 1e-12);
  EXPECT_EQ(field.obstacleRepulsion({20, 0}), 0.0);  // beyond rho_o
  EXPECT_EQ(field.smoothing({2, 0}), 0.0);           // straight on: no smoothing cost
}

// ----- arcs
// ---------------------------------------------------------------------------------------

template <class Core>
void expectFlyableArcs() {
  Core core;
  PlanningContext c;
  c.destination = {400, 0};
  c.formation_offsets = {{0, 0}};
  core.reset(c, 3);
  const double l_max = c.cruise_speed * c.time_step;
  const double jump = core.params().max_heading_jump_deg * M_PI / 180.0;
  Rng rng(7);
  for (double heading : {0.0, 1.0, -2.5, 3.1}) {
    const UavState m{0, {10, 5}, heading, 10.0};
    const Arc previous{{10 - 2 * std::cos(heading), 5 - 2 * std::sin(heading)}, heading, 0.0, 2.0};
    const Arc a = core.planMember(m, previous, {400, 0}, {{{30, 5}, 0.5}}, {{12, 6}}, rng);
    EXPECT_EQ(a.start, m.position);
    EXPECT_LE(a.length, l_max + 1e-12);
    EXPECT_GE(a.length, core.params().min_speed_ratio * l_max - 1e-12);
    EXPECT_LE(std::abs(wrapAngle(a.heading - heading)), jump + 1e-12);
    EXPECT_LE(std::abs(a.curvature), core.params().max_curvature + 1e-12);
  }
}

TEST(FFPSO, ArcsRespectTheVehicleLimits) {
  expectFlyableArcs<FFPSO>();
}
TEST(PPSO, ArcsRespectTheVehicleLimits) {
  expectFlyableArcs<PPSO>();
}

// ----- reproducibility -------------------------------------------------------------------------

template <class Core>
void expectReproducible() {
  const auto a = fly<Core>("obstacle_on_side", 5, 4), b = fly<Core>("obstacle_on_side", 5, 4),
             c = fly<Core>("obstacle_on_side", 5, 5);
  EXPECT_EQ(toJson(a, false), toJson(b, false));
  EXPECT_NE(toJson(a, false), toJson(c, false));
}

TEST(FFPSO, SameSeedSameFlightDifferentSeedDifferentFlight) {
  expectReproducible<FFPSO>();
}
TEST(PPSO, SameSeedSameFlightDifferentSeedDifferentFlight) {
  expectReproducible<PPSO>();
}

// ----- parameters --------------------------------------------------------------------------------

template <class Core>
void expectParametersDeclaredOnce() {
  const auto& specs = Core::parameters().specs();
  ASSERT_FALSE(specs.empty());
  std::set<std::string> names;
  for (const ParamSpec& s : specs) {
    EXPECT_TRUE(names.insert(s.name).second) << "declared twice: " << s.name;
    EXPECT_LE(s.min, s.default_value) << s.name;
    EXPECT_LE(s.default_value, s.max) << s.name;
    EXPECT_FALSE(s.meaning.empty()) << s.name;
  }
  CorePlanner<Core> planner;
  for (const ParamSpec& s : specs) EXPECT_EQ(planner.getParam(s.name), s.default_value) << s.name;
  EXPECT_THROW(planner.setParam("no_such_parameter", 1.0), std::invalid_argument);
  EXPECT_THROW(planner.setParam(specs.front().name, specs.front().max + 1.0), std::out_of_range);
}

TEST(FFPSO, ParametersAreDeclaredOnceWithDefaultsInsideTheirRanges) {
  expectParametersDeclaredOnce<FFPSO>();
}
TEST(PPSO, ParametersAreDeclaredOnceWithDefaultsInsideTheirRanges) {
  expectParametersDeclaredOnce<PPSO>();
}

}  // namespace
}  // namespace e2coop
