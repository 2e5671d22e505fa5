#include <gtest/gtest.h>

#include <cmath>

#include "e2coop/arc.hpp"
#include "e2coop/feasibility.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/planners/e2coop.hpp"
#include "e2coop/planners/e2coop_adjustment.hpp"
#include "e2coop/planners/e2coop_fitness.hpp"

namespace e2coop {
namespace {

/// One standing obstacle at the origin with D_s = 5, influence 100 m.
EnvironmentField singleObstacle() {
  EnvironmentField f;
  f.addSource({{0, 0}, {0, 0}, 10.0, 5.0, 100.0, true});
  return f;
}

TEST(E2CoopFitness, EnergyTermIsTheJunctionJumpPlusArcTurning) {
  const auto field = singleObstacle();
  FitnessOptions o;
  o.turn_reference = 1.0;
  o.bank_weighted = false;  // every radian alike
  const ArcFitness f(field, {30, 0}, 0.2, field.value({30, 0}), 2.0, 0.2, o);
  EXPECT_NEAR(f.energyTerm(0.2, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(f.energyTerm(0.5, 0.0), 0.3, 1e-12);
  EXPECT_NEAR(f.energyTerm(0.2, -0.1), 0.2, 1e-12);
  EXPECT_NEAR(f.energyTerm(0.0, 0.1), 0.2 + 0.2, 1e-12);
  // Bank-weighted (the paper's e_v per arc): the arc's 0.2 rad at 10 m/s and kappa 0.1 cost
  // sin(beta) with tan(beta) = v^2 kappa / g; the junction's jump costs in full.
  o.bank_weighted = true;
  const ArcFitness w(field, {30, 0}, 0.2, field.value({30, 0}), 2.0, 0.2, o);
  const double sin_beta = std::sin(std::atan(100.0 * 0.1 / 9.81));
  EXPECT_NEAR(w.energyTerm(0.2, -0.1), 0.2 * sin_beta, 1e-12);
  EXPECT_NEAR(w.energyTerm(0.0, 0.1), 0.2 + 0.2 * sin_beta, 1e-12);
  EXPECT_NEAR(w.energyTerm(0.5, 0.0), 0.3, 1e-12);
  EXPECT_LT(w.energyTerm(0.2, 0.05), w.energyTerm(0.3, 0.0));  // a smooth turn beats a kink
  // The junction's jump is wrapped: -pi + 0.1 vs pi - 0.1 is a 0.2 rad jump.
  const ArcFitness g(field, {30, 0}, M_PI - 0.1, 0.0, 2.0, 0.2, o);
  EXPECT_NEAR(g.energyTerm(-M_PI + 0.1, 0.0), 0.2, 1e-12);
}

TEST(E2CoopFitness, EdgeResponseIsOneOnTheContourAndZeroInTheForbiddenArea) {
  const auto field = singleObstacle();
  FitnessOptions o;
  o.edge_width = 1.0;
  const ArcFitness f(field, {30, 0}, M_PI / 2, field.value({30, 0}), 2.0, 0.2, o);
  EXPECT_NEAR(f.edgeResponse({0, 30}, 0), 1.0, 1e-12);   // same level, elsewhere on the circle
  // 1 m off the level: the first-order distance s = (Phi(q) - z) / |grad Phi(q)|.
  const double s = (10.0 / 900 - 10.0 / 961) / (20.0 / (31.0 * 31.0 * 31.0));
  EXPECT_NEAR(f.edgeResponse({31, 0}, 0), std::exp(-s * s / 2.0), 1e-12);
  EXPECT_LT(f.edgeResponse({33, 0}, 0), f.edgeResponse({31, 0}, 0));
  // Inside D_s the binary field has no edge: below every point outside, the deeper the lower.
  EXPECT_DOUBLE_EQ(f.edgeResponse({2, 0}, 0), -0.6);
  EXPECT_LT(f.edgeResponse({1, 0}, 0), f.edgeResponse({2, 0}, 0));
}

TEST(E2CoopFitness, TheBatchedSafetyTermIsTheMeanOfTheEdgeResponsesAlongTheArc) {
  // The field-unit edge evaluates its samples in batches of 32 (EnvironmentField::valuesAndDepths
  // and one exp call per batch): 8 x 5 = 40 samples cross a batch's end. Each sample is where and
  // when the member reaches it (the sources move), and inside D_s it counts the depth.
  EnvironmentField field;
  field.addSource({{0, 0}, {1.5, 0.5}, 10.0, 20.0, 50.0, true});
  field.addSource({{-60, 40}, {10, 0}, 10.0, 8.0, 120.0, false});
  FitnessOptions o;
  o.edge_width = 0.7;
  o.edge_gradient = 0.02;
  o.samples = 8;
  o.horizon = 5;
  const double dt = 0.2;
  const Vec2 start(24, -3);
  const ArcFitness f(field, start, 1.4, field.value(start) + 0.001, 2.0, dt, o);
  Rng rng(5);
  for (int k = 0; k < 200; ++k) {
    const double omega = rng.uniform(-M_PI, M_PI), kappa = rng.uniform(-0.2, 0.2);
    const double speed = rng.uniform(2.0, 14.0);
    const Arc arc{start, omega, kappa, speed * dt * o.horizon};
    const int count = o.samples * o.horizon;
    double sum = 0.0;
    for (int j = 1; j <= count; ++j)
      sum += f.edgeResponse(arcPoint(arc, arc.length * j / count), dt * o.horizon * j / count);
    EXPECT_NEAR(f.safetyTerm(omega, kappa, speed), -sum / count, 1e-9)
        << omega << " " << kappa << " " << speed;
  }
}

TEST(E2CoopFitness, TheArcAlongTheOwnContourScoresBestInSafety) {
  const auto field = singleObstacle();
  FitnessOptions o;
  o.edge_width = 0.5;
  o.samples = 10;
  const double r = 30.0;
  // Heading north at (30, 0): the contour is the circle of radius 30, turning left at 1/30.
  const ArcFitness f(field, {r, 0}, M_PI / 2, field.value({r, 0}), 2.0, 0.2, o);
  const double on_contour = f.safetyTerm(M_PI / 2, 1.0 / r);
  EXPECT_LT(on_contour, -0.999);
  for (double w = M_PI / 2 - 0.5; w <= M_PI / 2 + 0.5; w += 0.05) {
    for (double k = -0.1; k <= 0.1; k += 0.01) {
      if (std::abs(w - M_PI / 2) < 1e-9 && std::abs(k - 1.0 / r) < 1e-9) continue;
      EXPECT_LE(on_contour, f.safetyTerm(w, k) + 1e-9) << w << " " << k;
    }
  }
  // Straight on, the arc leaves the contour; heading at the obstacle it leaves it fastest.
  EXPECT_LT(f.safetyTerm(M_PI / 2, 1.0 / r), f.safetyTerm(M_PI / 2, 0.0));
  EXPECT_LT(f.safetyTerm(M_PI / 2, 0.0), f.safetyTerm(M_PI, 0.0));
}

TEST(E2CoopFitness, EdgeInFieldUnitsIsSharpWhereTheFieldIsSteepAndFaintWhereItIsFlat) {
  // The edge smoothed in field units: s = (Phi - z) / g_ref with g_ref the slope at D_s = 5 m.
  const auto field = singleObstacle();
  FitnessOptions o;
  o.edge_width = 0.5;
  o.edge_gradient = 20.0 / 125.0;  // |grad Phi| at r = 5 for strength 10
  auto response = [&](double r_from, double r_to) {
    const ArcFitness f(field, {r_from, 0}, M_PI / 2, field.value({r_from, 0}), 2.0, 0.2, o);
    return f.edgeResponse({r_to, 0}, 0);
  };
  EXPECT_NEAR(response(30, 30), 1.0, 1e-12);
  const double diff = 10.0 / 36.0 - 10.0 / 49.0;  // from 7 m to 6 m
  EXPECT_NEAR(response(7, 6), std::exp(-diff * diff / (2 * 0.25 * o.edge_gradient * o.edge_gradient)),
              1e-12);
  // One metre closer costs much more near the forbidden edge than 30 m out...
  EXPECT_LT(response(7, 6), 0.9);
  EXPECT_GT(response(31, 30), 0.999);
  // ...where, in metres, it costs the same as near the edge (first-order distance about 1 m).
  FitnessOptions metres = o;
  metres.edge_gradient = 0.0;
  const ArcFitness m(field, {31, 0}, M_PI / 2, field.value({31, 0}), 2.0, 0.2, metres);
  EXPECT_LT(m.edgeResponse({30, 0}, 0), 0.9);
  // The arc along the own contour still scores best in safety.
  o.samples = 10;
  const double r = 8.0;
  const ArcFitness f(field, {r, 0}, M_PI / 2, field.value({r, 0}), 2.0, 0.2, o);
  const double on_contour = f.safetyTerm(M_PI / 2, 1.0 / r);
  EXPECT_LT(on_contour, -0.999);
  for (double w = M_PI / 2 - 0.5; w <= M_PI / 2 + 0.5; w += 0.05)
    for (double k = -0.1; k <= 0.1; k += 0.01) EXPECT_LE(on_contour, f.safetyTerm(w, k) + 1e-9);
}

TEST(E2CoopFitness, ClearanceTermCountsOnlyShortfallsAndPrefersTheArcThatOpensUp) {
  const auto field = singleObstacle();
  FitnessOptions o;
  o.horizon = 4;
  o.clearance_weight = 4.0;
  o.static_margin = 3.0;
  Clearances c;
  // A member 10 m ahead, coming head-on at 10 m/s (2 m per step), to keep 3 m from.
  Clearances::Body other;
  other.start = {40, 0};
  other.separation = 3.0;
  other.straight_on = true;
  std::vector<Vec2> path;
  for (int h = 1; h <= 10; ++h) path.push_back(Vec2(40 - 2.0 * h, 0));
  other.path = &path;
  c.bodies.push_back(other);
  const ArcFitness f(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o, &c);
  // Straight at it: they meet after 2.5 steps (between two step ends), the full shortfall.
  EXPECT_NEAR(f.clearanceTerm(0.0, 0.0), 1.0, 1e-12);
  // Stepping aside helps, more the farther aside; 30 deg off, the pass is wider than 3 m.
  EXPECT_LT(f.clearanceTerm(0.2, 0.0), f.clearanceTerm(0.0, 0.0));
  EXPECT_LT(f.clearanceTerm(0.4, 0.0), f.clearanceTerm(0.2, 0.0));
  EXPECT_EQ(f.clearanceTerm(M_PI / 3, 0.0), 0.0);
  // The fitness is the paper's plus the weighted term; without clearances, the paper's.
  const ArcFitness plain(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o);
  EXPECT_EQ(plain.clearanceTerm(0.0, 0.0), 0.0);
  EXPECT_NEAR(f(0.0, 0.0), plain(0.0, 0.0) + 4.0 * 1.0, 1e-12);
  // A wall 3 m ahead (x = 33, facing -x): straight on crosses it, along it does not.
  Clearances w;
  w.walls.push_back({Vec2(33, 0), Vec2(-1, 0)});
  const ArcFitness g(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o, &w);
  // Straight on: clearance 1, -1, -3, -5 m at the step ends; shortfalls 2/3, 4/3, then capped at 2.
  EXPECT_NEAR(g.clearanceTerm(0.0, 0.0), 4.0 / 9 + 16.0 / 9 + 4 + 4, 1e-9);
  EXPECT_GT(g.clearanceTerm(M_PI / 4, 0.0), 0.0);
  EXPECT_LT(g.clearanceTerm(M_PI / 4, 0.0), g.clearanceTerm(0.0, 0.0));
  EXPECT_NEAR(g.clearanceTerm(M_PI / 2, 0.0), 0.0, 1e-9);  // along the wall, 3 m off
}

TEST(E2CoopFitness, ATurningPredictionCatchesTheMemberThatTurnsAcrossTheWay) {
  const auto field = singleObstacle();
  FitnessOptions o;
  o.horizon = 8;
  o.clearance_weight = 4.0;
  // A member 6 m ahead and 6 m to the left, flying parallel at 10 m/s (2 m per step) but turning
  // right at 1/6 per metre: straight on it never comes closer than 6 m, turning it crosses the way.
  Clearances::Body other;
  other.start = {36, 6};
  other.separation = 3.0;
  other.straight_on = true;
  std::vector<Vec2> straight, turning;
  const Arc bend{other.start, 0.0, -1.0 / 6.0, 16.0};
  for (int h = 1; h <= 8; ++h) {
    straight.push_back(Vec2(36 + 2.0 * h, 6));
    turning.push_back(arcPoint(bend, 2.0 * h));
  }
  other.path = &straight;
  Clearances only_straight;
  only_straight.bodies.push_back(other);
  other.turning_path = &turning;
  Clearances both;
  both.bodies.push_back(other);
  const ArcFitness blind(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o, &only_straight);
  const ArcFitness seeing(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o, &both);
  EXPECT_EQ(blind.clearanceTerm(0.0, 0.0), 0.0);
  EXPECT_GT(seeing.clearanceTerm(0.0, 0.0), 0.1);
  // The closer of the two predictions counts, so seeing never costs less; turning right, away from
  // it, is clear of both.
  for (double w = -0.6; w <= 0.6; w += 0.1)
    EXPECT_GE(seeing.clearanceTerm(w, 0.0), blind.clearanceTerm(w, 0.0));
  EXPECT_EQ(seeing.clearanceTerm(-M_PI / 3, -0.1), 0.0);
}

TEST(E2CoopAdjustment, SignRulesAndTieBreaks) {
  AdjustmentInput near, far;
  near.id = 0;
  near.obstacle_distance = 20;
  near.speed = 10;
  far.id = 1;
  far.obstacle_distance = 25;
  far.speed = 10;
  EXPECT_TRUE(movesAway(far, near));  // the farther member moves away
  EXPECT_FALSE(movesAway(near, far));
  AdjustmentInput slow = near, fast = near;
  slow.id = 5;
  fast.id = 2;
  fast.speed = 11;
  EXPECT_TRUE(movesAway(fast, slow));  // equal distance: the faster moves away
  EXPECT_FALSE(movesAway(slow, fast));
  AdjustmentInput a = near, b = near;
  a.id = 3;
  b.id = 4;
  EXPECT_TRUE(movesAway(b, a));  // equal distance and speed: the larger id moves away
  EXPECT_FALSE(movesAway(a, b));
  b.obstacle_distance = a.obstacle_distance + 1e-9;  // within the distance tie tolerance
  EXPECT_TRUE(movesAway(b, a));
}

TEST(E2CoopAdjustment, LiteralAndScaledMagnitudesSumOverPairs) {
  std::vector<AdjustmentInput> m(3);
  for (int i = 0; i < 3; ++i) {
    m[i].id = i;
    m[i].speed = 10;
    m[i].level = 0.02 + 0.01 * i;
    m[i].gradient_norm = 0.001 * (i + 1);
  }
  m[0].position = {0, 0};
  m[0].obstacle_distance = 30;
  m[1].position = {0.3, 0};
  m[1].obstacle_distance = 29;
  m[2].position = {100, 0};  // far from both: no adjustment
  m[2].obstacle_distance = 10;
  const double d = 0.5;
  const auto literal = levelAdjustments(m, d, false, 1.0);
  EXPECT_NEAR(literal[0], -(d - 0.3) / m[0].level, 1e-12);  // farther from the obstacle: away
  EXPECT_NEAR(literal[1], +(d - 0.3) / m[1].level, 1e-12);
  EXPECT_EQ(literal[2], 0.0);
  const auto scaled = levelAdjustments(m, d, true, 2.0);
  const double mean = 0.5 * (m[0].level + m[1].level);
  EXPECT_NEAR(scaled[0], -2.0 * (d - 0.3) * m[0].gradient_norm * mean / m[0].level, 1e-15);
  EXPECT_NEAR(scaled[1], +2.0 * (d - 0.3) * m[1].gradient_norm * mean / m[1].level, 1e-15);
  // The nearer member is asked for less than the farther (paper: discourages approaching).
  EXPECT_LT(std::abs(literal[1]), std::abs(literal[0]));
  // A member in two close pairs gets the sum (member 0 is the farthest from the obstacle in both).
  m[2].position = {-0.2, 0};
  const auto both = levelAdjustments(m, d, false, 1.0);
  EXPECT_NEAR(both[0], -(d - 0.3) / m[0].level - (d - 0.2) / m[0].level, 1e-12);
}

// continuous_conflicts: two members flying head-on past each other within one step end it 2 m
// apart on the far side; judged at the step ends they never come closer, judged over the step they
// pass 0.2 m apart. A pair already close and moving apart is judged at the step's end (no plan can
// change how close it is now), and an approach within the first step counts.
TEST(TrajectoryAdjustment, TwoMembersPassingWithinAStepAreCloseOverItNotAtItsEnds) {
  const Vec2 a0(0, 0), b0(2, 0.2);
  const std::vector<Vec2> a = {{2, 0}, {4, 0}}, b = {{0, 0.2}, {-2, 0.2}};
  EXPECT_NEAR(pathsClosest(a0, a, b0, b, false), std::hypot(2.0, 0.2), 1e-12);
  EXPECT_NEAR(pathsClosest(a0, a, b0, b, true), 0.2, 1e-12);
  // Moving apart from 0.5 m: the first step is judged at its end, 1.5 m, and the second step's
  // closest point is its start, the same 1.5 m (its end is 2.5 m).
  const Vec2 c0(0, 0.5);
  const std::vector<Vec2> apart_a = {{1, 0}, {2, 0}}, apart_c = {{1, 1.5}, {2, 2.5}};
  EXPECT_NEAR(pathsClosest(a0, apart_a, c0, apart_c, true), 1.5, 1e-12);
  // Passing in the second step: its closest point counts.
  const std::vector<Vec2> later_b = {{4, 0.3}, {2, 0.3}};
  EXPECT_NEAR(pathsClosest(a0, a, Vec2(6, 0.3), later_b, true), 0.3, 1e-12);
  EXPECT_NEAR(pathsClosest(a0, a, Vec2(6, 0.3), later_b, false), std::hypot(2.0, 0.3), 1e-12);
}

PlanningContext context(int members) {
  PlanningContext c;
  c.time_step = 0.2;
  c.cruise_speed = 10;
  c.destination = {400, 0};
  c.formation_offsets.assign(std::size_t(members), Vec2(0, 0));
  c.d_obs = 5;
  c.d_v2v = 0.5;
  return c;
}

/// Two avoiding members at 10 m/s with straight previous arcs of one step, and a standing obstacle
/// at the origin that both avoid.
SwarmView twoAvoidingMembers(const Vec2& p0, double heading0, const Vec2& p1, double heading1) {
  SwarmView view;
  view.members.resize(2);
  view.members[0].position = p0;
  view.members[0].heading = heading0;
  view.members[1].id = 1;
  view.members[1].position = p1;
  view.members[1].heading = heading1;
  for (auto& m : view.members) {
    m.speed = 10;
    const Vec2 back = 2.0 * Vec2(std::cos(m.heading), std::sin(m.heading));
    view.previous_arcs.push_back({m.position - back, m.heading, 0.0, 2.0});
  }
  view.obstacles = {ObstacleState{}};
  view.threats = {0};
  view.modes = {Mode::Avoiding, Mode::Avoiding};
  return view;
}

TEST(E2CoopPlanner, FollowsItsOwnContourRoundAStandingObstacle) {
  // One member, one standing obstacle, no other members: the member starts tangent to its contour
  // at 30 m and the chosen arcs keep it on that contour (to within the edge's width, 1 m here).
  // The edge in metres: in field units (the default) a contour 6 D_s out is faint by design.
  E2Coop planner;
  E2CoopParams p = E2Coop::parameters().defaults();
  p.edge_in_field_units = 0;
  p.edge_width = 1.0;
  p.max_course_deviation_deg = 180;  // all the way round: no course limit toward the destination
  p.speed_choice = 0;  // the paper's arcs: every one at the member's speed
  planner.configure(p);
  planner.reset(context(1), 1);
  const auto field = singleObstacle();
  UavState m;
  m.position = {30, 0};
  m.heading = M_PI / 2;
  m.speed = 10;
  Arc previous{m.position - Vec2(0, 2), M_PI / 2, 0.0, 2.0};
  Rng rng(7);
  for (int step = 0; step < 40; ++step) {
    const double level = planner.ownLevel(field, m, {});
    const Arc arc = planner.planMember(field, m, previous, level, rng);
    EXPECT_NEAR((arc.start - m.position).norm(), 0.0, 1e-12);
    EXPECT_NEAR(arc.length, 2.0, 1e-12);
    m.position = arcEnd(arc);
    m.heading = arcEndHeading(arc);
    previous = arc;
    EXPECT_NEAR(m.position.norm(), 30.0, 1.0) << "step " << step;
  }
  // 40 steps of 2 m on a 30 m circle: about 2.7 rad of the way round, counter-clockwise.
  EXPECT_GT(std::atan2(m.position.y(), m.position.x()), 2.0);
}

TEST(E2CoopPlanner, FarFromTheObstacleTheFieldUnitEdgeLetsAMemberFlyStraightOn) {
  // A member 40 m beside a standing obstacle (D_s = 5 m), heading past it. In metres its contour
  // (the 40 m circle) pulls it round; in field units that contour is faint and it holds its course.
  auto turned = [](int field_units) {
    E2Coop planner;
    E2CoopParams p = E2Coop::parameters().defaults();
    p.edge_in_field_units = field_units;
    p.edge_width = field_units ? 8.0 : 3.0;
    planner.configure(p);
    PlanningContext c = context(1);
    c.destination = {400, 40};
    planner.reset(c, 1);
    const auto field = singleObstacle();
    UavState m;
    m.position = {-10, 40};
    m.heading = 0;
    m.speed = 10;
    Arc previous{m.position - Vec2(2, 0), 0.0, 0.0, 2.0};
    Rng rng(3);
    double turning = 0;
    for (int step = 0; step < 10; ++step) {
      const Arc arc = planner.planMember(field, m, previous, planner.ownLevel(field, m, {}), rng);
      turning += std::abs(wrapAngle(arc.heading - arcEndHeading(previous))) +
                 std::abs(arc.curvature) * arc.length;
      m.position = arcEnd(arc);
      previous = arc;
    }
    return turning;
  };
  EXPECT_LT(turned(1), 0.05);
  EXPECT_GT(turned(0), 0.2);
}

TEST(E2CoopPlanner, ArcsRespectTheDeclaredBounds) {
  E2Coop planner;
  E2CoopParams p = E2Coop::parameters().defaults();
  p.max_heading_jump_deg = 5;
  p.max_curvature = 0.05;
  planner.configure(p);
  planner.reset(context(1), 3);
  const auto field = singleObstacle();
  UavState m;
  m.position = {12, 1};
  m.heading = M_PI;  // heading straight at the obstacle
  m.speed = 10;
  const Arc previous{m.position + Vec2(2, 0), M_PI, 0.0, 2.0};
  Rng rng(1);
  const Arc arc = planner.planMember(field, m, previous, planner.ownLevel(field, m, {}), rng);
  EXPECT_LE(std::abs(wrapAngle(arc.heading - M_PI)), 5 * M_PI / 180 + 1e-12);
  EXPECT_LE(std::abs(arc.curvature), 0.05 + 1e-12);
}

TEST(E2CoopPlanner, MemberInsideAForbiddenAreaTakesTheLevelOfItsEdge) {
  E2Coop planner;
  planner.configure(E2Coop::parameters().defaults());
  planner.reset(context(1), 1);
  // D_obs 5 m from the surface of a point obstacle, the member's radius 0.3 m: the forbidden
  // radius is 5.3 m from the obstacle's centre (it was D_obs = 5 m before D_obs was measured from
  // the surfaces).
  EnvironmentField field;
  field.addSource({{0, 0}, {0, 0}, 10.0, 5.3, 100.0, true});
  ObstacleState o;
  o.position = {0, 0};
  UavState m;
  m.position = {3, 0};
  const double level = planner.ownLevel(field, m, {o});
  EXPECT_LT(level, field.value({3, 0}));
  EXPECT_NEAR(level, 10.0 / std::pow(5.3 * 1.001, 2), 1e-9);
}

TEST(E2CoopPlanner, AdjustmentSendsTheFartherMemberOutward) {
  // Two members 0.3 m apart (D_v2v 0.5) beside an obstacle: the farther one's level is lowered
  // (its edge expands away from the obstacle), the nearer one's raised.
  E2Coop planner;
  planner.configure(E2Coop::parameters().defaults());
  PlanningContext c = context(2);
  planner.reset(c, 1);
  SwarmView view;
  view.members.resize(2);
  for (int i = 0; i < 2; ++i) {
    view.members[i].id = i;
    view.members[i].heading = 0;
    view.members[i].speed = 10;
  }
  view.members[0].position = {0, 20.0};
  view.members[1].position = {0, 20.3};
  ObstacleState o;
  o.position = {20, 0};
  view.obstacles = {o};
  view.threats = {0};
  view.modes = {Mode::Avoiding, Mode::Avoiding};
  for (const auto& m : view.members)
    view.previous_arcs.push_back({m.position - Vec2(2, 0), 0.0, 0.0, 2.0});
  std::vector<Arc> arcs(2);
  planner.plan(view, arcs);
  EXPECT_GT(planner.lastAdjustments()[0], 0.0);  // nearer to the obstacle: toward it
  EXPECT_LT(planner.lastAdjustments()[1], 0.0);  // farther: away
}

TEST(E2CoopPlanner, TwoMembersMeetingOnOneContourKeepApartOnlyWithTheClearanceTerm) {
  // Two avoiding members on the same contour round a standing obstacle (20 m from it), flying
  // along it toward each other. With the clearance term they keep apart; with clearance_weight 0
  // (the paper's fitness; the level adjustment acts only inside D_v2v) they meet.
  auto closest = [](double weight) {
    E2Coop planner;
    E2CoopParams p = E2Coop::parameters().defaults();
    // The edge in metres (3 m wide): the contour 4 D_s out is followed as firmly as near the edge.
    p.edge_in_field_units = 0;
    p.edge_width = 3.0;
    p.clearance_weight = weight;
    p.max_course_deviation_deg = 180;
    planner.configure(p);
    PlanningContext c = context(2);
    c.destination = {0, -400};
    planner.reset(c, 1);
    // Member 0 counter-clockwise, member 1 clockwise.
    const double a0 = -130 * M_PI / 180, a1 = -50 * M_PI / 180;
    SwarmView view = twoAvoidingMembers(20.0 * Vec2(std::cos(a0), std::sin(a0)), a0 + M_PI / 2,
                                        20.0 * Vec2(std::cos(a1), std::sin(a1)), a1 - M_PI / 2);
    double d = 1e9;
    for (int step = 0; step < 15; ++step) {
      std::vector<Arc> arcs(2);
      view.nominal = arcs;
      planner.plan(view, arcs);
      for (std::size_t i = 0; i < 2; ++i) {
        view.members[i].position = arcEnd(arcs[i]);
        view.members[i].heading = arcEndHeading(arcs[i]);
        view.previous_arcs[i] = arcs[i];
      }
      d = std::min(d, (view.members[0].position - view.members[1].position).norm());
    }
    return d;
  };
  const double with = closest(4.0), without = closest(0.0);
  EXPECT_GT(with, 2.0);  // the clearance term's distance is 2 x 0.3 + 2 m
  EXPECT_LT(without, 1.0) << "the scenario no longer brings the members together";
}

TEST(E2CoopPlanner, OfTwoMembersWhosePlansConflictOnlyTheOneThatGivesWayPlansAgain) {
  // Two avoiding members head-on 24 m apart, 20 m beside a standing obstacle: their first plans
  // still meet. Equal distance to the obstacle and equal speed: the larger id (1) gives way.
  auto plan = [](int yield_rule, int adjust_iterations) {
    E2Coop planner;
    E2CoopParams p = E2Coop::parameters().defaults();
    p.yield_rule = yield_rule;
    p.adjust_iterations = adjust_iterations;
    planner.configure(p);
    PlanningContext c = context(2);
    c.destination = {0, -400};
    planner.reset(c, 7);
    SwarmView view = twoAvoidingMembers({-12, -20}, 0.0, {12, -20}, M_PI);
    std::vector<Arc> arcs(2);
    view.nominal = arcs;
    planner.plan(view, arcs);
    return arcs;
  };
  const auto first = plan(1, 0);  // the first round only
  const auto yielding = plan(1, 5), both = plan(0, 5);
  // A member that plans again gets a new arc (a fresh swarm search); one that does not keeps its
  // first arc exactly. Both members fly 88 deg off the course to the destination, so the course
  // limit (75 deg) leaves their heading a 2 deg window and holds it at its edge: a new plan may
  // keep the heading and change only the curvature (member 1 does, since D_v2v is kept between
  // the surfaces), so the whole arc is compared, not the heading alone.
  auto same = [](const Arc& a, const Arc& b) {
    return a.heading == b.heading && a.curvature == b.curvature;
  };
  EXPECT_TRUE(same(yielding[0], first[0]));   // member 0 keeps its first plan
  EXPECT_FALSE(same(yielding[1], first[1]));  // member 1 plans again
  EXPECT_FALSE(same(both[0], first[0]));      // without the rule both do
  EXPECT_FALSE(same(both[1], first[1]));
}

/// One avoiding member at the origin flying east at 10 m/s and one obstacle, at planning step
/// `step`.
SwarmView oneMemberView(int step, const ObstacleState& o) {
  SwarmView view;
  view.step = step;
  view.time = 0.2 * step;
  UavState m;
  m.speed = 10;
  view.members = {m};
  view.previous_arcs = {{m.position - Vec2(2, 0), 0.0, 0.0, 2.0}};
  view.modes = {Mode::Avoiding};
  view.obstacles = {o};
  view.threats = {0};
  return view;
}

/// E2Coop with its defaults changed by `set`, reset for one member (context(1), seed 1).
template <class Set>
E2Coop onePlanner(Set set) {
  E2Coop planner;
  E2Coop::Params p = E2Coop::parameters().defaults();
  set(p);
  planner.configure(p);
  planner.reset(context(1), 1);
  return planner;
}

/// Whether the criterion holds D_obs (context(1): 5 m, radii 0.5 and 0.3 m) for the member of
/// oneMemberView from obstacle `o`.
bool holdableFromOrigin(const ObstacleState& o) {
  EncounterLimits limits;
  limits.required_distance = 5.0 + 0.5 + 0.3;
  return canHoldSafeguard({{0, 0}, 0.0, 10.0, o.position, o.velocity, {}, {}}, limits);
}

// Under imperfect sensing a track starts at rest: an obstacle first seen standing 40 m ahead is
// holdable, but it is a 30 m/s head-on closer. Judged again on the first sight's geometry with the
// velocity its track settles to (shield_rejudge_speed), it is not.
TEST(E2CoopPlanner, AHoldabilityJudgedOnATrackAtRestIsJudgedAgainOnceItsVelocitySettles) {
  ObstacleState o;
  o.radius = 0.5;
  o.position = {40, 1};
  ObstacleState closing = o;
  closing.velocity = {-30, 0};
  ASSERT_TRUE(holdableFromOrigin(o));
  ASSERT_FALSE(holdableFromOrigin(closing));
  for (double rejudge : {0.0, 0.5}) {
    E2Coop planner = onePlanner([&](E2Coop::Params& p) { p.shield_rejudge_speed = rejudge; });
    std::vector<Arc> arcs(1);
    planner.plan(oneMemberView(0, o), arcs);
    EXPECT_TRUE(planner.guardsForD_obs(0, 0));
    // The next step's view: the track's velocity has moved by less than the tolerance.
    ObstacleState settling = o;
    settling.velocity = {-0.4, 0};
    planner.plan(oneMemberView(1, settling), arcs);
    EXPECT_TRUE(planner.guardsForD_obs(0, 0));
    planner.plan(oneMemberView(2, closing), arcs);
    EXPECT_EQ(planner.guardsForD_obs(0, 0), rejudge == 0.0) << "shield_rejudge_speed " << rejudge;
  }
}

// A crosser first seen too close to hold D_obs from; two steps later it has passed and recedes:
// with shield_rejudge_unholdable the member guards it for D_obs from then on.
TEST(E2CoopPlanner, AnEncounterThatBecomesHoldableIsGuardedFromThenOn) {
  ObstacleState o;
  o.radius = 0.5;
  o.position = {8, -6};
  o.velocity = {0, 10};
  ObstacleState passed = o;
  passed.position = {30, 40};
  ASSERT_FALSE(holdableFromOrigin(o));
  ASSERT_TRUE(holdableFromOrigin(passed));
  for (int rejudge : {0, 1}) {
    E2Coop planner = onePlanner([&](E2Coop::Params& p) { p.shield_rejudge_unholdable = rejudge; });
    std::vector<Arc> arcs(1);
    planner.plan(oneMemberView(0, o), arcs);
    EXPECT_FALSE(planner.guardsForD_obs(0, 0));
    planner.plan(oneMemberView(1, passed), arcs);
    EXPECT_EQ(planner.guardsForD_obs(0, 0), rejudge == 1) << "rejudge " << rejudge;
  }
}

/// An obstacle 20 m off to the right-front of oneMemberView's member, crossing its course at
/// 6.3 m/s.
ObstacleState crosserAhead() {
  ObstacleState o;
  o.radius = 0.5;
  o.position = {16, -12};
  o.velocity = {-2, 6};
  return o;
}

// shield_noise_margin: an obstacle whose view moves exactly as the simulator steps it (perfect
// sensing) gets no margin, and the planner flies exactly the arcs it flies without the parameter;
// once its view jumps (a noisy track), the margin is kept from it.
TEST(E2CoopPlanner, TheNoiseMarginIsKeptOnlyFromAnObstacleWhoseViewJumps) {
  auto fly = [](double margin, double jump) {
    E2Coop planner = onePlanner([&](E2Coop::Params& p) { p.shield_noise_margin = margin; });
    ObstacleState o = crosserAhead();
    std::vector<Arc> arcs(1), flown;
    std::vector<double> margins;
    for (int step = 0; step < 12; ++step) {
      ObstacleState seen = o;
      if (step == 6) seen.position.x() += jump;
      planner.plan(oneMemberView(step, seen), arcs);
      flown.push_back(arcs[0]);
      margins.push_back(planner.noiseMargin(0));
      o.position += o.velocity * 0.2;  // the simulator's step
    }
    return std::make_pair(flown, margins);
  };
  const auto plain = fly(0.0, 0.0), steady = fly(4.0, 0.0), noisy = fly(4.0, 0.05);
  bool differs = false;
  for (std::size_t k = 0; k < plain.first.size(); ++k) {
    EXPECT_EQ(steady.second[k], 0.0) << "step " << k;
    EXPECT_EQ(plain.first[k].heading, steady.first[k].heading) << "step " << k;
    EXPECT_EQ(plain.first[k].curvature, steady.first[k].curvature) << "step " << k;
    EXPECT_EQ(plain.first[k].length, steady.first[k].length) << "step " << k;
    EXPECT_EQ(noisy.second[k], k < 6 ? 0.0 : 4.0) << "step " << k;
    differs = differs || noisy.first[k].heading != plain.first[k].heading ||
              noisy.first[k].curvature != plain.first[k].curvature;
  }
  EXPECT_TRUE(differs) << "the 4 m margin changed no arc: move the obstacle nearer the member";
}

// shield_sigma_margin: the shield keeps k standard deviations of a track's position beyond
// shield_margin. A position without uncertainty (perfect sensing) flies exactly as without the
// parameter; an uncertain one is kept farther from.
TEST(E2CoopPlanner, AnUncertainTrackIsKeptFartherFromWithShieldSigmaMargin) {
  auto fly = [](double k, double sigma) {
    E2Coop planner = onePlanner([&](E2Coop::Params& p) { p.shield_sigma_margin = k; });
    ObstacleState o = crosserAhead();
    o.position_sigma = sigma;
    std::vector<Arc> arcs(1), flown;
    UavState m;
    m.speed = 10;
    double closest = std::numeric_limits<double>::infinity();
    for (int step = 0; step < 15; ++step) {
      SwarmView view = oneMemberView(step, o);
      if (step > 0) {
        view.members[0] = m;
        view.previous_arcs[0] = flown.back();
      }
      planner.plan(view, arcs);
      flown.push_back(arcs[0]);
      m.position = arcEnd(arcs[0]);
      m.heading = arcs[0].heading + arcs[0].curvature * arcs[0].length;
      m.speed = arcs[0].length / 0.2;
      o.position += o.velocity * 0.2;
      closest = std::min(closest, (m.position - o.position).norm());
    }
    return std::make_pair(flown, closest);
  };
  const auto plain = fly(0.0, 0.5), exact = fly(3.0, 0.0), uncertain = fly(3.0, 0.5);
  for (std::size_t k = 0; k < plain.first.size(); ++k) {
    EXPECT_EQ(plain.first[k].heading, exact.first[k].heading) << "step " << k;
    EXPECT_EQ(plain.first[k].curvature, exact.first[k].curvature) << "step " << k;
    EXPECT_EQ(plain.first[k].length, exact.first[k].length) << "step " << k;
  }
  EXPECT_GT(uncertain.second, plain.second + 0.5) << "closest approach, m";
}

// shield_nominal: a member the guidance flies is claimed by the planner (LocalPlanner::claim)
// exactly when the guidance arc would leave it no escape from the obstacles the shield guards.
// The member flies east at 10 m/s (turning radius 20 m at the 0.5 rad/s limit); a standing
// obstacle ahead must be kept 6.3 m away (D_obs 5 plus the radii and shield_margin 0.5).
TEST(E2CoopPlanner, AMemberIsTakenFromTheGuidanceOnlyWhereItsArcLeavesNoEscape) {
  auto claimed = [](double ahead, double guidance_curvature, int nominal) {
    E2Coop planner = onePlanner([&](E2Coop::Params& p) { p.shield_nominal = nominal; });
    ObstacleState o;
    o.radius = 0.5;
    o.position = {ahead, 0};
    SwarmView view = oneMemberView(0, o);
    view.modes = {Mode::Nominal};
    view.threats.clear();  // detected, not yet within D_a
    view.nominal = {{{0, 0}, 0.0, guidance_curvature, 2.0}};
    std::vector<bool> out(1, false);
    planner.claim(view, out);
    return bool(out[0]);
  };
  const safeguard::Family family = onePlanner([](E2Coop::Params&) {}).shieldFamily();
  auto escapes = [&](double ahead, double curvature) {
    safeguard::Scene scene;
    scene.threats.push_back({{ahead, 0}, {0, 0}, 5.0 + 0.5 + 0.3 + 0.5});
    return safeguard::keepsEscape({{0, 0}, 0.0, curvature, 2.0}, scene, family);
  };
  // Far ahead, the straight guidance arc keeps an escape; just beyond the last turn-off point it
  // does not, but turning away at the limit (curvature 0.05) still does.
  ASSERT_TRUE(escapes(40.0, 0.0));
  double ahead = 40.0;
  while (escapes(ahead, 0.0)) ahead -= 0.1;
  ASSERT_GT(ahead, 10.0);
  ASSERT_TRUE(escapes(ahead, 0.05));
  ASSERT_TRUE(holdableFromOrigin([&] {
    ObstacleState o;
    o.radius = 0.5;
    o.position = {ahead, 0};
    return o;
  }()));
  EXPECT_FALSE(claimed(40.0, 0.0, 1));
  EXPECT_TRUE(claimed(ahead, 0.0, 1));
  EXPECT_FALSE(claimed(ahead, 0.05, 1));
  EXPECT_FALSE(claimed(ahead, 0.0, 0));  // the paper: the guidance flies it
}

// shield_recover: a member 0.3 m inside shield_margin of a standing obstacle abeam (a noisy
// track's jump), and a fitness that draws it toward the obstacle. No candidate keeps an escape
// with the margin; many keep one at D_obs. Without recovery the shield flies the fittest of
// those; with it, the one whose best escape wins back the most of the margin.
TEST(E2CoopPlanner, WhereTheMarginIsUsedUpTheShieldWinsItBackWithShieldRecover) {
  const double keep = 5.0 + 0.5 + 0.3 + 0.5;  // D_obs, radii, shield_margin
  UavState m;
  m.speed = 10;
  safeguard::Scene scene;
  scene.threats.push_back({{0, keep - 0.3}, {0, 0}, keep});
  const Arc planned{m.position, 0.0, 0.05, 2.0};  // toward the obstacle
  auto toward = [](const Arc& a) { return -a.curvature; };
  auto none = [](const Arc&, bool) { return E2Coop::Conflict::None; };
  auto recovered = [&](const E2Coop& planner, const Arc& arc) {
    const safeguard::AfterArc after = safeguard::flyArc(arc, scene, 0.2);
    return safeguard::bestEscape(after.state, after.scene, planner.shieldFamily(),
                                 std::numeric_limits<double>::infinity());
  };
  const E2Coop plain = onePlanner([](E2Coop::Params& p) { p.shield_recover = 0; });
  const E2Coop recovering = onePlanner([](E2Coop::Params& p) { p.shield_recover = 1; });
  const auto a = plain.shieldArc(m, planned, scene, none, toward);
  const auto b = recovering.shieldArc(m, planned, scene, none, toward);
  EXPECT_EQ(a.outcome, E2Coop::Shielded::Escaped);
  EXPECT_EQ(b.outcome, E2Coop::Shielded::Escaped);
  EXPECT_LT(recovered(plain, a.arc), 0.0);  // the margin is not kept
  EXPECT_GT(recovered(recovering, b.arc), recovered(plain, a.arc) + 0.05);
  EXPECT_LT(b.arc.curvature, a.arc.curvature);  // it turns away from the obstacle
}

TEST(E2CoopPlanner, SameSeedSameArcs) {
  // Five members on a 20 m circle, an obstacle 20 m ahead of the front member.
  auto run = [](std::uint64_t seed, double obstacle_y) {
    E2Coop planner;
    planner.configure(E2Coop::parameters().defaults());
    PlanningContext c = context(5);
    c.d_obs = 16;
    planner.reset(c, seed);
    SwarmView view;
    for (int i = 0; i < 5; ++i) {
      UavState m;
      m.id = i;
      m.position = 20.0 * Vec2(std::cos(2 * M_PI * i / 5), std::sin(2 * M_PI * i / 5));
      m.speed = 10;
      view.members.push_back(m);
      view.previous_arcs.push_back({m.position - Vec2(2, 0), 0.0, 0.0, 2.0});
      view.modes.push_back(Mode::Avoiding);
    }
    ObstacleState o;
    o.position = {40, obstacle_y};
    view.obstacles = {o};
    view.threats = {0};
    std::vector<Arc> arcs(5);
    planner.plan(view, arcs);
    return arcs;
  };
  int differing = 0;
  for (double y = -4; y <= 4; y += 2) {
    const auto a = run(5, y), b = run(5, y), c = run(6, y);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].heading, b[i].heading);
      EXPECT_EQ(a[i].curvature, b[i].curvature);
      differing += (a[i].heading != c[i].heading || a[i].curvature != c[i].curvature) ? 1 : 0;
    }
  }
  EXPECT_GT(differing, 0);  // the PSO's random particles depend on the seed
}

TEST(E2CoopPlanner, EveryParameterIsDeclaredOnceWithARangeHoldingItsDefault) {
  const auto& specs = E2Coop::parameters().specs();
  EXPECT_GE(specs.size(), 15u);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_FALSE(specs[i].meaning.empty()) << specs[i].name;
    EXPECT_LE(specs[i].min, specs[i].default_value) << specs[i].name;
    EXPECT_GE(specs[i].max, specs[i].default_value) << specs[i].name;
    for (std::size_t j = i + 1; j < specs.size(); ++j) EXPECT_NE(specs[i].name, specs[j].name);
  }
  E2CoopParams p = E2Coop::parameters().defaults();
  EXPECT_THROW(E2Coop::parameters().set(p, "lambda1", 1.5), std::out_of_range);
  EXPECT_THROW(E2Coop::parameters().set(p, "particles", 2.5), std::out_of_range);
  EXPECT_THROW(E2Coop::parameters().set(p, "lamda1", 0.5), std::invalid_argument);
  E2Coop::parameters().set(p, "lambda1", 0.3);
  EXPECT_EQ(p.lambda1, 0.3);
}

