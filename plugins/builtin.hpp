#pragma once
#include "e2coop/registry.hpp"

namespace e2coop::plugins {

/// Registers every module linked into the executable (until they are loaded as plugins).
void registerBuiltinPlanners(PlannerRegistry& registry);

}  // namespace e2coop::plugins
