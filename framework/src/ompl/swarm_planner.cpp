#include "e2coop/ompl/swarm_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <cstdio>

#include "e2coop/errors.hpp"
#include "e2coop/ompl/swarm_space.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop::omplx {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The scenario flown from a start state: members where the state puts them (the formation slots
/// are their offsets from that start), all with member 0's heading.
Scenario scenarioFrom(const SwarmSpaceInformation& si, const ob::State* start) {
  Scenario s = si.scenario();
  const auto n = si.getStateSpace()->as<SwarmStateSpace>()->members();
  s.swarm.formation = "members";
  s.swarm.members.clear();
  for (std::size_t i = 0; i < n; ++i) s.swarm.members.push_back(SwarmStateSpace::member(start, i).position);
  s.swarm.count = int(n);
  s.swarm.heading = SwarmStateSpace::member(start, 0).heading;
  return s;
}

}  // namespace

SwarmPlanner::SwarmPlanner(const ob::SpaceInformationPtr& si, std::unique_ptr<LocalPlanner> local,
                           const std::string& name, const std::string& type)
    : ob::Planner(si, name), local_(std::move(local)), type_(type) {
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  for (const ParamSpec& spec : local_->paramSpecs()) {
    LocalPlanner* local_planner = local_.get();
    // Out-of-range values are reported to OMPL as a failed setParam (it catches
    // std::invalid_argument), not thrown past it.
    auto set = [local_planner, spec](double v) {
      try {
        local_planner->setParam(spec.name, v);
      } catch (const std::exception& e) {
        throw std::invalid_argument(e.what());
      }
    };
    auto get = [local_planner, spec] { return local_planner->getParam(spec.name); };
    if (spec.integer) {
      params().declareParam<int>(
          spec.name, [set](int v) { set(double(v)); },
          [get] { return static_cast<int>(std::lround(get())); });
    } else {
      params().declareParam<double>(spec.name, set, get);
    }
    params()[spec.name].setRangeSuggestion(spec.rangeString());
  }
  params().declareParam<unsigned long>(
      "seed", [this](unsigned long s) { seed_ = s; }, [this] { return seed_; });
  addPlannerProgressProperty("turning energy so far REAL", [this] { return number(progress_energy_); });
  addPlannerProgressProperty("distance to destination REAL",
                             [this] { return number(progress_distance_); });
}

ob::PlannerStatus SwarmPlanner::solveOrdinary(const ob::PlannerTerminationCondition&) {
  OMPL_ERROR("%s: this planner flies swarm scenarios (an e2coop SwarmSpaceInformation)",
             getName().c_str());
  return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
}

ob::PlannerStatus SwarmPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const auto swarm = std::dynamic_pointer_cast<SwarmSpaceInformation>(si_);
  if (!swarm) return solveOrdinary(ptc);
  const ob::State* start = pis_.nextStart();
  if (start == nullptr || !swarm->startValid(start)) return ob::PlannerStatus::INVALID_START;

  const Scenario scenario = scenarioFrom(*swarm, start);
  Simulator sim(scenario, *local_, seed_);
  auto path = std::make_shared<og::PathGeometric>(si_);
  auto record = [&] {
    ob::State* s = si_->allocState();
    for (std::size_t i = 0; i < sim.members().size(); ++i)
      SwarmStateSpace::setMember(s, i, sim.members()[i].position, sim.members()[i].heading);
    path->append(s);
    si_->freeState(s);
    progress_energy_ = sim.turningEnergy();
    progress_distance_ = sim.distanceToGoal();
  };
  record();
  bool stopped = false;
  try {
    while (!sim.finished()) {
      if (ptc) {
        stopped = true;
        break;
      }
      sim.step();
      record();
    }
  } catch (const std::exception& e) {
    OMPL_ERROR("%s: the local planner failed: %s", getName().c_str(), e.what());
    return ob::PlannerStatus::CRASH;
  }
  const Flight flight = sim.finish(getName(), type_);
  metrics_ = flight.metrics;
  const bool reached = flight.metrics.reached_goal;
  pdef_->addSolutionPath(path, !reached, reached ? 0.0 : sim.distanceToGoal(), getName());
  if (reached) return ob::PlannerStatus::EXACT_SOLUTION;
  return stopped ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

void SwarmPlanner::clear() {
  ob::Planner::clear();
  metrics_.reset();
  progress_energy_ = 0.0;
  progress_distance_ = 0.0;
}

void SwarmPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!metrics_) return;
  const auto& fields = scalarMetricFields();
  const auto values = scalarMetricValues(*metrics_);
  for (std::size_t i = 0; i < fields.size(); ++i)
    data.properties[fields[i].name + " " + fields[i].type] = values[i];
}

ob::PlannerAllocator plannerAllocator(const PlannerType& type, const std::string& name) {
  if (type.ompl) return [alloc = type.ompl, name](const ob::SpaceInformationPtr& si) { return alloc(si, name); };
  return [create = type.create, type_name = type.name, name](const ob::SpaceInformationPtr& si) {
    return std::make_shared<SwarmPlanner>(si, create(), name, type_name);
  };
}

ob::PlannerPtr instantiateOmpl(const PlannerConfig& config, const std::string& name,
                               const PlannerRegistry& registry, const ob::SpaceInformationPtr& si) {
  const PlannerConfigEntry& entry = config.find(name);
  const std::string base = "planner_configs." + name;
  if (!registry.has(entry.type)) {
    try {
      registry.get(entry.type);
    } catch (const std::invalid_argument& e) {
      throw InputError(config.file, base + ".type", e.what());
    }
  }
  ob::PlannerPtr planner = plannerAllocator(registry.get(entry.type), name)(si);
  for (const auto& [key, value] : entry.params) {
    if (!planner->params().hasParam(key)) {
      std::vector<std::string> names;
      planner->params().getParamNames(names);
      const std::string hint = nearestName(key, names);
      throw InputError(config.file, base + "." + key,
                       "unknown parameter" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
    if (!planner->params().setParam(key, number(value))) {
      throw InputError(config.file, base + "." + key,
                       "value " + number(value) + " rejected (range " +
                           planner->params()[key].getRangeSuggestion() + ")");
    }
  }
  return planner;
}

}  // namespace e2coop::omplx
