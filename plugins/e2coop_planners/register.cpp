// Registration of the "e2coop_planners" module (its entry point is in module.cpp).
#include "e2coop/planners/e2coop_planner.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/ompl/e2coop_ompl_planner.hpp"

namespace e2coop::plugins {

void registerE2CoopPlanners(PlannerRegistry& registry) {
  registry.add({"e2coop/E2Coop",
                "E2Coop: environment field + PSO of curvature energy and contour-following safety",
                "e2coop_planners", [] { return std::make_unique<E2CoopPlanner>(); },
                // Its OMPL face: the swarm closed loop on swarm scenarios, the single-robot mode
                // on 2-D RealVector and SE2 problems (e2coop/ompl/e2coop_ompl_planner.hpp), around the
                // configured E2CoopPlanner (which declares every parameter of both).
                [](const std::shared_ptr<ompl::base::SpaceInformation>& si, const std::string& name,
                   std::unique_ptr<LocalPlanner> local) -> std::shared_ptr<ompl::base::Planner> {
                  return std::make_shared<omplx::E2CoopOmplPlanner>(si, name, std::move(local));
                }});
}

}  // namespace e2coop::plugins
