// E2Coop as a single-robot planner: the pure core (no OMPL) and its OMPL face on OMPL's classic
// 2-D point-robot problem (unit square, one circular obstacle, a validity checker with clearance,
// as in OMPL's optimal-planning demo), selected by name from the registry.
#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "e2coop/arc.hpp"
#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/planners/e2coop_single.hpp"
#include "e2coop/plugin_loader.hpp"

namespace e2coop {
namespace {
namespace ob = ompl::base;
namespace og = ompl::geometric;

// ---------------------------------------------------------------- the pure core

/// A disc of radius 10 at (50, 0) on the straight way from (0, 0) to (100, 0), step 2.
SingleProblem discProblem(bool with_clearance) {
  SingleProblem p;
  auto clearance = [](const Vec2& q) { return (q - Vec2(50, 0.3)).norm() - 10.0; };
  if (with_clearance) p.clearance = clearance;
  p.valid = [clearance](const Vec2& q) { return clearance(q) > 0.0; };
  p.start = {0, 0};
  p.start_heading = 0.0;
  p.goal = {100, 0};
  p.goal_tolerance = 0.0;
  p.step = 2.0;
  p.lower = {-10, -50};
  p.upper = {110, 50};
  return p;
}

double minClearance(const SingleResult& r) {
  double m = 1e300;
  for (std::size_t k = 1; k < r.points.size(); ++k)
    for (int i = 0; i <= 8; ++i) {
      const Vec2 q = r.points[k - 1] + (r.points[k] - r.points[k - 1]) * (i / 8.0);
      m = std::min(m, (q - Vec2(50, 0.3)).norm() - 10.0);
    }
  return m;
}

TEST(E2CoopSingleCore, AvoidsADiscAndReachesTheGoal) {
  E2CoopSingle core;
  const auto r = core.plan(discProblem(true), 1);
  ASSERT_EQ(r.status, SingleStatus::Reached) << r.message;
  EXPECT_EQ(r.points.front(), Vec2(0, 0));
  EXPECT_EQ(r.points.back(), Vec2(100, 0));
  EXPECT_GT(r.avoiding_steps, 0);
  EXPECT_GT(minClearance(r), 0.0);
  // Around the disc, not a detour: the straight way is 100 m, half round the disc about 111 m.
  EXPECT_LT(r.length, 130.0);
  std::printf("core, disc: %zu points, length %.2f m, %d avoiding steps, min clearance %.2f m\n",
              r.points.size(), r.length, r.avoiding_steps, minClearance(r));
}

TEST(E2CoopSingleCore, RecoversTheDiscFromTheClearance) {
  E2CoopSingle core;
  std::vector<ClearanceDisc> discs;
  const auto field = core.field(discProblem(true), {38, 2}, &discs);
  ASSERT_FALSE(discs.empty());
  EXPECT_NEAR(discs[0].center.x(), 50.0, 1e-3);
  EXPECT_NEAR(discs[0].center.y(), 0.3, 1e-3);
  EXPECT_NEAR(discs[0].radius, 10.0, 1e-3);
  // The goal-side source, then per disc its source and three depth markers of no strength.
  ASSERT_EQ(field.sources().size(), 1 + 4 * discs.size());
  EXPECT_FALSE(field.sources()[0].forbidden);
  EXPECT_TRUE(field.sources()[1].forbidden);
  EXPECT_NEAR(field.sources()[1].inner, 10.0 + 1.5 * 2.0, 1e-3);  // R + d_s
  EXPECT_EQ(field.sources()[2].strength, 0.0);
  EXPECT_NEAR(field.sources()[2].inner, 1.5 * 2.0, 1e-12);  // d_s
}

TEST(E2CoopSingleCore, WithoutClearanceTheRaysFindTheDisc) {
  E2CoopSingle core;
  std::vector<ClearanceDisc> discs;
  core.field(discProblem(false), {38, 2}, &discs);
  ASSERT_FALSE(discs.empty());
  EXPECT_NEAR(discs[0].radius, 10.0, 0.2);
  const auto r = core.plan(discProblem(false), 1);
  ASSERT_EQ(r.status, SingleStatus::Reached) << r.message;
  EXPECT_GT(minClearance(r), 0.0);
}

TEST(E2CoopSingleCore, SameSeedSamePath) {
  E2CoopSingle core;
  const auto a = core.plan(discProblem(true), 5);
  const auto b = core.plan(discProblem(true), 5);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t k = 0; k < a.points.size(); ++k) EXPECT_EQ(a.points[k], b.points[k]);
}

TEST(E2CoopSingleCore, StopsWhenAskedAndRejectsBadProblems) {
  E2CoopSingle core;
  int calls = 0;
  const auto r = core.plan(discProblem(true), 1, [&] { return ++calls > 3; });
  EXPECT_EQ(r.status, SingleStatus::Stopped);
  EXPECT_EQ(r.points.size(), 4u);
  SingleProblem bad = discProblem(true);
  bad.start = {50, 0};  // inside the disc
  EXPECT_EQ(core.plan(bad, 1).status, SingleStatus::BadProblem);
  bad = discProblem(true);
  bad.clearance = nullptr;
  bad.valid = nullptr;
  EXPECT_EQ(core.plan(bad, 1).status, SingleStatus::BadProblem);
}

// A validity function that also refuses positions outside the bounds (OMPL's RigidBodyPlanning
// demo checks satisfiesBounds): the rays stop at the bounds instead of taking them for walls. A goal
// 0.01 from the edge was never reached (step limit) while the bounds were walls.
TEST(E2CoopSingleCore, TheBoundsAreNoWallForTheRays) {
  for (const int guide : {0, 1}) {
    SingleProblem p;
    p.valid = [](const Vec2& q) { return q.x() >= 0 && q.y() >= 0 && q.x() <= 1 && q.y() <= 1; };
    p.start = {0.28, 0.18};
    p.goal = {0.99, 0.69};
    p.start_heading = std::atan2(0.51, 0.71);
    p.step = 0.015 * std::sqrt(2.0);
    p.lower = {0, 0};
    p.upper = {1, 1};
    E2CoopSingle core;
    auto params = E2CoopSingle::parameters().defaults();
    params.guide = guide;
    core.configure(E2Coop::parameters().defaults(), params);
    const auto r = core.plan(p, 1);
    EXPECT_EQ(r.status, SingleStatus::Reached) << "guide " << guide << ": " << r.message;
    EXPECT_LT(r.length, 1.0) << "guide " << guide;  // straight: 0.874
  }
}

TEST(E2CoopSingleCore, ParametersAreDeclaredOnce) {
  const auto& specs = E2CoopSingle::parameters().specs();
  EXPECT_EQ(specs.size(), 16u);
  for (const auto& s : specs) {
    EXPECT_FALSE(E2Coop::parameters().has(s.name)) << s.name;  // no clash with the swarm's
    EXPECT_GE(s.default_value, s.min) << s.name;
    EXPECT_LE(s.default_value, s.max) << s.name;
  }
}

// ---------------------------------------------------------------- OMPL's classic problem

PlannerRegistry& registry() {
  static PlannerRegistry r;
  static bool loaded = [] {
    PluginLoader loader;
    loader.load("e2coop_planners", r);
    return true;
  }();
  (void)loaded;
  return r;
}

/// OMPL's optimal-planning demo: a circle of radius 0.25 at (0.5, 0.5) in the unit square.
class DemoChecker : public ob::StateValidityChecker {
 public:
  DemoChecker(const ob::SpaceInformationPtr& si, bool se2, bool with_clearance)
      : ob::StateValidityChecker(si), se2_(se2), with_clearance_(with_clearance) {}
  bool isValid(const ob::State* state) const override { return distance(state) > 0.0; }
  double clearance(const ob::State* state) const override {
    return with_clearance_ ? distance(state) : ob::StateValidityChecker::clearance(state);
  }

