// Registration of the "e2coop_planners" module (its entry point is in module.cpp).
#include "e2coop/planners/e2coop.hpp"
#include "e2coop/registry.hpp"

namespace e2coop::plugins {

void registerE2CoopPlanners(PlannerRegistry& registry) {
  registry.add<CorePlanner<E2Coop>>(
      "e2coop/E2Coop",
      "E2Coop: environment field + PSO of curvature energy and contour-following safety",
      "e2coop_planners");
}

}  // namespace e2coop::plugins