// ---- beyond the paper: speed, power, release (docs/e2coop.md, "Moving obstacles") ----------------

TEST(E2CoopFitness, TheSpeedCostIsZeroAtCruiseChargesSlowingDownOnceAndSpeedingBackNothing) {
  const auto field = singleObstacle();
  const EnergyModel vehicle(vehiclePreset("quad_industrial"));
  FitnessOptions o;
  o.vehicle = &vehicle;
  o.cruise_speed = 10.0;
  o.entry_speed = 10.0;
  const ArcFitness cruising(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o);
  EXPECT_NEAR(cruising.speedCost(10.0), 0.0, 1e-12);
  const double slower = cruising.speedCost(8.0);
  EXPECT_GT(slower, 0.0);
  EXPECT_GT(cruising.speedCost(6.0), slower);  // slower still costs more
  // Already slowed to 8 m/s: staying there costs only the steady term, speeding back nothing.
  o.entry_speed = 8.0;
  const ArcFitness slowed(field, {30, 0}, 0.0, field.value({30, 0}), 1.6, 0.2, o);
  EXPECT_NEAR(slowed.speedCost(10.0), 0.0, 1e-12);
  EXPECT_GT(slowed.speedCost(8.0), 0.0);
  EXPECT_LT(slowed.speedCost(8.0), slower);
  // Without a vehicle there is no speed cost (the paper's fitness).
  const ArcFitness paper(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, FitnessOptions{});
  EXPECT_EQ(paper.speedCost(6.0), 0.0);
}