 private:
  double distance(const ob::State* state) const {
    double x, y;
    if (se2_) {
      x = state->as<ob::SE2StateSpace::StateType>()->getX();
      y = state->as<ob::SE2StateSpace::StateType>()->getY();
    } else {
      x = state->as<ob::RealVectorStateSpace::StateType>()->values[0];
      y = state->as<ob::RealVectorStateSpace::StateType>()->values[1];
    }
    return std::sqrt((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)) - 0.25;
  }
  bool se2_, with_clearance_;
};

struct Demo {
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  ob::PlannerPtr planner;
};

/// The demo problem with E2Coop; `fixed_seed`: the planner flies seed 1 (else each solve draws its
/// seed from OMPL's RNG).
Demo makeDemo(bool se2, bool with_clearance = true, bool fixed_seed = true) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Demo d;
  ob::StateSpacePtr space;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  if (se2) {
    auto s = std::make_shared<ob::SE2StateSpace>();
    s->setBounds(bounds);
    space = s;
  } else {
    auto s = std::make_shared<ob::RealVectorStateSpace>(2);
    s->setBounds(bounds);
    space = s;
  }
  d.si = std::make_shared<ob::SpaceInformation>(space);
  d.si->setStateValidityChecker(std::make_shared<DemoChecker>(d.si, se2, with_clearance));
  d.si->setup();
  ob::ScopedState<> start(space), goal(space);
  start[0] = 0.0;
  start[1] = 0.0;
  goal[0] = 1.0;
  goal[1] = 1.0;
  if (se2) {
    start[2] = 0.0;
    goal[2] = 0.0;
  }
  d.pdef = std::make_shared<ob::ProblemDefinition>(d.si);
  d.pdef->setStartAndGoalStates(start, goal);
  // Selected by name, where the demo allocates RRT*.
  d.planner = omplx::plannerAllocator(registry().get("e2coop/E2Coop"), "E2Coop")(d.si);
  d.planner->setProblemDefinition(d.pdef);
  if (fixed_seed) d.planner->params().setParam("seed", "1");
  d.planner->setup();
  return d;
}

