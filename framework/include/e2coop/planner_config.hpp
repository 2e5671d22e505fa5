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
  /// The registered type of configuration `name`. Throws InputError (unknown name or type).
  const PlannerType& typeOf(const std::string& name, const PlannerRegistry& registry) const;
};

/// Loads and checks the file's structure. Types and parameter names are checked by instantiate()
/// (they depend on the loaded modules). Throws InputError.
PlannerConfig loadPlannerConfig(const std::string& path);
PlannerConfig parsePlannerConfig(const std::string& yaml, const std::string& file);

/// The one way to build a planner, for every command and for the OMPL face
/// (omplx::instantiateOmpl wraps the planner this returns): creates the configuration `name`
/// (PlannerType::create), applies its parameters in file order, then `overrides` (from
/// `--set planner.KEY=VALUE`). Every parameter the type declares is accepted, whichever face will
/// fly the planner (the LocalPlanner in the Simulator for `run` and `campaign`, the OMPL planner
/// for `bench`): the type's paramSpecs() are its whole list (registry.hpp). Throws InputError,
/// one line each:
///   FILE: planner_configs.NAME.type: unknown planner type 'x' (did you mean ...)
///   FILE: planner_configs.NAME.KEY: unknown parameter (did you mean 'k'?)
///   FILE: planner_configs.NAME.KEY: value V rejected (range [MIN, MAX])
///   --set: planner.KEY: ... (the same for an override)
///   FILE: planner_configs.NAME.type: a planner that flies swarm scenarios (for a type that plans
///   ordinary OMPL problems only, PlannerType::swarm false, unless `for_swarm` is false)
std::unique_ptr<LocalPlanner> instantiate(
    const PlannerConfig& config, const std::string& name, const PlannerRegistry& registry,
    const std::vector<std::pair<std::string, double>>& overrides = {}, bool for_swarm = true);

/// A planner type as the registry names it: MoveIt's and OMPL's C++ spellings of OMPL's geometric
/// planners ("geometric::RRTstar", "ompl::geometric::RRTstar") are "ompl/RRTstar"; others as given.
std::string canonicalPlannerType(const std::string& type);

/// `--set KEY=VALUE` arguments, as `e2coop run` and `e2coop bench` take them: KEY planner.NAME goes
/// to the planner (its VALUE a finite number), any other KEY to the scenario (the loader checks
/// it). Throws InputError, one line:
///   COMMAND: --set: expected KEY=VALUE, got 'x'
///   --set: planner.NAME: a finite number, got 'x'
struct SetArguments {
  std::vector<std::string> scenario;                         ///< KEY=VALUE, in the given order
  std::vector<std::pair<std::string, double>> planner;       ///< (NAME, value), in the given order
};
SetArguments splitSetArguments(const std::string& command,
                               const std::vector<std::string>& assignments);

}  // namespace e2coop