TEST(E2CoopFitness, ThePowerEnergyTermIsZeroStraightAndChargesAJumpAtItsFlightEnergy) {
  const auto field = singleObstacle();
  const EnergyModel vehicle(vehiclePreset("quad_industrial"));
  FitnessOptions o;
  o.vehicle = &vehicle;
  o.power_energy = true;
  o.cruise_speed = 10.0;
  o.entry_speed = 10.0;
  o.turn_reference = M_PI;
  const ArcFitness f(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o);
  EXPECT_NEAR(f.energyTerm(0.0, 0.0, 10.0), 0.0, 1e-12);
  // A jump of the reference turn at cruise speed is the unit.
  EXPECT_NEAR(f.energyTerm(M_PI, 0.0, 10.0), 1.0, 1e-9);
  EXPECT_GT(f.energyTerm(0.2, 0.0, 10.0), f.energyTerm(0.1, 0.0, 10.0));
  EXPECT_GT(f.energyTerm(0.0, 0.05, 10.0), 0.0);  // an arc costs its centripetal thrust
  // The same jump at a lower speed: a tighter turn at the bank limit, over sooner, and cheaper in
  // turning (the speed cost aside).
  const double jump_slow = f.energyTerm(0.2, 0.0, 8.0) - f.speedCost(8.0);
  EXPECT_LT(jump_slow, f.energyTerm(0.2, 0.0, 10.0));
}

