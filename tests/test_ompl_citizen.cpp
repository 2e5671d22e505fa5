// Issue 16: the planners in an ordinary OMPL application. A MoveIt-style configuration (type
// geometric::RRTstar, parameters as strings, flags true/false) selects OMPL's own planners for an
// ordinary problem, and E2Coop with them; creating them leaves OMPL's log level alone.
#include <gtest/gtest.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <cstdio>
#include <string>

#include "e2coop/errors.hpp"
#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"

namespace e2coop {
namespace {
namespace ob = ompl::base;
namespace og = ompl::geometric;

const PlannerRegistry& registry() {
  static PlannerRegistry r;
  static bool loaded = [] {
    PluginLoader loader;
    loader.loadAll({}, r);
    return true;
  }();
  (void)loaded;
  return r;
}

/// MoveIt's ompl_planning.yaml style: geometric:: types, values as strings and flags.
const char* kMoveItStyle = R"(
planner_configs:
  RRTstarkConfigDefault:
    type: geometric::RRTstar
    range: "0.1"
    goal_bias: "0.05"
    delay_collision_checking: true
  RRTConnectkConfigDefault:
    type: ompl::geometric::RRTConnect
    range: 0.0
  E2CoopDefault:
    type: e2coop/E2Coop
)";

/// OMPL's optimal-planning demo: the unit square with a disc of radius 0.25 at (0.5, 0.5).
ob::ProblemDefinitionPtr discProblem(ob::SpaceInformationPtr& si) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::hypot(v[0] - 0.5, v[1] - 0.5) > 0.25;
  });
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = start[1] = 0.0;
  goal[0] = goal[1] = 1.0;
  pdef->setStartAndGoalStates(start, goal, 0.05);
  return pdef;
}

TEST(OmplCitizen, AMoveItStyleConfigurationIsAccepted) {
  const PlannerConfig config = parsePlannerConfig(kMoveItStyle, "ompl_planning.yaml");
  EXPECT_EQ(config.find("RRTstarkConfigDefault").type, "ompl/RRTstar");
  EXPECT_EQ(config.find("RRTConnectkConfigDefault").type, "ompl/RRTConnect");
  const auto& params = config.find("RRTstarkConfigDefault").params;
  ASSERT_EQ(params.size(), 3u);
  EXPECT_EQ(params[0], (std::pair<std::string, double>("range", 0.1)));
  EXPECT_EQ(params[2], (std::pair<std::string, double>("delay_collision_checking", 1.0)));
  EXPECT_EQ(canonicalPlannerType("e2coop/E2Coop"), "e2coop/E2Coop");
  EXPECT_EQ(canonicalPlannerType("geometric::"), "geometric::");  // no name: left as written
}

TEST(OmplCitizen, OmplsOwnPlannersSolveAnOrdinaryProblemFromTheConfiguration) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const PlannerConfig config = parsePlannerConfig(kMoveItStyle, "ompl_planning.yaml");
  for (const char* name : {"RRTstarkConfigDefault", "RRTConnectkConfigDefault", "E2CoopDefault"}) {
    SCOPED_TRACE(name);
    ob::SpaceInformationPtr si;
    const auto pdef = discProblem(si);
    const ob::PlannerPtr planner = omplx::instantiateOmpl(config, name, registry(), si);
    EXPECT_EQ(planner->getName(), name);
    planner->setProblemDefinition(pdef);
    planner->setup();
    ASSERT_EQ(planner->solve(ob::timedPlannerTerminationCondition(1.0)),
              ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(pdef->getSolutionPath()->as<og::PathGeometric>()->check());
  }
  // OMPL's RRTstar itself, with the configuration's parameters.
  ob::SpaceInformationPtr si;
  discProblem(si);
  const ob::PlannerPtr rrt = omplx::instantiateOmpl(config, "RRTstarkConfigDefault", registry(), si);
  ASSERT_NE(std::dynamic_pointer_cast<og::RRTstar>(rrt), nullptr);
  EXPECT_EQ(rrt->params().getParams().at("range")->getValue(), "0.1");
  EXPECT_EQ(rrt->params().getParams().at("delay_collision_checking")->getValue(), "1");
  EXPECT_EQ(rrt->params().getParams().at("goal_bias")->getValue(), "0.05");
}

