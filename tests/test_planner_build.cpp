// One way to build a planner: every parameter a planner type lists (plannerParameters, what
// `e2coop planners` prints) is accepted by a configuration file and by `--set planner.KEY=VALUE`,
// for the LocalPlanner that `run` and `campaign` fly (instantiate) and for the OMPL planner that
// `bench` flies (instantiateOmpl), with the same one-line errors; and `--field-at` snapshots are the
// field the planner itself plans in.
#include <gtest/gtest.h>

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "e2coop/errors.hpp"
#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/ompl/swarm_space.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/planners/e2coop_planner.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "../app/output.hpp"  // framework/app (compiled into this test)

namespace e2coop {
namespace {

const std::string kSource = E2COOP_SOURCE_DIR;
const std::string kFront = kSource + "/benchmarks/scenarios/obstacle_in_front.yaml";

const PlannerRegistry& registry() {
  static PlannerRegistry r;
  static PluginLoader loader;
  if (r.names().empty()) loader.loadAll({"e2coop_planners", "e2coop_baselines", "e2coop_ompl"}, r);
  return r;
}

const ompl::base::SpaceInformationPtr& swarmSpace() {
  static const Scenario scenario = loadScenario(kFront);
  static const auto setup = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    return omplx::makeSwarmSetup(scenario);
  }();
  return setup->getSpaceInformation();
}

std::string text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// A value inside the spec's range, other than its default where the range allows.
double otherValue(const ParamSpec& spec) {
  if (!(spec.max > spec.min)) return spec.default_value;
  if (spec.integer) return spec.default_value < spec.max ? spec.default_value + 1 : spec.default_value - 1;
  return 0.5 * (spec.min + spec.max);
}

double omplValue(const ompl::base::PlannerPtr& planner, const std::string& key) {
  std::string value;
  EXPECT_TRUE(planner->params().getParam(key, value)) << key;
  return std::stod(value);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlannerBuild, AConfigWithAnOmplFaceParameterIsAcceptedByTheRunAndBenchPaths) {
  const PlannerConfig config = parsePlannerConfig(
      "planner_configs: {E2Coop: {type: e2coop/E2Coop, avoid_steps: 6, step_fraction: 0.02}}\n",
      "face.yaml");
  const auto local = instantiate(config, "E2Coop", registry());  // run, campaign
  EXPECT_EQ(local->getParam("avoid_steps"), 6.0);
  EXPECT_EQ(local->getParam("step_fraction"), 0.02);
  const auto planner = omplx::instantiateOmpl(config, "E2Coop", registry(), swarmSpace());  // bench
  EXPECT_EQ(omplValue(planner, "avoid_steps"), 6.0);
  EXPECT_NEAR(omplValue(planner, "step_fraction"), 0.02, 1e-9);
}

TEST(PlannerBuild, SetPlannerOverridesAnOmplFaceParameterOnBothPaths) {
  const PlannerConfig config =
      parsePlannerConfig("planner_configs: {E2Coop: {type: e2coop/E2Coop, avoid_steps: 6}}\n", "x.yaml");
  const std::vector<std::pair<std::string, double>> set = {{"avoid_steps", 9}, {"rays", 12}};
  EXPECT_EQ(instantiate(config, "E2Coop", registry(), set)->getParam("avoid_steps"), 9.0);
  const auto planner = omplx::instantiateOmpl(config, "E2Coop", registry(), swarmSpace(), set);
  EXPECT_EQ(omplValue(planner, "avoid_steps"), 9.0);
  EXPECT_EQ(omplValue(planner, "rays"), 12.0);
}

TEST(PlannerBuild, EveryListedParameterOfEveryTypeIsSettableThroughAConfig) {
  for (const auto& [type_name, declared] : registry().types()) {
    const PlannerType& type = registry().get(type_name);
    if (!type.swarm) continue;  // ordinary OMPL problems only: tests/test_ompl_citizen.cpp
    const std::vector<ParamSpec> specs = plannerParameters(type);
    ASSERT_FALSE(specs.empty()) << type_name;
    std::string yaml = "planner_configs:\n  P:\n    type: " + type_name + "\n";
    for (const ParamSpec& spec : specs) yaml += "    " + spec.name + ": " + text(otherValue(spec)) + "\n";
    const PlannerConfig config = parsePlannerConfig(yaml, "all.yaml");
    const auto local = instantiate(config, "P", registry());
    const auto planner = omplx::instantiateOmpl(config, "P", registry(), swarmSpace());
    for (const ParamSpec& spec : specs) {
      const double v = otherValue(spec);
      EXPECT_EQ(local->getParam(spec.name), v) << type_name << " " << spec.name;
      // OMPL's ParamSet reports values as text of about six significant digits.
      EXPECT_NEAR(omplValue(planner, spec.name), v, 2e-6 * std::max(1.0, std::abs(v)))
          << type_name << " " << spec.name;
    }
    // And OMPL's params() declare nothing else but "seed".
    std::vector<std::string> names;
    planner->params().getParamNames(names);
    EXPECT_EQ(names.size(), specs.size() + 1) << type_name;
  }
}

TEST(PlannerBuild, E2CoopListsItsOmplFaceParameters) {
  const auto specs = plannerParameters(registry().get("e2coop/E2Coop"));
  for (const char* name : {"lambda1", "continuous_field", "avoid_steps", "rays", "step_fraction"}) {
    EXPECT_TRUE(std::any_of(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == name; }))
        << name;
  }
}