TEST(E2CoopPlanner, AChosenSpeedStaysWithinTheBandAndTheAccelerationLimit) {
  E2Coop planner;
  E2CoopParams p = E2Coop::parameters().defaults();
  ASSERT_EQ(p.speed_choice, 1);
  planner.configure(p);
  planner.reset(context(1), 5);
  const auto field = singleObstacle();
  Rng rng(3);
  const double dt = 0.2, dv = p.max_acceleration * dt;
  bool changed = false;
  for (double speed : {10.0, 9.0, 6.0, 4.0, 4.2}) {
    for (double y : {-8.0, 0.5, 6.0}) {
      UavState m;
      m.position = {-14, y};
      m.heading = 0.0;  // toward the obstacle
      m.speed = speed;
      const Arc previous{m.position - Vec2(speed * dt, 0), 0.0, 0.0, speed * dt};
      const Arc arc = planner.planMember(field, m, previous, planner.ownLevel(field, m, {}), rng);
      const double v = arc.length / dt;
      EXPECT_GE(v, std::max(p.min_speed_ratio * 10.0, speed - dv) - 1e-9) << speed << " " << y;
      EXPECT_LE(v, std::max(std::min(10.0, speed + dv), p.min_speed_ratio * 10.0) + 1e-9)
          << speed << " " << y;
      changed = changed || std::abs(v - speed) > 1e-6;
    }
  }
  EXPECT_TRUE(changed) << "no arc chose another speed: the speed dimension is not searched";
  // The paper's setting: every arc at the member's speed.
  p.speed_choice = 0;
  planner.configure(p);
  UavState m;
  m.position = {-14, 0.5};
  m.heading = 0.0;
  m.speed = 7.0;
  const Arc previous{m.position - Vec2(1.4, 0), 0.0, 0.0, 1.4};
  const Arc arc = planner.planMember(field, m, previous, planner.ownLevel(field, m, {}), rng);
  EXPECT_NEAR(arc.length, 1.4, 1e-12);
}

