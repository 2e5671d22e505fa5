// Registration of the "e2coop_baselines" module: the paper's two baselines.
#include "e2coop/planners/ffpso.hpp"
#include "e2coop/planners/ppso.hpp"
#include "e2coop/registry.hpp"

namespace e2coop::plugins {

void registerBaselines(PlannerRegistry& registry) {
  registry.add<CorePlanner<FFPSO>>(
      "baselines/FFPSO",
      "FFPSO (Parker et al. 2019): PSO toward the goal with a repulsive force field in the update",
      "e2coop_baselines");
  registry.add<CorePlanner<PPSO>>(
      "baselines/PPSO",
      "PPSO (Cai & Yang 2014): PSO on a potential field with a smoothing term",
      "e2coop_baselines");
}

}  // namespace e2coop::plugins
