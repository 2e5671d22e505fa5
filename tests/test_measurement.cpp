// The physical energy metrics and the feasibility split of D_obs violations, measured on flights:
// avoidance_energy is 0 for a flight that never meets its obstacle and positive for one that
// avoids; a violation is counted as feasible only in an encounter that could have held d_obs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "e2coop/local_planner.hpp"
#include "e2coop/reference_flight.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace {

/// A test planner without parameters.
class Parameterless : public LocalPlanner {
 public:
  const std::vector<ParamSpec>& paramSpecs() const override {
    static const std::vector<ParamSpec> none;
    return none;
  }
  void setParam(const std::string& name, double) override {
    throw std::invalid_argument("unknown parameter '" + name + "'");
  }
  double getParam(const std::string&) const override { return 0.0; }
};

/// Holds every member's course: an avoiding member flies straight on.
class HoldCourse final : public Parameterless {
 public:
  void reset(const PlanningContext&, std::uint64_t) override {}
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override {
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      if (view.modes[i] != Mode::Avoiding) continue;
      arcs[i] = {view.members[i].position, view.members[i].heading, 0.0, arcs[i].length};
    }
  }
};

/// Turns left at the limit while avoiding: enough to keep clear of a standing obstacle ahead.
class TurnAway final : public Parameterless {
 public:
  void reset(const PlanningContext& c, std::uint64_t) override { rate_ = c.max_turn_rate; }
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override {
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      if (view.modes[i] != Mode::Avoiding) continue;
      const double speed = arcs[i].length / 0.2;
      arcs[i] = {view.members[i].position, view.members[i].heading, rate_ / speed, arcs[i].length};
    }
  }

 private:
  double rate_ = 0.5;
};

const char* kOne = R"(
name: one
time_step: 0.2
max_time: 80
swarm: {count: 1, radius: 0, speed: 10, destination: [400, 0]}
sensing: {detection_range: 100, avoid_distance: 30}
safety: {d_obs: 10, d_v2v: 0.5}
)";

Flight fly(const std::string& extra, LocalPlanner& planner, double avoid_distance = 30) {
  std::string text = std::string(kOne) + extra;
  const std::string sensing = "avoid_distance: 30}";
  text.replace(text.find(sensing), sensing.size(),
               "avoid_distance: " + std::to_string(avoid_distance) + "}");
  const Scenario s = parseScenario(text, "one.yaml");
  Simulator sim(s, planner, 1);
  return sim.run();
}

TEST(AvoidanceEnergy, IsZeroForAFlightThatNeverMeetsItsObstacle) {
  HoldCourse planner;
  const Flight far = fly("obstacles: [{position: [200, 3000], speed: 0, heading_deg: 0}]\n", planner);
  EXPECT_GT(far.metrics.reference_flight_energy, 1000.0);
  EXPECT_NEAR(far.metrics.avoidance_energy, 0.0, 1e-6);
  EXPECT_NEAR(far.metrics.uavs.at(0).avoidance_energy, 0.0, 1e-6);
}

TEST(AvoidanceEnergy, IsWhatTheDetourCostAboveTheReferenceFlight) {
  TurnAway planner;
  const Flight f = fly("obstacles: [{position: [200, 0], speed: 0, heading_deg: 0}]\n", planner);
  const Scenario s = parseScenario(std::string(kOne) + "obstacles: []\n", "one.yaml");
  const ReferenceFlight& ref = referenceFlight(s, 1);
  EXPECT_DOUBLE_EQ(f.metrics.reference_flight_energy, ref.flight_energy);
  EXPECT_GT(f.metrics.avoidance_energy, 1.0);
  EXPECT_DOUBLE_EQ(f.metrics.avoidance_energy, f.metrics.flight_energy - ref.flight_energy);
}

