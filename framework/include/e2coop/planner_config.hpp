#pragma once
// The planner configuration file (INTERFACES.md, "Planner configuration"), in the manner of
// MoveIt's ompl_planning.yaml: named configurations of registered planner types.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "e2coop/local_planner.hpp"
#include "e2coop/registry.hpp"

namespace e2coop {

struct PlannerConfigEntry {
  std::string name;  ///< the configuration's name, what `--planner` selects
  std::string type;  ///< a registered planner type, "module/Planner"
  std::vector<std::pair<std::string, double>> params;  ///< in file order
};

struct PlannerConfig {
  std::string file;
  std::vector<std::string> plugins;  ///< modules to load; empty means all found
  std::vector<PlannerConfigEntry> planners;

  /// Throws InputError naming the file and the known configurations.
  const PlannerConfigEntry& find(const std::string& name) const;
};

/// Loads and checks the file's structure. Types and parameter names are checked by instantiate()
/// (they depend on the loaded modules). Throws InputError.
PlannerConfig loadPlannerConfig(const std::string& path);
PlannerConfig parsePlannerConfig(const std::string& yaml, const std::string& file);

/// Creates the configuration `name`, applies its parameters then `overrides` (from
/// `--set planner.KEY=VALUE`). Throws InputError for an unknown type, parameter or bad value.
std::unique_ptr<LocalPlanner> instantiate(
    const PlannerConfig& config, const std::string& name, const PlannerRegistry& registry,
    const std::vector<std::pair<std::string, double>>& overrides = {});

}  // namespace e2coop