TEST(PlannerBuild, BothPathsReportTheSameOneLineErrors) {
  const PlannerConfig misspelt = parsePlannerConfig(
      "planner_configs: {E2Coop: {type: e2coop/E2Coop, avoid_stepz: 6}}\n", "bad.yaml");
  const std::string unknown =
      "bad.yaml: planner_configs.E2Coop.avoid_stepz: unknown parameter (did you mean 'avoid_steps'?)";
  EXPECT_NE(errorOf([&] { instantiate(misspelt, "E2Coop", registry()); }).find(unknown), std::string::npos)
      << errorOf([&] { instantiate(misspelt, "E2Coop", registry()); });
  EXPECT_NE(errorOf([&] { omplx::instantiateOmpl(misspelt, "E2Coop", registry(), swarmSpace()); })
                .find(unknown),
            std::string::npos);

  const PlannerConfig range = parsePlannerConfig(
      "planner_configs: {E2Coop: {type: e2coop/E2Coop, lambda1: 2}}\n", "range.yaml");
  const std::string rejected = "range.yaml: planner_configs.E2Coop.lambda1: value 2 rejected (range [0, 1])";
  EXPECT_NE(errorOf([&] { instantiate(range, "E2Coop", registry()); }).find(rejected), std::string::npos)
      << errorOf([&] { instantiate(range, "E2Coop", registry()); });
  EXPECT_NE(errorOf([&] { omplx::instantiateOmpl(range, "E2Coop", registry(), swarmSpace()); }).find(rejected),
            std::string::npos);

  const PlannerConfig ok =
      parsePlannerConfig("planner_configs: {E2Coop: {type: e2coop/E2Coop}}\n", "ok.yaml");
  const std::string set_error = errorOf([&] { instantiate(ok, "E2Coop", registry(), {{"rays", 2.5}}); });
  EXPECT_NE(set_error.find("--set: planner.rays: value 2.5 rejected (range ["), std::string::npos) << set_error;
  EXPECT_EQ(set_error.find('\n'), std::string::npos);
}

TEST(PlannerBuild, TheCommandAcceptsAnOmplFaceParameterInAConfigAndBySet) {
  const std::string dir = (std::filesystem::temp_directory_path() / "e2coop_planner_build").string();
  std::filesystem::create_directories(dir);
  const std::string config = dir + "/face.yaml";
  std::ofstream(config) << "planner_configs: {E2Coop: {type: e2coop/E2Coop, avoid_steps: 6}}\n";
  const std::string binary = std::string(E2COOP_BINARY_DIR) + "/bin/e2coop";
  const std::string run = binary + " run " + kSource + "/benchmarks/scenarios/demo_single.yaml --planner E2Coop --config " +
                          config + " --set planner.step_fraction=0.02 --json > /dev/null";
  EXPECT_EQ(std::system(run.c_str()), 0) << run;
  std::filesystem::remove_all(dir);
}

// ----- field snapshots --------------------------------------------------------------------------

