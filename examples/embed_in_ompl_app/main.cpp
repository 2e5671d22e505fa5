// An ordinary OMPL SimpleSetup application that picks its planner by name from a configuration
// file and solves.
//
//   embed_in_ompl_app PLANNERS.yaml NAME              OMPL's classic 2-D point robot: the unit
//                                                    square with one disc, as in OptimalPlanning.cpp
//   embed_in_ompl_app PLANNERS.yaml NAME SCENARIO     a swarm scenario file as an OMPL problem
//
// Exit status 0 when the planner found an exact solution.
#include <ompl/base/ScopedState.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <iostream>

#include "e2coop/errors.hpp"
#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/ompl/swarm_space.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/scenario.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

/// The disc of OMPL's optimal-planning demo: centre (0.5, 0.5), radius 0.25; clearance is the
/// distance to it, which is what E2Coop's single-robot mode builds its field from.
class DiscValidity : public ob::StateValidityChecker {
 public:
  explicit DiscValidity(const ob::SpaceInformationPtr& si) : ob::StateValidityChecker(si) {}
  bool isValid(const ob::State* state) const override { return clearance(state) > 0.0; }
  double clearance(const ob::State* state) const override {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    return std::hypot(s->values[0] - 0.5, s->values[1] - 0.5) - 0.25;
  }
};

std::shared_ptr<og::SimpleSetup> pointRobot() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  auto setup = std::make_shared<og::SimpleSetup>(space);
  setup->setStateValidityChecker(std::make_shared<DiscValidity>(setup->getSpaceInformation()));
  ob::ScopedState<> start(space), goal(space);
  start[0] = start[1] = 0.0;
  goal[0] = goal[1] = 1.0;
  setup->setStartAndGoalStates(start, goal, 0.05);
  return setup;
}

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: embed_in_ompl_app PLANNERS.yaml NAME [SCENARIO.yaml]\n";
    return 2;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    const e2coop::PlannerConfig config = e2coop::loadPlannerConfig(argv[1]);
    e2coop::PlannerRegistry registry;
    e2coop::PluginLoader loader;
    loader.loadAll(config.plugins, registry);

    auto setup = argc == 4 ? e2coop::omplx::makeSwarmSetup(e2coop::loadScenario(argv[3]))
                           : pointRobot();
    setup->setPlanner(
        e2coop::omplx::instantiateOmpl(config, argv[2], registry, setup->getSpaceInformation()));
    const ob::PlannerStatus status = setup->solve(10.0);
    std::cout << setup->getPlanner()->getName() << ": " << status.asString();
    if (setup->haveSolutionPath()) {
      const auto& path = setup->getSolutionPath();
      std::cout << ", " << path.getStateCount() << " states, length " << path.length()
                << ", valid " << (path.check() ? "yes" : "no");
    }
    std::cout << "\n";
    return status == ob::PlannerStatus::EXACT_SOLUTION ? 0 : 1;
  } catch (const e2coop::InputError& e) {
    std::cerr << "embed_in_ompl_app: " << e.what() << "\n";
    return 2;
  } catch (const e2coop::PluginError& e) {
    std::cerr << "embed_in_ompl_app: " << e.what() << "\n";
    return 3;
  }
}
