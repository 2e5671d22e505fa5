// OMPL's planners in the closed loop (receding-horizon replanning) and the energy-aware objective.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "e2coop/energy.hpp"
#include "e2coop/planners/energy_objective.hpp"
#include "e2coop/planners/replanning.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace {
namespace ob = ompl::base;

// OMPL's log level is the process owner's to set, not the core's: here, this test's.
[[maybe_unused]] const bool kQuietOmpl = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return true;
}();

// ----- the objective --------------------------------------------------------------------------

ob::SpaceInformationPtr planarSpace(bool dubins, double radius = 10.0) {
  ob::StateSpacePtr space = dubins ? std::make_shared<SafeDubinsStateSpace>(radius)
                                   : std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(-100);
  b.setHigh(100);
  space->as<ob::SE2StateSpace>()->setBounds(b);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  return si;
}

struct Pose {
  double x, y, yaw;
};

double pathCost(const EnergyObjective& obj, const ob::SpaceInformationPtr& si,
                const std::vector<Pose>& poses) {
  ob::ScopedState<ob::SE2StateSpace> a(si), b(si);
  double cost = 0.0;
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    a->setXY(poses[k].x, poses[k].y);
    a->setYaw(poses[k].yaw);
    b->setXY(poses[k + 1].x, poses[k + 1].y);
    b->setYaw(poses[k + 1].yaw);
    cost += obj.motionCost(a.get(), b.get()).value();
  }
  return cost;
}

const VehicleParams& industrial() { return vehiclePreset("quad_industrial"); }

TEST(EnergyObjective, StraightSegmentCostsTheLengthTermOnly) {
  for (bool dubins : {false, true}) {
    const auto si = planarSpace(dubins);
    const EnergyObjective obj(si, industrial(), 10.0, 3.0);
    EXPECT_DOUBLE_EQ(obj.lengthWeight(), 3.0);
    EXPECT_NEAR(pathCost(obj, si, {{0, 0, 0.3}, {10 * std::cos(0.3), 10 * std::sin(0.3), 0.3}}),
                3.0 * 10.0, 1e-9)
        << (dubins ? "Dubins" : "SE2");
  }
}

TEST(EnergyObjective, OrdersStraightBelowArcBelowZigzagWithTheSameEndPoints) {
  const double rho = 10.0;
  for (bool dubins : {false, true}) {
    const auto si = planarSpace(dubins, rho);
    const EnergyObjective obj(si, industrial(), 10.0, -1.0);
    EXPECT_GT(obj.lengthWeight(), 0.0);  // automatic: straight-flight energy per metre
    // From (0, 0) to (20, 0): straight; a circular arc of radius 20 through both (bulging to +y,
    // sampled at its tangents); a zigzag.
    const double R = 20.0, half = std::asin(10.0 / R);  // half the arc's angle
    std::vector<Pose> arc;
    for (int k = 0; k <= 8; ++k) {
      const double phi = -half + 2.0 * half * k / 8.0;  // angle from the centre (10, -R cos(half))
      const double cy = -R * std::cos(half);
      arc.push_back({10.0 + R * std::sin(phi), cy + R * std::cos(phi), -phi});
    }
    const double straight = pathCost(obj, si, {{0, 0, 0}, {20, 0, 0}});
    const double curved = pathCost(obj, si, arc);
    const double zigzag = pathCost(obj, si,
                                   {{0, 0, 0}, {5, 3, 0}, {10, -3, 0}, {15, 3, 0}, {20, 0, 0}});
    EXPECT_LT(straight, curved) << (dubins ? "Dubins" : "SE2");
    EXPECT_LT(curved, zigzag) << (dubins ? "Dubins" : "SE2");
  }
}

TEST(EnergyObjective, DubinsArcCostsTheMetricsTurningEnergy) {
  const double rho = 10.0, v = 10.0, w = 2.0;
  const auto si = planarSpace(true, rho);
  const EnergyObjective obj(si, industrial(), v, w);
  EXPECT_NEAR(obj.turningRadius(), rho, 1e-9);
  // A quarter circle to the left: (0, 0, 0) -> (rho, rho, pi/2).
  const double length = rho * M_PI / 2;
  const double expected = EnergyModel(industrial()).step(v, 1.0 / rho, length, 0.0).turning;
  EXPECT_NEAR(pathCost(obj, si, {{0, 0, 0}, {rho, rho, M_PI / 2}}), expected + w * length, 1e-6);
}

