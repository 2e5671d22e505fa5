// Module "e2coop_ompl": OMPL's geometric planners, receding-horizon, as "ompl/<Name>".
#include "e2coop/planners/replanning.hpp"
#include "e2coop/plugin.hpp"

namespace e2coop::plugins {

void registerOmplPlanners(PlannerRegistry& registry) {
  for (const std::string& name : Replanning::supportedPlanners()) {
    // A solve under a wall-clock budget runs as many iterations as the machine manages: not
    // bit-reproducible (replanning.hpp, "Determinism").
    PlannerType type;
    type.name = "ompl/" + name;
    type.description = "OMPL's " + name + ", receding-horizon replanning in a local Dubins/SE2 window";
    type.module = "e2coop_ompl";
    type.create = [name] { return std::make_unique<ReplanningPlanner>(name); };
    type.deterministic = false;
    registry.add(std::move(type));
  }
}

}  // namespace e2coop::plugins

E2COOP_PLUGIN("e2coop_ompl", e2coop::plugins::registerOmplPlanners)
