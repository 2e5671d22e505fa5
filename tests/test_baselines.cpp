// The two baselines of the E2Coop paper (BASELINES.md), FFPSO and PPSO, as pure cores flown in the
// closed loop through CorePlanner: they reach the destination without collision in the paper's
// scenarios, their distinguishing terms act in the documented direction, flights are reproducible,
// and their parameters are declared once with defaults inside their ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <tuple>

#include "e2coop/arc.hpp"
#include "e2coop/local_planner.hpp"
#include "e2coop/planners/ffpso.hpp"
#include "e2coop/planners/ppso.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace {

std::string scenarioPath(const std::string& name) {
  return std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/" + name + ".yaml";
}

template <class Core>
FlightMetrics fly(const std::string& scenario, int obstacle_speed, std::uint64_t seed = 1,
                  const std::vector<std::pair<std::string, double>>& params = {}) {
  const Scenario s =
      loadScenario(scenarioPath(scenario), {"obstacles[0].speed=" + std::to_string(obstacle_speed)});
  CorePlanner<Core> planner;
  for (const auto& [name, value] : params) planner.setParam(name, value);
  Simulator sim(s, planner, seed);
  return sim.run().metrics;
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

// ----- the distinguishing terms ------------------------------------------------------------------

TEST(FFPSO, WithoutTheObstacleForceFieldTheSwarmPassesCloserToTheObstacle) {
  // Head-on, standing obstacle: the force field is all that turns the front member away.
  const FlightMetrics with = fly<FFPSO>("obstacle_in_front", 0);
  const FlightMetrics without = fly<FFPSO>("obstacle_in_front", 0, 1, {{"obstacle_gain", 0.0}});
  EXPECT_LT(without.min_obstacle_distance, with.min_obstacle_distance - 5.0)
      << "with " << with.min_obstacle_distance << " m, without " << without.min_obstacle_distance;
}

TEST(FFPSO, TheForceFieldPushesParticlesAwayFromSourcesWithinRange) {
  FFPSO core;
  FFPSOParams p = FFPSO::parameters().defaults();
  p.obstacle_gain = 10.0;
  p.obstacle_range = 20.0;
  p.member_gain = 1.0;
  p.member_range = 4.0;
  core.configure(p);
  const Vec2 f = core.force({10, 0}, {{0, 0}}, {});
  EXPECT_NEAR(f.x(), 10.0 * (1.0 / 10 - 1.0 / 20), 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  EXPECT_EQ(core.force({25, 0}, {{0, 0}}, {}), Vec2(0, 0));  // beyond R_o
  const Vec2 g = core.force({0, 2}, {}, {{0, 0}});
  EXPECT_NEAR(g.y(), 1.0 * (1.0 / 2 - 1.0 / 4), 1e-12);
  // The distance floor keeps the field finite on the source itself.
  EXPECT_TRUE(core.force({0, 0}, {{0, 0}}, {}).allFinite());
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
  const std::vector<Vec2> obstacles = {{5, 0}}, members = {{0, 1}};
  const PPSOField field(p, {100, 0}, obstacles, members, {2, 0}, 2.0);
  const Vec2 q(0, 0);
  EXPECT_NEAR(field.attraction(q), 200.0, 1e-12);
  EXPECT_NEAR(field.obstacleRepulsion(q), 50.0 * std::pow(1.0 / 5 - 1.0 / 10, 2), 1e-12);
  EXPECT_NEAR(field.memberRepulsion(q), 1.5 * std::pow(1.0 - 0.5, 2), 1e-12);
  EXPECT_NEAR(field.smoothing(q), 2.0 * 4.0 / 4.0, 1e-12);
  EXPECT_NEAR(field(q), 200.0 + 0.5 + 0.375 + 2.0, 1e-12);
  EXPECT_EQ(field.obstacleRepulsion({20, 0}), 0.0);  // beyond rho_o
  EXPECT_EQ(field.smoothing({2, 0}), 0.0);           // straight on: no smoothing cost
}

// ----- arcs ---------------------------------------------------------------------------------------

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
    const Arc a =
        core.planMember(m, previous, {400, 0}, {{30, 5}}, {{12, 6}}, rng);
    EXPECT_EQ(a.start, m.position);
    EXPECT_LE(a.length, l_max + 1e-12);
    EXPECT_GE(a.length, core.params().min_speed_ratio * l_max - 1e-12);
    EXPECT_LE(std::abs(wrapAngle(a.heading - heading)), jump + 1e-12);
    EXPECT_LE(std::abs(a.curvature), core.params().max_curvature + 1e-12);
  }
}

TEST(FFPSO, ArcsRespectTheVehicleLimits) { expectFlyableArcs<FFPSO>(); }
TEST(PPSO, ArcsRespectTheVehicleLimits) { expectFlyableArcs<PPSO>(); }

// ----- reproducibility -------------------------------------------------------------------------

template <class Core>
void expectReproducible() {
  const auto a = fly<Core>("obstacle_on_side", 5, 4), b = fly<Core>("obstacle_on_side", 5, 4),
             c = fly<Core>("obstacle_on_side", 5, 5);
  EXPECT_EQ(toJson(a, false), toJson(b, false));
  EXPECT_NE(toJson(a, false), toJson(c, false));
}

TEST(FFPSO, SameSeedSameFlightDifferentSeedDifferentFlight) { expectReproducible<FFPSO>(); }
TEST(PPSO, SameSeedSameFlightDifferentSeedDifferentFlight) { expectReproducible<PPSO>(); }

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
