#pragma once
// Writing a planner module. A module is a shared library that exports one C entry point,
// `e2coop_plugin`, returning its PluginInfo; the host checks the API version, then lets the module
// register its planner types into the host's registry.
//
//   #include "e2coop/plugin.hpp"
//   static void registerPlanners(e2coop::PlannerRegistry& r) {
//     r.add<e2coop::CorePlanner<MyCore>>("mine/MyPlanner", "one line", "my_module");
//   }
//   E2COOP_PLUGIN("my_module", registerPlanners)

#include "e2coop/registry.hpp"

namespace e2coop {

/// Bumped whenever PluginInfo, PlannerRegistry, LocalPlanner or the plain types change in a way a
/// module built against the old headers could not survive.
// 2: PlannerType::ompl and ::deterministic. 3: PlannerType::ompl takes the configured LocalPlanner,
// LocalPlanner::fieldAt, PlanningContext::world is a StaticWorldQuery.
constexpr int kPluginApiVersion = 3;

struct PluginInfo {
  int api_version;                              ///< kPluginApiVersion the module was built with
  const char* name;                             ///< module name, as `plugins:` lists it
  void (*register_planners)(PlannerRegistry&);  ///< adds the module's planner types
};

}  // namespace e2coop

/// The entry point's name, looked up by the loader.
#define E2COOP_PLUGIN_ENTRY "e2coop_plugin"

#define E2COOP_PLUGIN(module_name, register_function)                                   \
  extern "C" __attribute__((visibility("default"))) const ::e2coop::PluginInfo*          \
  e2coop_plugin() {                                                                    \
    static const ::e2coop::PluginInfo info{::e2coop::kPluginApiVersion, module_name,    \
                                           register_function};                          \
    return &info;                                                                       \
  }