TEST(E2CoopPlanner, AnObstacleTheGuidancePassesClearIsReleasedOneItRunsIntoIsNot) {
  E2Coop planner;
  planner.configure(E2Coop::parameters().defaults());
  planner.reset(context(1), 1);  // D_obs 5 m, radii 0.3 m
  UavState m;
  m.position = {0, 0};
  m.heading = 0.0;
  m.speed = 10.0;
  const Arc straight{m.position, 0.0, 0.0, 2.0};
  ObstacleState o;
  o.radius = 0.5;
  // 12 m ahead and flying away faster than the member: receding, released.
  o.position = {12, 0};
  o.velocity = {15, 0};
  EXPECT_TRUE(planner.clearOf(m, straight, {o}));
  // 12 m ahead, slower: the member catches it up.
  o.velocity = {5, 0};
  EXPECT_FALSE(planner.clearOf(m, straight, {o}));
  // Receding now but within the forbidden radius plus the margin: not released.
  o.position = {5, 0};
  o.velocity = {15, 0};
  EXPECT_FALSE(planner.clearOf(m, straight, {o}));
  // Crossing 40 m ahead of the member's straight path: meets it there.
  o.position = {40, -40};
  o.velocity = {0, 10};
  EXPECT_FALSE(planner.clearOf(m, straight, {o}));
  // Behind the member and flying away from it: released.
  o.position = {-20, -5};
  o.velocity = {-5, 0};
  EXPECT_TRUE(planner.clearOf(m, straight, {o}));
}

