// Module "e2coop_baselines": FFPSO and PPSO.
#include "e2coop/plugin.hpp"

namespace e2coop::plugins {
void registerBaselines(PlannerRegistry& registry);
}  // namespace e2coop::plugins

E2COOP_PLUGIN("e2coop_baselines", e2coop::plugins::registerBaselines)