/// Stops a solve after `evaluations` evaluations of the condition, or after `seconds` if that
/// comes first (a guard for a loaded machine): with OMPL's seed set, a single-threaded planner's
/// solve is then the same on every run, however fast the machine is.
ob::PlannerTerminationCondition evaluationBudget(int evaluations, double seconds) {
  auto left = std::make_shared<std::atomic<int>>(evaluations);
  return ob::plannerOrTerminationCondition(
      ob::PlannerTerminationCondition([left] { return left->fetch_sub(1) <= 0; }),
      ob::timedPlannerTerminationCondition(seconds));
}

// OMPL's geometric planners left out of the swarm's closed loop plan ordinary problems (ompl/FMT,
// ...): each gives a path on the disc problem, exact for all but the roadmap spanners (SPARS and
// SPARStwo build their roadmap for the whole budget and may return an approximate one).
//
// The solves are seeded and stopped by a count, not by the clock. OMPL 1.5.2's LazyLBTRRT, as
// Debian builds it (asserts on), can abort in LPAstarOnGraph::removeEdge (`v !=
// source_->getId()`) when its lower-bound graph finds an edge at the start in collision: 1 in 200
// one-second solves of this problem did (2026-12-21). A solve stopped by the clock ran a
// different number of iterations on every run, and so, now and then, into that assertion; it
// failed CI once. This is OMPL's bug, not the framework's: the test checks that the planners are
// wired and plan, on one reproducible run each.
TEST(OmplCitizen, OmplsOtherPlannersPlanOrdinaryProblemsOnly) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(20261221);  // ctest runs each test in a process of its own
  int ordinary = 0;
  // Enough for every planner's first exact path here (FMT and BFMT evaluate it once per sample of
  // their batch); LBTRRT, the slowest, takes about a second.
  constexpr int kEvaluations = 6000;
  for (const std::string& type : registry().names()) {
    if (registry().get(type).swarm) continue;
    ++ordinary;
    SCOPED_TRACE(type);
    ob::SpaceInformationPtr si;
    const auto pdef = discProblem(si);
    const ob::PlannerPtr planner = omplx::plannerAllocator(registry().get(type), type)(si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus status = planner->solve(evaluationBudget(kEvaluations, 20.0));
    if (type.find("SPARS") == std::string::npos) {
      EXPECT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
    } else {
      EXPECT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION ||
                  status == ob::PlannerStatus::APPROXIMATE_SOLUTION ||
                  status == ob::PlannerStatus::TIMEOUT)
          << status.asString();
    }
    if (status == ob::PlannerStatus::EXACT_SOLUTION) {
      EXPECT_TRUE(pdef->getSolutionPath()->as<og::PathGeometric>()->check());
    }
  }
  EXPECT_EQ(ordinary, 13);
  // A configuration that names one for a swarm flight is refused, naming the file and the key.
  const PlannerConfig config = parsePlannerConfig(
      "planner_configs:\n  FMT: {type: geometric::FMT}\n", "planners.yaml");
  try {
    instantiate(config, "FMT", registry());
    ADD_FAILURE() << "a swarm flight was given ompl/FMT";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planners.yaml: planner_configs.FMT.type"), std::string::npos)
        << e.what();
  }
  EXPECT_NE(instantiate(config, "FMT", registry(), {}, /*for_swarm=*/false), nullptr);
}

TEST(OmplCitizen, AFlagOnTheCommandLineIsTrueOrFalse) {
  const SetArguments set = splitSetArguments("run", {"planner.delay_collision_checking=false",
                                                     "planner.shield=true"});
  ASSERT_EQ(set.planner.size(), 2u);
  EXPECT_EQ(set.planner[0].second, 0.0);
  EXPECT_EQ(set.planner[1].second, 1.0);
  EXPECT_THROW(splitSetArguments("run", {"planner.shield=yes"}), InputError);
}

TEST(OmplCitizen, CreatingThePlannersLeavesOmplsLogLevelAlone) {
  ompl::msg::setLogLevel(ompl::msg::LOG_DEBUG);
  for (const std::string& type : registry().names()) {
    ob::SpaceInformationPtr si;
    discProblem(si);
    const auto planner = omplx::plannerAllocator(registry().get(type), type)(si);
    EXPECT_EQ(ompl::msg::getLogLevel(), ompl::msg::LOG_DEBUG) << type;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

}  // namespace
}  // namespace e2coop