TEST(FieldSnapshot, IsTheFieldThePlannerPlansInWithItsOwnParameters) {
  const Scenario scenario = loadScenario(kFront);
  E2CoopPlanner planner;
  planner.setParam("continuous_field", 0);  // the paper's step at R_o (not the default)
  planner.setParam("obstacle_range", 50);
  planner.setParam("leader_plateau_ratio", 0.3);
  Simulator simulator(scenario, planner, 1);
  while (simulator.lastView().obstacles.empty() && simulator.step()) {
  }
  ASSERT_FALSE(simulator.lastView().obstacles.empty());
  for (int k = 0; k < 3; ++k) simulator.step();
  const cli::FieldSnapshot snap = cli::fieldSnapshot(simulator, scenario, planner);

  SwarmView view = simulator.lastView();
  view.members = simulator.members();
  const EnvironmentField own = planner.core().fieldFor(view);
  // Built here by hand from the same parameters (E2Coop's defaults for the others).
  FieldParams by_hand;
  by_hand.d_obs = scenario.safety.d_obs;
  by_hand.uav_radius = scenario.swarm.uav_radius;  // part of the forbidden radius d_obs + r + r_uav
  by_hand.obstacle_range = 50;
  by_hand.leader_plateau = 1.0;
  by_hand.leader_plateau_ratio = 0.3;
  by_hand.leader_advance_factor = 1.0;
  by_hand.swarm_range_factor = 1.5;
  by_hand.continuous = false;
  const EnvironmentField expected =
      EnvironmentField::fromSwarm(view.members, scenario.swarm.destination, view.obstacles, by_hand);
  // The field a planner without its own gets (run's fallback): the defaults with the scenario's
  // D_obs and body radius, so what tells them apart is the planner's own parameters.
  FieldParams defaults;
  defaults.d_obs = scenario.safety.d_obs;
  defaults.uav_radius = scenario.swarm.uav_radius;
  const EnvironmentField default_field =
      EnvironmentField::fromSwarm(view.members, scenario.swarm.destination, view.obstacles, defaults);

  const Vec2 obstacle = view.obstacles.front().position;
  bool differs_from_default = false;
  for (const Vec2& offset : {Vec2(0, 0), Vec2(20, 5), Vec2(-30, 10), Vec2(49.5, 0), Vec2(0, -60)}) {
    const Vec2 q = obstacle + offset;
    EXPECT_EQ(snap.field.value(q), own.value(q)) << offset.transpose();
    EXPECT_EQ(snap.field.value(q), expected.value(q)) << offset.transpose();
    differs_from_default = differs_from_default || snap.field.value(q) != default_field.value(q);
  }
  for (const auto& m : view.members) EXPECT_EQ(snap.field.value(m.position), own.value(m.position));
  EXPECT_TRUE(differs_from_default);
  EXPECT_EQ(snap.field.leader(), own.leader());
  EXPECT_EQ(snap.obstacles.size(), view.obstacles.size());
}

TEST(FieldSnapshot, APlannerWithoutAFieldGetsTheDefaultField) {
  const Scenario scenario = loadScenario(kFront);
  const PlannerConfig config =
      parsePlannerConfig("planner_configs: {PPSO: {type: baselines/PPSO}}\n", "p.yaml");
  const auto planner = instantiate(config, "PPSO", registry());
  Simulator simulator(scenario, *planner, 1);
  EXPECT_FALSE(planner->fieldAt(simulator.lastView()).has_value());
  const cli::FieldSnapshot snap = cli::fieldSnapshot(simulator, scenario, *planner);
  // The fallback: the defaults with the scenario's D_obs and body radius (the forbidden radius is
  // d_obs + obstacle radius + uav radius).
  FieldParams defaults;
  defaults.d_obs = scenario.safety.d_obs;
  defaults.uav_radius = scenario.swarm.uav_radius;
  const EnvironmentField expected = EnvironmentField::fromSwarm(
      simulator.members(), scenario.swarm.destination, simulator.lastView().obstacles, defaults);
  const Vec2 q = simulator.members().front().position + Vec2(3, 4);
  EXPECT_EQ(snap.field.value(q), expected.value(q));
}

}  // namespace
}  // namespace e2coop
