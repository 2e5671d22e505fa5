// The feasibility criterion for holding D_obs (feasibility.hpp): cases whose answer is known.
#include <gtest/gtest.h>

#include <cmath>

#include "e2coop/feasibility.hpp"

namespace e2coop {
namespace {

Encounter headOn(double distance, double obstacle_speed, double lateral = 0.0) {
  Encounter e;
  e.member = Vec2(0, 0);
  e.heading = 0.0;
  e.speed = 10.0;
  e.obstacle = Vec2(distance, lateral);
  e.obstacle_velocity = Vec2(-obstacle_speed, 0);
  return e;
}

EncounterLimits limits(double required, double turn_rate = 0.5) {
  EncounterLimits l;
  l.required_distance = required;
  l.max_turn_rate = turn_rate;
  l.time_step = 0.2;
  return l;
}

TEST(Feasibility, AlreadyInsideIsInfeasible) {
  EXPECT_FALSE(canHoldSafeguard(headOn(10, 0), limits(16)));
}

TEST(Feasibility, AStandingObstacleFarAheadCanBeAvoided) {
  EXPECT_TRUE(canHoldSafeguard(headOn(200, 0), limits(16)));
}

TEST(Feasibility, TheSpecsExampleCannotBeHeld) {
  // E2COOP-SPEC section 8: D_a = 30 m, head-on at 10 m/s, D_obs = 26 m: about 1.5 s to move 26 m
  // sideways, at 10 m/s at most 15 m.
  EXPECT_FALSE(canHoldSafeguard(headOn(30, 10), limits(26)));
  // The prototype's earlier start (60 m + v_obs) with a small safeguard can.
  EXPECT_TRUE(canHoldSafeguard(headOn(70, 10), limits(8, 1.0)));
}

TEST(Feasibility, WithoutTurningOnlyAPathThatAlreadyMissesHolds) {
  EXPECT_FALSE(canHoldSafeguard(headOn(300, 5, 10.0), limits(16, 0.0)));
  EXPECT_TRUE(canHoldSafeguard(headOn(300, 5, 20.0), limits(16, 0.0)));
}

TEST(Feasibility, AnObstacleFlyingAwayNeedsNothing) {
  Encounter e = headOn(40, 0);
  e.obstacle_velocity = Vec2(20, 0);  // faster than the member, same direction
  EXPECT_TRUE(canHoldSafeguard(e, limits(16, 0.0)));
}

TEST(Feasibility, AFasterTurnMakesACloseCallFeasible) {
  // From 60 m head-on at a closing speed of 20 m/s: a slow turn cannot clear 16 m, a fast one can.
  EXPECT_FALSE(canHoldSafeguard(headOn(60, 10), limits(16, 0.1)));
  EXPECT_TRUE(canHoldSafeguard(headOn(60, 10), limits(16, 1.5)));
}

TEST(Feasibility, TheBestDistanceAgreesWithTheVerdictAndBeatsFlyingStraightOn) {
  // Over a sweep of head-on and offset encounters: the family's best distance reaches the
  // required distance exactly when the encounter is feasible, and is never worse than the
  // straight-on member's closest approach (straight on is one of the family's manoeuvres).
  int feasible = 0, infeasible = 0;
  for (double distance : {25.0, 40.0, 60.0, 90.0}) {
    for (double v_obs : {0.0, 5.0, 10.0, 20.0}) {
      for (double offset : {0.0, 6.0, 14.0}) {
        const Encounter e = headOn(distance, v_obs, offset);
        const EncounterLimits l = limits(16);
        const double best = bestSafeguardDistance(e, l);
        const bool holds = canHoldSafeguard(e, l);
        EXPECT_EQ(best >= l.required_distance, holds) << distance << " " << v_obs << " " << offset;
        // Head-on along x: the straight-on closest approach is the lateral offset.
        EXPECT_GE(best + 1e-9, offset) << distance << " " << v_obs << " " << offset;
        (holds ? feasible : infeasible) += 1;
      }
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

TEST(Feasibility, BuildingsCloseTheEscapesTheyBlock) {
  // A standing obstacle 120 m ahead on the route: turning either way holds 16 m.
  const Encounter open = headOn(120, 0);
  ASSERT_TRUE(canHoldSafeguard(open, limits(16)));
  // In a corridor 16 m wide (walls at |y| = 8 m) no turn gets 16 m clear of it before the walls.
  Encounter corridor = open;
  corridor.buildings = [](const Vec2& p) { return 8.0 - std::abs(p.y()); };
  EXPECT_FALSE(canHoldSafeguard(corridor, limits(16)));
  EXPECT_LT(bestSafeguardDistance(corridor, limits(16)), 16.0);
  // With a wall on the left only, the right turn is left.
  Encounter left_wall = open;
  left_wall.buildings = [](const Vec2& p) { return 8.0 - p.y(); };
  EXPECT_TRUE(canHoldSafeguard(left_wall, limits(16)));
}

TEST(Feasibility, ABuildingMetOnlyAfterThePassDoesNotCount) {
  // A wall across the route 400 m on: every escape's straight tail reaches it, but only long after
  // the obstacle (120 m ahead, standing) is behind; the member is free to turn back by then.
  Encounter e = headOn(120, 0);
  e.buildings = [](const Vec2& p) { return 400.0 - p.x(); };
  EXPECT_TRUE(canHoldSafeguard(e, limits(16)));
  // A wall 15 m ahead is met on every path: even the tightest turn (radius 20 m at 10 m/s and
  // 0.5 rad/s) reaches x = 22 m before the obstacle is behind.
  e.buildings = [](const Vec2& p) { return 15.0 - p.x(); };
  EXPECT_FALSE(canHoldSafeguard(e, limits(16)));
}

// The joint criterion (Encounter::others): a standing obstacle 60 m ahead is avoided by turning
// either way. Two obstacles flying along with the member 17 m to each side (16 m required) each
// leave the turn away from them; together they leave no manoeuvre of the family.
TEST(Feasibility, TwoObstaclesEachAvoidableAloneCanCloseEveryEscapeTogether) {
  const Encounter ahead = headOn(60, 0);
  EXPECT_TRUE(canHoldSafeguard(ahead, limits(16)));
  const Encounter::Other left{Vec2(0, 17), Vec2(10, 0), 16.0}, right{Vec2(0, -17), Vec2(10, 0), 16.0};
  for (const auto& escort : {left, right}) {
    Encounter with = ahead;
    with.others = {escort};
    EXPECT_TRUE(canHoldSafeguard(with, limits(16))) << "escort at " << escort.position.y();
  }
  Encounter pincer = ahead;
  pincer.others = {left, right};
  EXPECT_FALSE(canHoldSafeguard(pincer, limits(16)));
  // One far off the route changes nothing.
  Encounter far = ahead;
  far.others = {{Vec2(-200, 300), Vec2(0, 0), 16.0}};
  EXPECT_TRUE(canHoldSafeguard(far, limits(16)));
  EXPECT_EQ(bestSafeguardDistance(far, limits(16)), bestSafeguardDistance(ahead, limits(16)));
}

}  // namespace
}  // namespace e2coop