TEST(E2CoopFitness, SkippingTheBodiesBeyondReachChangesNoValue) {
  // Members and obstacles near and far, moving every way; candidates up to the speed bound score
  // the same to the bit with the bodies beyond reach skipped, and some are skipped.
  const auto field = singleObstacle();
  Rng rng(5);
  FitnessOptions o;
  o.horizon = 8;
  o.clearance_weight = 8.0;
  Clearances c;
  std::vector<std::vector<Vec2>> paths(24), turning(24);
  for (std::size_t j = 0; j < paths.size(); ++j) {
    Clearances::Body b;
    const double r = 5.0 + 120.0 * rng.uniform(), a = rng.uniform(-M_PI, M_PI);
    b.start = Vec2(30, 0) + r * Vec2(std::cos(a), std::sin(a));
    const Vec2 v = rng.uniform(0, 12) * Vec2(std::cos(rng.uniform(-M_PI, M_PI)),
                                             std::sin(rng.uniform(-M_PI, M_PI)));
    const int steps = j % 3 == 0 ? 40 : 8;
    for (int h = 1; h <= steps; ++h) paths[j].push_back(b.start + v * (0.2 * h));
    b.path = &paths[j];
    b.separation = j % 3 == 0 ? 16.0 : 1.6;
    b.straight_on = true;
    if (j % 3 == 1) {
      for (int h = 1; h <= steps; ++h) turning[j].push_back(b.start + v * (0.2 * h) + Vec2(0, 0.05 * h * h));
      b.turning_path = &turning[j];
    }
    if (j % 3 == 0) b.urgency = 2.0;
    c.bodies.push_back(b);
  }
  FitnessOptions bounded = o;
  bounded.speed_bound = 10.0;
  const ArcFitness all(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o, &c);
  const ArcFitness culled(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, bounded, &c);
  EXPECT_EQ(all.bodiesBeyondReach(), 0u);
  EXPECT_GT(culled.bodiesBeyondReach(), 4u);
  EXPECT_LT(culled.bodiesBeyondReach(), c.bodies.size());
  int touched = 0;
  for (int k = 0; k < 2000; ++k) {
    const double omega = rng.uniform(-M_PI, M_PI), kappa = rng.uniform(-0.2, 0.2);
    const double speed = rng.uniform(0.5, 10.0);
    const double expected = all.clearanceTerm(omega, kappa, speed);
    EXPECT_EQ(culled.clearanceTerm(omega, kappa, speed), expected) << k;
    touched += expected > 0.0;
  }
  EXPECT_GT(touched, 100);  // the near bodies do count
}