void expectValidPathToGoal(const Demo& d) {
  auto path = d.pdef->getSolutionPath()->as<og::PathGeometric>();
  ASSERT_NE(path, nullptr);
  ASSERT_GE(path->getStateCount(), 2u);
  const auto* goal = d.pdef->getGoal()->as<ob::GoalRegion>();
  EXPECT_EQ(d.si->distance(path->getState(0), d.pdef->getStartState(0)), 0.0);
  EXPECT_TRUE(goal->isSatisfied(path->getStates().back()));
  EXPECT_LE(goal->distanceGoal(path->getStates().back()), goal->getThreshold());
  const auto& states = path->getStates();
  for (std::size_t k = 1; k < states.size(); ++k)
    EXPECT_TRUE(d.si->checkMotion(states[k - 1], states[k])) << "motion " << k;
  EXPECT_TRUE(path->check());
}

double solveTimed(const Demo& d, double seconds, ob::PlannerStatus& status) {
  const auto t0 = std::chrono::steady_clock::now();
  status = d.planner->solve(seconds);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(E2CoopSingleOmpl, SolvesTheClassicProblemSelectedByName) {
  const Demo d = makeDemo(false);
  EXPECT_EQ(d.planner->getName(), "E2Coop");
  ob::PlannerStatus status;
  const double t = solveTimed(d, 10.0, status);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
  expectValidPathToGoal(d);
  auto path = d.pdef->getSolutionPath()->as<og::PathGeometric>();
  // The straight line (sqrt 2) runs through the obstacle; round it the shortest path is 1.504.
  EXPECT_LT(path->length(), 1.8);
  EXPECT_GT(path->length(), 1.5);
  std::printf("classic R^2: %zu states, length %.4f, solve %.2f ms\n", path->getStateCount(),
              path->length(), t * 1e3);
}

TEST(E2CoopSingleOmpl, SolvesTheClassicProblemInSE2) {
  const Demo d = makeDemo(true);
  ob::PlannerStatus status;
  const double t = solveTimed(d, 10.0, status);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
  expectValidPathToGoal(d);
  auto path = d.pdef->getSolutionPath()->as<og::PathGeometric>();
  std::printf("classic SE2: %zu states, length %.4f (SE2 metric), solve %.2f ms\n",
              path->getStateCount(), path->length(), t * 1e3);
}

TEST(E2CoopSingleOmpl, WithoutClearanceTheValidityRaysStillSolveIt) {
  const Demo d = makeDemo(false, /*with_clearance=*/false);
  ob::PlannerStatus status;
  const double t = solveTimed(d, 10.0, status);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
  expectValidPathToGoal(d);
  auto path = d.pdef->getSolutionPath()->as<og::PathGeometric>();
  std::printf("classic R^2 without clearance: %zu states, length %.4f, solve %.2f ms\n",
              path->getStateCount(), path->length(), t * 1e3);
}

std::vector<double> coordinates(const Demo& d) {
  std::vector<double> out;
  for (const auto* s : d.pdef->getSolutionPath()->as<og::PathGeometric>()->getStates()) {
    std::vector<double> reals;
    d.si->getStateSpace()->copyToReals(reals, s);
    out.insert(out.end(), reals.begin(), reals.end());
  }
  return out;
}

TEST(E2CoopSingleOmpl, SameSeedSamePath) {
  Demo d = makeDemo(false);
  ASSERT_TRUE(d.planner->params().setParam("seed", "7"));
  ASSERT_EQ(d.planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  const auto a = coordinates(d);
  d.planner->clear();
  d.pdef->clearSolutionPaths();
  ASSERT_EQ(d.planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(a, coordinates(d));
}

// Counted in steps, not seconds (see the conformance suite): stopped at its first step, with the
// start as its path, it is an approximate solution, as OMPL's planners' are.
TEST(E2CoopSingleOmpl, AnAlreadyTrueTerminationConditionStopsAtTheFirstStep) {
  for (bool with_clearance : {true, false}) {
    const Demo d = makeDemo(false, with_clearance);
    const ob::PlannerStatus status = d.planner->solve(ob::plannerAlwaysTerminatingCondition());
    EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION) << status.asString();
    ASSERT_TRUE(d.pdef->hasSolution());
    EXPECT_LE(d.pdef->getSolutionPath()->as<og::PathGeometric>()->getStateCount(), 2u);
    // The progress property is the distance left: about the start's sqrt(2) from the goal.
    const double left =
        std::stod(d.planner->getPlannerProgressProperties().at("distance to destination REAL")());
    EXPECT_GT(left, 1.3);
    EXPECT_LT(left, 1.5);
  }
}

TEST(E2CoopSingleOmpl, ItsProgressIsTheDistanceLeft) {
  const Demo d = makeDemo(false);
  ASSERT_EQ(d.planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(std::stod(d.planner->getPlannerProgressProperties().at("distance to destination REAL")()),
            0.0);
}

TEST(E2CoopSingleOmpl, DeclaresTheSingleRobotParameters) {
  Demo d = makeDemo(false);
  for (const auto& s : E2CoopSingle::parameters().specs())
    EXPECT_TRUE(d.planner->params().hasParam(s.name)) << s.name;
  EXPECT_TRUE(d.planner->params().hasParam("step_fraction"));
  EXPECT_TRUE(d.planner->params().hasParam("lambda1"));  // the swarm's, shared
  EXPECT_FALSE(d.planner->params().setParam("step_fraction", "2"));
  ASSERT_TRUE(d.planner->params().setParam("step_fraction", "0.03"));
  ASSERT_EQ(d.planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  expectValidPathToGoal(d);
}

// Issue 16 item 3: the planner data are the path's states, start to goal, each joined to the
// next (OMPL's Benchmark logs their count as the graph states; they were 0).
TEST(E2CoopSingleOmpl, ThePlannerDataAreThePathFromStartToGoal) {
  const Demo d = makeDemo(false);
  ASSERT_EQ(d.planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  const auto* path = d.pdef->getSolutionPath()->as<og::PathGeometric>();
  ob::PlannerData data(d.si);
  d.planner->getPlannerData(data);
  ASSERT_EQ(data.numVertices(), path->getStateCount());
  EXPECT_EQ(data.numEdges(), path->getStateCount() - 1);
  ASSERT_EQ(data.numStartVertices(), 1u);
  ASSERT_EQ(data.numGoalVertices(), 1u);
  EXPECT_EQ(d.si->distance(data.getStartVertex(0).getState(), path->getState(0)), 0.0);
  const auto last = static_cast<unsigned>(path->getStateCount() - 1);
  EXPECT_EQ(d.si->distance(data.getGoalVertex(0).getState(), path->getState(last)), 0.0);
  for (unsigned k = 1; k < data.numVertices(); ++k) EXPECT_TRUE(data.edgeExists(k - 1, k)) << k;
  d.planner->clear();
  ob::PlannerData empty(d.si);
  d.planner->getPlannerData(empty);
  EXPECT_EQ(empty.numVertices(), 0u);
}

// Issue 16 item 2: each solve draws its seed from the planner's ompl::RNG (runs of a Benchmark
// differ; ompl::RNG::setSeed makes them reproducible) unless the "seed" parameter fixes it.
TEST(E2CoopSingleOmpl, EachSolveDrawsItsSeedFromOmplsRngUnlessTheParameterFixesIt) {
  const Demo d = makeDemo(false, true, false);
  auto* swarm = dynamic_cast<omplx::SwarmPlanner*>(d.planner.get());
  ASSERT_NE(swarm, nullptr);
  std::set<unsigned long> drawn;
  for (int k = 0; k < 4; ++k) {
    d.planner->clear();
    d.pdef->clearSolutionPaths();
    ASSERT_TRUE(d.planner->solve(10.0));
    drawn.insert(swarm->seed());
  }
  EXPECT_EQ(drawn.size(), 4u);
  ASSERT_TRUE(d.planner->params().setParam("seed", "7"));
  for (int k = 0; k < 2; ++k) {
    d.planner->clear();
    d.pdef->clearSolutionPaths();
    ASSERT_TRUE(d.planner->solve(10.0));
    EXPECT_EQ(swarm->seed(), 7u);
  }
  // The same OMPL seed, the same sequence of seeds: two fresh processes, each seeding OMPL first.
  auto firstSeeds = [] {
    int fds[2];
    if (::pipe(fds) != 0) return std::string("pipe failed");
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      ompl::RNG::setSeed(4242);
      const Demo fresh = makeDemo(false, true, false);
      std::string out;
      for (int k = 0; k < 3; ++k) {
        fresh.planner->clear();
        fresh.pdef->clearSolutionPaths();
        (void)fresh.planner->solve(10.0);
        out += std::to_string(dynamic_cast<omplx::SwarmPlanner*>(fresh.planner.get())->seed()) + " ";
      }
      (void)!::write(fds[1], out.data(), out.size());
      ::_exit(0);
    }
    ::close(fds[1]);
    std::string out;
    char buf[256];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, std::size_t(n));
    ::close(fds[0]);
    ::waitpid(pid, nullptr, 0);
    return out;
  };
  const std::string a = firstSeeds(), b = firstSeeds();
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

// Issue 16: OMPL's narrow passages with E2Coop's defaults. A wall across the unit square at
// x = 0.48..0.52 with one gap, from (0.05, 0.05) to (0.95, 0.95); seeds 1 to 5, every exact path
// valid by PathGeometric::check(). The paper's straight pull (guide 0) fails all of them.
class WallChecker : public ob::StateValidityChecker {
 public:
  WallChecker(const ob::SpaceInformationPtr& si, double gap, double gap_y, bool with_clearance)
      : ob::StateValidityChecker(si), gap_(gap), gap_y_(gap_y), with_clearance_(with_clearance) {}
  bool isValid(const ob::State* s) const override { return distance(s) > 0.0; }
  double clearance(const ob::State* s) const override {
    return with_clearance_ ? distance(s) : ob::StateValidityChecker::clearance(s);
  }

 private:
  static double box(double x, double y, double x0, double y0, double x1, double y1) {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    if (dx > 0.0 || dy > 0.0) return std::hypot(dx, dy);
    return -std::min({x - x0, x1 - x, y - y0, y1 - y});
  }
  double distance(const ob::State* s) const {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::min(box(v[0], v[1], 0.48, -1.0, 0.52, gap_y_ - 0.5 * gap_),
                    box(v[0], v[1], 0.48, gap_y_ + 0.5 * gap_, 0.52, 2.0));
  }
  double gap_, gap_y_;
  bool with_clearance_;
};

/// How many of seeds 1..5 E2Coop (defaults, or with `guide`) solves exactly through the wall.
int solvedThroughTheWall(double gap, double gap_y, bool with_clearance, const char* guide = nullptr) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<WallChecker>(si, gap, gap_y, with_clearance));
  si->setStateValidityCheckingResolution(0.002);  // finer than the wall and the gap
  si->setup();
  int solved = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space), goal(space);
    start[0] = start[1] = 0.05;
    goal[0] = goal[1] = 0.95;
    pdef->setStartAndGoalStates(start, goal);
    auto planner = omplx::plannerAllocator(registry().get("e2coop/E2Coop"), "E2Coop")(si);
    planner->params().setParam("seed", std::to_string(seed));
    if (guide) planner->params().setParam("guide", guide);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const auto status = planner->solve(10.0);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      std::printf("gap %g at y %g, seed %d: %s\n", gap, gap_y, seed, status.asString().c_str());
      continue;
    }
    auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
    EXPECT_TRUE(path->check()) << "gap " << gap << " at y " << gap_y << ", seed " << seed;
    if (path->check()) ++solved;
  }
  return solved;
}

