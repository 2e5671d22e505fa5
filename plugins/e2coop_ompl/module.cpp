// Module "e2coop_ompl": OMPL's geometric planners as "ompl/<Name>": receding-horizon in the swarm's
// closed loop on a swarm scenario, and the plain OMPL planner on an ordinary OMPL problem.
#include <stdexcept>

#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/ompl/swarm_space.hpp"
#include "e2coop/planners/replanning.hpp"
#include "e2coop/plugin.hpp"

namespace e2coop::plugins {
namespace {

/// OMPL's planner `name` itself on an ordinary problem, named after its configuration, with the
/// OMPL parameters the configuration set (the replanning ones have no meaning there).
std::shared_ptr<ompl::base::Planner> plainPlanner(const std::string& name,
                                                  const std::shared_ptr<ompl::base::SpaceInformation>& si,
                                                  const std::string& config_name, LocalPlanner* local) {
  auto planner = makeOmplPlanner(name, si);
  planner->setName(config_name);
  if (auto* replanning = dynamic_cast<ReplanningPlanner*>(local))
    replanning->core().applyOmplParams(*planner);
  return planner;
}

}  // namespace

void registerOmplPlanners(PlannerRegistry& registry) {
  for (const std::string& name : Replanning::supportedPlanners()) {
    // A solve under a wall-clock budget runs as many iterations as the machine manages: not
    // bit-reproducible (replanning.hpp, "Determinism").
    PlannerType type;
    type.name = "ompl/" + name;
    type.description = "OMPL's " + name +
                       ": receding-horizon replanning in a local Dubins/SE2 window on swarm "
                       "scenarios, the plain planner on ordinary OMPL problems";
    type.module = "e2coop_ompl";
    type.create = [name] { return std::make_unique<ReplanningPlanner>(name); };
    type.deterministic = false;
    // On an ordinary problem OMPL's planner itself (plainPlanner).
    type.ompl = [name, type_name = type.name](const std::shared_ptr<ompl::base::SpaceInformation>& si,
                                              const std::string& config_name,
                                              std::unique_ptr<LocalPlanner> local)
        -> std::shared_ptr<ompl::base::Planner> {
      if (std::dynamic_pointer_cast<omplx::SwarmSpaceInformation>(si))
        return std::make_shared<omplx::SwarmPlanner>(si, std::move(local), config_name, type_name);
      return plainPlanner(name, si, config_name, local.get());
    };
    registry.add(std::move(type));
  }
  for (const std::string& name : Replanning::ordinaryOnlyPlanners()) {
    PlannerType type;
    type.name = "ompl/" + name;
    type.description = "OMPL's " + name + " on ordinary OMPL problems only (not flown in the swarm's "
                       "closed loop)";
    type.module = "e2coop_ompl";
    type.create = [name] { return std::make_unique<ReplanningPlanner>(name); };
    type.deterministic = false;
    type.swarm = false;
    type.ompl = [name, type_name = type.name](const std::shared_ptr<ompl::base::SpaceInformation>& si,
                                              const std::string& config_name,
                                              std::unique_ptr<LocalPlanner> local)
        -> std::shared_ptr<ompl::base::Planner> {
      if (std::dynamic_pointer_cast<omplx::SwarmSpaceInformation>(si))
        throw std::invalid_argument(type_name + " plans ordinary OMPL problems only, not swarm scenarios");
      return plainPlanner(name, si, config_name, local.get());
    };
    registry.add(std::move(type));
  }
}

}  // namespace e2coop::plugins

E2COOP_PLUGIN("e2coop_ompl", e2coop::plugins::registerOmplPlanners)
