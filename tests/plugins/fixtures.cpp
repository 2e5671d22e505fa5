// Deliberately broken modules for the loader tests. One source, one macro per variant.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "e2coop/local_planner.hpp"
#include "e2coop/plugin.hpp"
#include "e2coop/planners/e2coop.hpp"

namespace {

[[maybe_unused]] void registerClash(e2coop::PlannerRegistry& r) {
  // A fresh type first, then one the real e2coop_planners module owns: nothing may be registered.
  r.add<e2coop::CorePlanner<e2coop::E2Coop>>("fixture/Fresh", "fixture", "fixture_clash");
  r.add<e2coop::CorePlanner<e2coop::E2Coop>>("e2coop/E2Coop", "fixture", "fixture_clash");
}

[[maybe_unused]] void registerThrows(e2coop::PlannerRegistry&) {
  throw std::runtime_error("fixture refuses to register");
}

[[maybe_unused]] void registerNothing(e2coop::PlannerRegistry&) {}

/// Planners that fail in plan() in each way the framework must contain: by throwing, by crashing
/// the process, by never returning.
enum class Fault { Throws, Segfaults, Hangs };

template <Fault kFault>
struct FaultyCore {
  struct Params {
    double unused;
  };
  static const e2coop::ParamTable<Params>& parameters() {
    static const e2coop::ParamTable<Params> table =
        e2coop::ParamTable<Params>().add("unused", &Params::unused, 0.0, 0.0, 1.0, "nothing");
    return table;
  }
  void configure(const Params&) {}
  void reset(const e2coop::PlanningContext&, std::uint64_t) {}
  void plan(const e2coop::SwarmView&, std::vector<e2coop::Arc>&) {
    if constexpr (kFault == Fault::Throws) throw std::runtime_error("fixture planner always fails");
    if constexpr (kFault == Fault::Segfaults) std::raise(SIGSEGV);
    if constexpr (kFault == Fault::Hangs)
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
};

[[maybe_unused]] void registerFaultyPlanners(e2coop::PlannerRegistry& r) {
  r.add<e2coop::CorePlanner<FaultyCore<Fault::Throws>>>("fixture/Throws", "always throws",
                                                        "fixture_faulty_planners");
  r.add<e2coop::CorePlanner<FaultyCore<Fault::Segfaults>>>(
      "fixture/Segfaults", "raises SIGSEGV in its first plan()", "fixture_faulty_planners");
  r.add<e2coop::CorePlanner<FaultyCore<Fault::Hangs>>>(
      "fixture/Hangs", "never returns from its first plan()", "fixture_faulty_planners");
}

}  // namespace

#if defined(FIXTURE_CLASH)
E2COOP_PLUGIN("fixture_clash", registerClash)
#elif defined(FIXTURE_THROWS)
E2COOP_PLUGIN("fixture_throws", registerThrows)
#elif defined(FIXTURE_OLD_API)
extern "C" __attribute__((visibility("default"))) const e2coop::PluginInfo* e2coop_plugin() {
  static const e2coop::PluginInfo info{e2coop::kPluginApiVersion + 41, "fixture_old_api",
                                       registerNothing};
  return &info;
}
#elif defined(FIXTURE_FAULTY_PLANNERS)
E2COOP_PLUGIN("fixture_faulty_planners", registerFaultyPlanners)
#elif defined(FIXTURE_MARKER)
// A library with no manifest: its constructor leaves a mark, so a test can tell it was opened.
__attribute__((constructor)) static void leaveMarker() {
  if (const char* marker = std::getenv("E2COOP_FIXTURE_MARKER")) std::ofstream(marker) << "opened\n";
}
E2COOP_PLUGIN("fixture_marker", registerNothing)
#elif defined(FIXTURE_NO_ENTRY)
extern "C" __attribute__((visibility("default"))) int not_the_entry_point() { return 0; }
#endif
