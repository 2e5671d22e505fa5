#include "builtin.hpp"

namespace e2coop::plugins {

void registerE2CoopPlanners(PlannerRegistry& registry);

void registerBuiltinPlanners(PlannerRegistry& registry) {
  if (!registry.has("e2coop/E2Coop")) registerE2CoopPlanners(registry);
}

}  // namespace e2coop::plugins
