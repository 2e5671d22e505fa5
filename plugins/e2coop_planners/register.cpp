// Registration of the "e2coop_planners" module (its entry point is in module.cpp).
#include "e2coop/planners/e2coop.hpp"
#include "e2coop/registry.hpp"
#include "e2coop_ompl_planner.hpp"

namespace e2coop::plugins {

void registerE2CoopPlanners(PlannerRegistry& registry) {
  registry.add({"e2coop/E2Coop",
                "E2Coop: environment field + PSO of curvature energy and contour-following safety",
                "e2coop_planners", [] { return std::make_unique<CorePlanner<E2Coop>>(); },
                // Its OMPL face: the swarm closed loop on swarm scenarios, the single-robot mode
                // on 2-D RealVector and SE2 problems (e2coop_ompl_planner.hpp).
                [](const std::shared_ptr<ompl::base::SpaceInformation>& si, const std::string& name)
                    -> std::shared_ptr<ompl::base::Planner> {
                  return std::make_shared<E2CoopOmplPlanner>(si, name);
                }});
}

}  // namespace e2coop::plugins