TEST(AvoidanceEnergy, TheReferenceIsTheSameWhateverTheObstaclesAndIsCached) {
  const Scenario a = parseScenario(std::string(kOne) + "obstacles: [{position: [200, 0], speed: 0, heading_deg: 0}]\n", "a.yaml");
  const Scenario b = parseScenario(std::string(kOne) + "obstacles: [{position: [90, 40], speed: 3, heading_deg: 90}]\n", "b.yaml");
  EXPECT_EQ(canonicalScenarioText(referenceScenario(a)), canonicalScenarioText(referenceScenario(b)));
  EXPECT_EQ(&referenceFlight(a, 1), &referenceFlight(b, 1));
  EXPECT_NE(canonicalScenarioText(a), canonicalScenarioText(b));
  Scenario faster = a;
  faster.swarm.speed = 12.0;
  EXPECT_NE(referenceFlight(faster, 1).flight_energy, referenceFlight(a, 1).flight_energy);
}

TEST(FeasibleViolations, AStandingObstacleAheadHeldOnIsTheFlightsFault) {
  // Plenty of room to turn away at D_a: holding d_obs was feasible, every violation counts.
  HoldCourse planner;
  const Flight f = fly("obstacles: [{position: [200, 0], speed: 0, heading_deg: 0}]\n", planner);
  EXPECT_GT(f.metrics.obstacle_violations, 0);
  EXPECT_EQ(f.metrics.feasible_obstacle_violations, f.metrics.obstacle_violations);
  EXPECT_EQ(f.metrics.uavs.at(0).feasible_obstacle_violations, f.metrics.uavs.at(0).obstacle_violations);
  // One obstacle: the joint criterion has no other to add and agrees.
  EXPECT_EQ(f.metrics.jointly_feasible_obstacle_violations, f.metrics.feasible_obstacle_violations);
  EXPECT_EQ(f.metrics.uavs.at(0).jointly_feasible_obstacle_violations,
            f.metrics.uavs.at(0).feasible_obstacle_violations);
}

// Two more obstacles flying along with the member 17 m to each side of its route (d_obs 16 m
// between centres with the radii): the one ahead was feasible alone, but no turn keeps clear of
// both escorts, so by the joint criterion none of its violations counts.
TEST(FeasibleViolations, AnObstacleAheadBetweenTwoEscortsIsNotJointlyFeasible) {
  HoldCourse planner;
  const Flight alone = fly("obstacles: [{position: [200, 0], speed: 0, heading_deg: 0}]\n", planner);
  ASSERT_GT(alone.metrics.jointly_feasible_obstacle_violations, 0);
  HoldCourse again;
  const Flight escorted = fly(
      "obstacles: [{position: [200, 0], speed: 0, heading_deg: 0},\n"
      "            {position: [0, 17.5], speed: 10, heading_deg: 0},\n"
      "            {position: [0, -17.5], speed: 10, heading_deg: 0}]\n",
      again);
  EXPECT_GT(escorted.metrics.feasible_obstacle_violations, 0);
  EXPECT_EQ(escorted.metrics.jointly_feasible_obstacle_violations, 0);
}

TEST(FeasibleViolations, AFastObstacleSeenTooLateIsNot) {
  // Head-on at 20 m/s, avoidance from 12 m with d_obs 10 m: nothing could have held it.
  HoldCourse planner;
  const Flight f =
      fly("obstacles: [{position: [200, 0], speed: 20, heading_deg: 180}]\n", planner, 12.0);
  EXPECT_GT(f.metrics.obstacle_violations, 0);
  EXPECT_EQ(f.metrics.feasible_obstacle_violations, 0);
}

TEST(FeasibleViolations, ATurnThatHoldsDObsHasNone) {
  TurnAway planner;
  const Flight f = fly("obstacles: [{position: [200, 0], speed: 0, heading_deg: 0}]\n", planner);
  EXPECT_EQ(f.metrics.collisions, 0);
  EXPECT_EQ(f.metrics.obstacle_violations, 0);
  EXPECT_EQ(f.metrics.feasible_obstacle_violations, 0);
}

}  // namespace
}  // namespace e2coop