/// The clearance term's tests' options: weight 8, cruise at 10 m/s, over `horizon` steps.
FitnessOptions clearanceOptions(int horizon) {
  FitnessOptions o;
  o.horizon = horizon;
  o.clearance_weight = 8.0;
  o.cruise_speed = 10.0;
  return o;
}

TEST(E2CoopFitness, SkippingTheBodiesWhoseBoxesAreApartChangesNoValue) {
  // Members near and far, straight on or curving with a turning prediction, some sharing a path,
  // some weighing their steps by urgency, a lingering one (never skipped): every candidate scores
  // the same to the bit with and without the shortcuts (bodies whose bounding boxes are apart,
  // steps whose offsets stay beyond the separation on one side), and the shortcuts are taken.
  const auto field = singleObstacle();
  Rng rng(9);
  const FitnessOptions o = clearanceOptions(8);
  Clearances c;
  std::vector<std::vector<Vec2>> paths(30), turning(30);
  for (std::size_t j = 0; j < paths.size(); ++j) {
    Clearances::Body b;
    const double r = 3.0 + 60.0 * rng.uniform(), a = rng.uniform(-M_PI, M_PI);
    b.start = Vec2(30, 0) + r * Vec2(std::cos(a), std::sin(a));
    const Vec2 v = rng.uniform(0, 12) * Vec2(std::cos(rng.uniform(-M_PI, M_PI)),
                                             std::sin(rng.uniform(-M_PI, M_PI)));
    const int steps = j % 4 == 0 ? 40 : 8;
    for (int h = 1; h <= steps; ++h) paths[j].push_back(b.start + v * (0.2 * h));
    b.path = j % 5 == 4 ? &paths[j - 1] : &paths[j];  // some share the one before's path
    if (j % 5 == 4) b.start = c.bodies.back().start;
    b.separation = j % 4 == 0 ? 16.0 : 2.5;
    b.straight_on = j % 2 == 0;
    // A body sharing the one before's path is compared with the same candidate path, with
    // another separation (the cached step distances of the one before serve it, or do not).
    if (j % 5 == 4) b.straight_on = c.bodies.back().straight_on;
    if (j % 7 == 3) b.urgency = 1.0;
    if (j % 3 == 1) {
      for (int h = 1; h <= steps; ++h) turning[j].push_back(b.start + v * (0.2 * h) + Vec2(0, 0.05 * h * h));
      b.turning_path = &turning[j];
    }
    if (j == 7) {
      b.straight_on = true;
      b.linger_speed = 4.0;
      b.linger_band = 5.0;
      b.linger_weight = 0.25;
    }
    c.bodies.push_back(b);
  }
  FitnessOptions every = o;
  every.skip_apart_bodies = false;
  const ArcFitness shortcut(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, o, &c);
  const ArcFitness reference(field, {30, 0}, 0.0, field.value({30, 0}), 2.0, 0.2, every, &c);
  int touched = 0;
  for (int k = 0; k < 2000; ++k) {
    const double omega = rng.uniform(-M_PI, M_PI), kappa = rng.uniform(-0.2, 0.2);
    const double speed = rng.uniform(0.5, 12.0);
    const double expected = reference.clearanceTerm(omega, kappa, speed);
    EXPECT_EQ(shortcut.clearanceTerm(omega, kappa, speed), expected) << k;
    touched += expected > 0.0;
  }
  EXPECT_EQ(reference.bodiesSkippedApart(), 0u);
  EXPECT_EQ(reference.stepsSkippedApart(), 0u);
  EXPECT_GT(shortcut.bodiesSkippedApart(), 2000u);  // about one body in three, or more
  EXPECT_GT(shortcut.stepsSkippedApart(), 20000u);  // steps of the bodies that are compared
  EXPECT_GT(touched, 100);
}

