#pragma once
// Planner types by name ("e2coop/E2Coop", "baselines/FFPSO", ...). Modules register into it; the
// command and the benchmark create planners from it.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "e2coop/local_planner.hpp"

namespace ompl::base {
class Planner;
class SpaceInformation;
}  // namespace ompl::base

namespace e2coop {

struct PlannerType {
  std::string name;         ///< "module/Planner"
  std::string description;  ///< one line
  std::string module;       ///< the module that registered it
  /// A planner with its default parameters. Its paramSpecs() are every parameter the type accepts,
  /// in every face: what `e2coop planners` lists (plannerParameters()), what a configuration file
  /// and `--set planner.KEY=VALUE` may set (instantiate(), planner_config.hpp), and what its OMPL
  /// planner declares on params().
  std::function<std::unique_ptr<LocalPlanner>()> create;
  /// Optional: the OMPL planner for this type, named `name`, around `local` (a planner from
  /// create(), already configured). It declares no parameter of its own but SwarmPlanner's "seed":
  /// the parameters are local's. Empty means the framework's SwarmPlanner around `local`
  /// (omplx::plannerFor).
  std::function<std::shared_ptr<ompl::base::Planner>(
      const std::shared_ptr<ompl::base::SpaceInformation>&, const std::string& name,
      std::unique_ptr<LocalPlanner> local)>
      ompl;
  /// Same seed, same flight, bit for bit. False for planners that work under a wall-clock budget
  /// (OMPL's, replanning): the conformance suite then checks determinism of nothing but the rest.
  bool deterministic = true;
  /// Flies swarm scenarios (run, bench, campaign; the closed loop). False for a type that plans
  /// ordinary OMPL problems only (OMPL's planners left out of the closed loop).
  bool swarm = true;
};

/// Every parameter `type` accepts (name, default, range, meaning), in declaration order: the
/// listing of `e2coop planners`.
std::vector<ParamSpec> plannerParameters(const PlannerType& type);

class PlannerRegistry {
 public:
  /// Throws std::invalid_argument when `type.name` is already taken.
  void add(PlannerType type);
  template <class Planner>
  void add(const std::string& name, const std::string& description, const std::string& module) {
    add({name, description, module, [] { return std::make_unique<Planner>(); }, {}});
  }
  /// Declares a type whose module is not open yet (read from the module's manifest): `declared`
  /// carries the name, description and module; `open` opens the module and returns the type as the
  /// module registered it (an object that outlives the registry). get(name) and the declared
  /// entry's create() call `open` the first time they are needed (a PluginError from it propagates,
  /// and the next call tries again); types() lists the declaration, whose create() forwards.
  /// Throws std::invalid_argument when the name is already taken.
  void declare(PlannerType declared, std::function<const PlannerType&()> open);
  /// True when `name` was declared and its module has not been opened through this registry yet.
  bool isPending(const std::string& name) const;
  bool has(const std::string& name) const { return types_.count(name) != 0; }
  /// Throws std::invalid_argument naming the known types when `name` is unknown; for a declared
  /// type, opens its module first (PluginError when it cannot be) and returns the module's entry.
  const PlannerType& get(const std::string& name) const;
  std::vector<std::string> names() const;
  const std::map<std::string, PlannerType>& types() const { return types_; }

  /// The process-wide registry that modules register into.
  static PlannerRegistry& global();

 private:
  struct Pending;
  std::map<std::string, PlannerType> types_;
  std::map<std::string, std::shared_ptr<Pending>> pending_;  ///< declared types, by name
};

}  // namespace e2coop