TEST(E2CoopSingleOmpl, SolvesNarrowPassagesWithItsDefaults) {
  for (const bool with_clearance : {true, false}) {
    SCOPED_TRACE(with_clearance ? "with clearance" : "validity only");
    EXPECT_EQ(solvedThroughTheWall(0.04, 0.5, with_clearance), 5);  // on the straight line
    EXPECT_EQ(solvedThroughTheWall(0.04, 0.2, with_clearance), 5);  // off it
    EXPECT_EQ(solvedThroughTheWall(0.10, 0.8, with_clearance), 5);
  }
}

TEST(E2CoopSingleOmpl, ThePapersStraightPullMissesTheNarrowPassage) {
  // guide 0 is the paper's behaviour, one setting away: it orbits in front of the wall.
  EXPECT_EQ(solvedThroughTheWall(0.04, 0.5, true, "0"), 0);
}

// Issue 16, a first step toward 3-D: RealVector(3) and SE3 problems, clearance from the checker.
// The plan is E2Coop's 2-D one in a plane through the start-goal line (the horizontal one first,
// then turned about the line), so a sphere is gone round and a slab that blocks the horizontal
// plane is gone over.
struct Solid {
  bool slab = false;  ///< x in [0.4, 0.6], any y, z below 0.7; else a sphere r 0.25 at the centre
  double clearance(double x, double y, double z) const {
    if (!slab) return std::sqrt((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5)) - 0.25;
    const double dx = std::max({0.4 - x, 0.0, x - 0.6}), dz = std::max(0.0, z - 0.7);
    if (dx > 0.0 || dz > 0.0) return std::hypot(dx, dz);
    return -std::min({x - 0.4, 0.6 - x, 0.7 - z});
  }
};