TEST(E2CoopFitness, BoxesOfTheMomentSkipTheFormationAndChangeNoValue) {
  // The member among others flying in formation (the swarm's motion plus a little each): with the
  // clearance term's drift set to that motion, every candidate scores the same to the bit as with
  // every body evaluated, and far fewer bodies are left to compare than by the boxes of place
  // alone, which their shared travel stretches over each other.
  const auto field = singleObstacle();
  Rng rng(17);
  const FitnessOptions o = clearanceOptions(10);
  const Vec2 motion(2.0, 0.0);  // per 0.2 s step
  Clearances c;
  std::vector<std::vector<Vec2>> paths(40), turning(40);
  for (std::size_t j = 0; j < paths.size(); ++j) {
    Clearances::Body b;
    b.start = Vec2(30, 0) + Vec2(rng.uniform(-25, 25), rng.uniform(-25, 25));
    const Vec2 v = motion + Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
    for (int h = 1; h <= 10; ++h) paths[j].push_back(b.start + v * h);
    b.path = &paths[j];
    b.separation = 3.1;
    b.straight_on = j % 2 == 0;
    if (j % 3 == 1) {
      for (int h = 1; h <= 10; ++h) turning[j].push_back(b.start + v * h + Vec2(0, 0.04 * h * h));
      b.turning_path = &turning[j];
    }
    if (j % 7 == 3) b.urgency = 1.0;
    c.bodies.push_back(b);
  }
  Clearances moving = c;
  moving.drift = motion;
  FitnessOptions every = o;
  every.skip_apart_bodies = false;
  const Vec2 start(30, 0);
  const ArcFitness reference(field, start, 0.0, field.value(start), 2.0, 0.2, every, &c);
  const ArcFitness in_place(field, start, 0.0, field.value(start), 2.0, 0.2, o, &c);
  const ArcFitness drifting(field, start, 0.0, field.value(start), 2.0, 0.2, o, &moving);
  int touched = 0;
  for (int k = 0; k < 2000; ++k) {
    const double omega = rng.uniform(-0.6, 0.6), kappa = rng.uniform(-0.2, 0.2);
    const double speed = rng.uniform(8.0, 12.0);
    const double expected = reference.clearanceTerm(omega, kappa, speed);
    EXPECT_EQ(in_place.clearanceTerm(omega, kappa, speed), expected) << k;
    EXPECT_EQ(drifting.clearanceTerm(omega, kappa, speed), expected) << k;
    touched += expected > 0.0;
  }
  EXPECT_GT(touched, 100);
  // Of the bodies compared step by step, the boxes of the moment leave fewer than half.
  const std::size_t compared = 2000 * c.bodies.size();
  EXPECT_LT(compared - drifting.bodiesSkippedApart(), (compared - in_place.bodiesSkippedApart()) / 2);
}

}  // namespace
}  // namespace e2coop
