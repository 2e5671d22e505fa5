// Module "e2coop_ompl": OMPL's geometric planners, receding-horizon, as "ompl/<Name>".
#include "e2coop/planners/replanning.hpp"
#include "e2coop/plugin.hpp"

namespace {
void registerOmplPlanners(e2coop::PlannerRegistry& registry) {
  e2coop::registerReplanningPlanners(registry, "e2coop_ompl");
}
}  // namespace

E2COOP_PLUGIN("e2coop_ompl", registerOmplPlanners)