class SolidChecker : public ob::StateValidityChecker {
 public:
  SolidChecker(const ob::SpaceInformationPtr& si, bool se3, Solid solid)
      : ob::StateValidityChecker(si), se3_(se3), solid_(solid) {}
  bool isValid(const ob::State* s) const override { return clearance(s) > 0.0; }
  double clearance(const ob::State* s) const override {
    if (se3_) {
      const auto* t = s->as<ob::SE3StateSpace::StateType>();
      return solid_.clearance(t->getX(), t->getY(), t->getZ());
    }
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return solid_.clearance(v[0], v[1], v[2]);
  }

 private:
  bool se3_;
  Solid solid_;
};

/// Solves the 3-D problem from (0.1, 0.1, 0.1) to (0.9, 0.9, 0.1) (the sphere: to (0.9, 0.9, 0.9)).
ob::PlannerStatus solve3d(bool se3, Solid solid, std::shared_ptr<og::PathGeometric>& path) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ob::StateSpacePtr space;
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  if (se3) {
    auto s = std::make_shared<ob::SE3StateSpace>();
    s->setBounds(bounds);
    space = s;
  } else {
    auto s = std::make_shared<ob::RealVectorStateSpace>(3);
    s->setBounds(bounds);
    space = s;
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<SolidChecker>(si, se3, solid));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  const double gz = solid.slab ? 0.1 : 0.9;
  if (se3) {
    auto* a = start->as<ob::SE3StateSpace::StateType>();
    auto* b = goal->as<ob::SE3StateSpace::StateType>();
    a->setXYZ(0.1, 0.1, 0.1);
    a->rotation().setIdentity();
    b->setXYZ(0.9, 0.9, gz);
    b->rotation().setIdentity();
  } else {
    start = std::vector<double>{0.1, 0.1, 0.1};
    goal = std::vector<double>{0.9, 0.9, gz};
  }
  pdef->setStartAndGoalStates(start, goal, 1e-3);
  auto planner = omplx::plannerAllocator(registry().get("e2coop/E2Coop"), "E2Coop")(si);
  planner->params().setParam("seed", "1");
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(10.0);
  path = pdef->hasSolution() ? std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath())
                             : nullptr;
  return status;
}

