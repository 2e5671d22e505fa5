// Module "e2coop_planners": E2Coop.
#include "e2coop/plugin.hpp"

namespace e2coop::plugins {
void registerE2CoopPlanners(PlannerRegistry& registry);
}  // namespace e2coop::plugins

E2COOP_PLUGIN("e2coop_planners", e2coop::plugins::registerE2CoopPlanners)