TEST(EnergyObjective, HeuristicsAreAdmissible) {
  for (bool dubins : {false, true}) {
    const auto si = planarSpace(dubins);
    const EnergyObjective obj(si, industrial(), 10.0, -1.0);
    ob::ScopedState<ob::SE2StateSpace> a(si), b(si);
    for (int k = 0; k < 200; ++k) {
      a.random();
      b.random();
      EXPECT_LE(obj.motionCostHeuristic(a.get(), b.get()).value(),
                obj.motionCost(a.get(), b.get()).value() + 1e-9);
    }
    // Cost to go to a planar goal: the length term of the straight line to the region.
    PlanarGoal goal(si, 30, 40, 5, 0, 0.5, 7);
    a->setXY(0, 0);
    a->setYaw(2.0);
    EXPECT_NEAR(obj.costToGo(a.get(), &goal).value(), obj.lengthWeight() * 45.0, 1e-9);
  }
}

TEST(SafeDubinsStateSpace, AvoidsOmplsAssertionOnAnOrdinaryPair) {
  // OMPL 1.5.2's DubinsStateSpace aborts on this pair (an RSR angle snapped by mod2pi).
  auto space = std::make_shared<SafeDubinsStateSpace>(10.0);
  ob::ScopedState<ob::SE2StateSpace> a(space), b(space), mid(space);
  a->setXY(55.362974810978201, 56.204144734291489);
  a->setYaw(-2.4690675461144647);
  b->setXY(-28.838774297119901, -2.3000553167528111);
  b->setYaw(-1.2356716855047085);
  const double d = space->distance(a.get(), b.get());
  EXPECT_GT(d, std::hypot(84.2, 58.5));
  EXPECT_LT(d, 200.0);
  space->interpolate(a.get(), b.get(), 0.5, mid.get());
  EXPECT_TRUE(std::isfinite(mid->getX()));
  EXPECT_NEAR(space->turningRadius(), 10.0, 0.0);
}

// ----- the planner's configuration ------------------------------------------------------------