TEST(E2CoopSingleOmpl, SolvesTheSphereInRealVector3AndSE3) {
  for (const bool se3 : {false, true}) {
    SCOPED_TRACE(se3 ? "SE3" : "RealVector(3)");
    std::shared_ptr<og::PathGeometric> path;
    ASSERT_EQ(solve3d(se3, Solid{false}, path), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_NE(path, nullptr);
    EXPECT_TRUE(path->check());
    std::printf("%s sphere: %zu states, length %.4f\n", se3 ? "SE3" : "R^3", path->getStateCount(),
                path->length());
  }
}

TEST(E2CoopSingleOmpl, GoesOverASlabThatBlocksTheHorizontalPlane) {
  std::shared_ptr<og::PathGeometric> path;
  ASSERT_EQ(solve3d(false, Solid{true}, path), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(path->check());
  double top = 0.0;
  for (const auto* s : path->getStates())
    top = std::max(top, s->as<ob::RealVectorStateSpace::StateType>()->values[2]);
  EXPECT_GT(top, 0.7);  // over the slab
}

TEST(E2CoopSingleOmpl, RefusesOtherSpacesAndGoalsItCannotSample) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<ob::RealVectorStateSpace>(4);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  auto planner = omplx::plannerAllocator(registry().get("e2coop/E2Coop"), "E2Coop")(si);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si), g(si);
  s = std::vector<double>{0.1, 0.1, 0.1, 0.1};
  g = std::vector<double>{0.9, 0.9, 0.9, 0.9};
  pdef->setStartAndGoalStates(s, g);
  planner->setProblemDefinition(pdef);
  // Refused in setup(), as OMPL's planners refuse a space they cannot plan in.
  try {
    planner->setup();
    ADD_FAILURE() << "setup() accepted a RealVector(4) problem";
  } catch (const ompl::Exception& e) {
    EXPECT_NE(std::string(e.what()).find("RealVector"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(planner->isSetup());
  EXPECT_EQ(planner->getSpecs().recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);

  struct Half : ob::GoalRegion {
    explicit Half(const ob::SpaceInformationPtr& si) : ob::GoalRegion(si) {}
    double distanceGoal(const ob::State* st) const override {
      return std::max(0.0, 0.5 - st->as<ob::RealVectorStateSpace::StateType>()->values[0]);
    }
  };
  Demo d = makeDemo(false);
  d.pdef->setGoal(std::make_shared<Half>(d.si));
  d.planner->setProblemDefinition(d.pdef);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  EXPECT_EQ(d.planner->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
}

TEST(E2CoopSingleOmpl, AStartInTheObstacleIsAnInvalidStart) {
  Demo d = makeDemo(false);
  ob::ScopedState<> start(d.si->getStateSpace()), goal(d.si->getStateSpace());
  start[0] = 0.5;
  start[1] = 0.5;
  goal[0] = 1.0;
  goal[1] = 1.0;
  d.pdef->clearStartStates();
  d.pdef->setStartAndGoalStates(start, goal);
  d.planner->setProblemDefinition(d.pdef);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  EXPECT_EQ(d.planner->solve(1.0), ob::PlannerStatus::INVALID_START);
}

}  // namespace
}  // namespace e2coop