TEST(Replanning, UnsupportedPlannerNameThrowsListingTheSupportedOnes) {
  try {
    ReplanningPlanner p("NoSuchPlanner");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* name : {"RRTConnect", "RRTstar", "InformedRRTstar", "BITstar", "PRMstar"})
      EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

TEST(Replanning, OmplParametersCanBeSetAndReadBack) {
  ReplanningPlanner p("RRTstar");
  bool has_range = false;
  for (const auto& s : p.paramSpecs()) has_range = has_range || s.name == "range";
  EXPECT_TRUE(has_range);
  p.setParam("range", 5.0);
  EXPECT_DOUBLE_EQ(p.getParam("range"), 5.0);
  p.setParam("goal_bias", 0.2);
  EXPECT_DOUBLE_EQ(p.getParam("goal_bias"), 0.2);
  EXPECT_THROW(p.setParam("goal_bias", 2.0), std::out_of_range);  // OMPL's range 0:0.05:1
  // The core's own parameters live alongside.
  p.setParam("time_budget_ms", 3.0);
  EXPECT_DOUBLE_EQ(p.getParam("time_budget_ms"), 3.0);
  // A boolean OMPL parameter is an integer 0/1.
  ReplanningPlanner b("BITstar");
  b.setParam("use_k_nearest", 0);
  EXPECT_DOUBLE_EQ(b.getParam("use_k_nearest"), 0.0);
  EXPECT_THROW(b.setParam("use_k_nearest", 0.5), std::out_of_range);
}

TEST(Replanning, UnknownParameterIsRejected) {
  ReplanningPlanner p("RRTConnect");
  EXPECT_THROW(p.setParam("rnage", 5.0), std::invalid_argument);
  EXPECT_THROW(p.getParam("rnage"), std::invalid_argument);
  EXPECT_THROW(p.setParam("rewire_factor", 1.0), std::invalid_argument);  // RRTstar's, not ours
}

TEST(Replanning, TheModuleRegistersEveryPlannerByName) {
  PlannerRegistry r;
  PluginLoader loader;
  loader.load("e2coop_ompl", r);
  for (const auto& name : Replanning::supportedPlanners()) {
    ASSERT_TRUE(r.has("ompl/" + name));
    EXPECT_FALSE(r.get("ompl/" + name).create()->paramSpecs().empty());
  }
  ReplanningRRTstar wrapped;
  EXPECT_EQ(wrapped.core().omplPlanner(), "RRTstar");
}

// ----- flights --------------------------------------------------------------------------------

std::string scenarioPath(const std::string& name) {
  return std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/" + name + ".yaml";
}

Flight flyFront(ReplanningPlanner& planner, double obstacle_speed, std::uint64_t seed = 1) {
  const Scenario s = loadScenario(scenarioPath("obstacle_in_front"),
                                  {"obstacles[0].speed=" + std::to_string(obstacle_speed)});
  Simulator sim(s, planner, seed);
  return sim.run("ompl/" + planner.core().omplPlanner(), "ompl/" + planner.core().omplPlanner());
}

void report(const std::string& name, const Flight& f, const ReplanningStats& st) {
  const FlightMetrics& m = f.metrics;
  std::printf(
      "[%s] reached=%d collisions=%d min_obs=%.2f min_uav=%.2f obs_viol=%d turning=%.1f J "
      "flight=%.0f J plan_us=%.0f wall=%.2f s rejected=%d | plans=%d exact=%d approx=%d fail=%d "
      "followed=%d prev=%d nominal=%d inside=%d goal_moved=%d\n",
      name.c_str(), m.reached_goal, m.collisions, m.min_obstacle_distance, m.min_uav_distance,
      m.obstacle_violations, m.turning_energy, m.flight_energy, m.plan_time_mean_us,
      m.wall_time_s, m.rejected_arcs, st.plans, st.exact, st.approximate, st.failures,
      st.followed, st.fallback_previous, st.fallback_nominal, st.start_inside, st.goal_moved);
}

class FrontFlight : public ::testing::TestWithParam<std::string> {};

TEST_P(FrontFlight, ReachesTheDestinationWithoutCollisionAtObstacleSpeed5) {
  ReplanningPlanner planner(GetParam());
  const Flight f = flyFront(planner, 5.0);
  report(GetParam(), f, planner.core().stats());
  EXPECT_TRUE(f.metrics.reached_goal);
  EXPECT_EQ(f.metrics.collisions, 0) << "closest approach " << f.metrics.min_obstacle_distance;
  EXPECT_EQ(f.metrics.rejected_arcs, 0);
  // The OMPL planner did plan and its plans were flown.
  EXPECT_GT(planner.core().stats().plans, 0);
  EXPECT_GT(planner.core().stats().exact + planner.core().stats().approximate, 0);
}

INSTANTIATE_TEST_SUITE_P(OmplPlanners, FrontFlight, ::testing::Values("RRTConnect", "RRTstar"));

/// Every supported planner, for the report (E2COOP_REPLANNING_ALL=1; slow).
TEST(FrontFlightAll, EverySupportedPlanner) {
  if (std::getenv("E2COOP_REPLANNING_ALL") == nullptr) GTEST_SKIP() << "E2COOP_REPLANNING_ALL unset";
  for (const auto& name : Replanning::supportedPlanners()) {
    for (double v : {0.0, 5.0, 10.0}) {
      ReplanningPlanner planner(name);
      const Flight f = flyFront(planner, v);
      report(name + " v=" + std::to_string(int(v)), f, planner.core().stats());
      EXPECT_TRUE(f.metrics.reached_goal) << name << " v=" << v;
      EXPECT_EQ(f.metrics.collisions, 0) << name << " v=" << v;
    }
  }
}

}  // namespace
}  // namespace e2coop
