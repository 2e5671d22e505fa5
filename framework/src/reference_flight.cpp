#include "e2coop/reference_flight.hpp"

#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "e2coop/local_planner.hpp"
#include "e2coop/scenario_schema.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace {

/// A planner for flights in which no member ever avoids: asked to plan, it is a bug.
class NoPlanner final : public LocalPlanner {
 public:
  const std::vector<ParamSpec>& paramSpecs() const override {
    static const std::vector<ParamSpec> none;
    return none;
  }
  void setParam(const std::string& name, double) override {
    throw std::invalid_argument("unknown parameter '" + name + "'");
  }
  double getParam(const std::string& name) const override {
    throw std::invalid_argument("unknown parameter '" + name + "'");
  }
  void reset(const PlanningContext&, std::uint64_t) override {}
  void plan(const SwarmView&, std::vector<Arc>&) override {
    throw std::logic_error("the reference flight asked a planner to avoid: it has nothing to avoid");
  }
};

void put(std::ostream& os, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  os << buf;
}

void putField(std::ostream& os, const ScenarioField& field) {
  if (const auto* s = std::get_if<std::string*>(&field)) {
    os << '"' << **s << '"';
  } else if (const auto* i = std::get_if<int*>(&field)) {
    os << **i;
  } else if (const auto* d = std::get_if<double*>(&field)) {
    put(os, **d);
  } else if (const auto* v = std::get_if<Vec2*>(&field)) {
    put(os, (*v)->x());
    os << ',';
    put(os, (*v)->y());
  } else if (const auto* v3 = std::get_if<Eigen::Vector3d*>(&field)) {
    for (int k = 0; k < 3; ++k) {
      put(os, (**v3)(k));
      os << ',';
    }
  } else if (const auto* list = std::get_if<std::vector<Vec2>*>(&field)) {
    for (const Vec2& p : **list) {
      put(os, p.x());
      os << ',';
      put(os, p.y());
      os << ';';
    }
  }
}

}  // namespace

Scenario referenceScenario(const Scenario& scenario) {
  Scenario s = scenario;
  s.obstacles.clear();
  s.static_obstacles.clear();
  return s;
}

std::string canonicalScenarioText(const Scenario& scenario) {
  Scenario s = scenario;  // the schema's accessors take a mutable scenario
  std::ostringstream os;
  for (const ScenarioKeySpec& key : scenarioSchema()) {
    if (!key.field || key.isSection() || key.path == "name") continue;
    const bool listed = key.path.find("[i]") != std::string::npos;
    std::size_t entries = 1;
    if (key.path.rfind("obstacles[i].", 0) == 0) entries = s.obstacles.size();
    if (key.path.rfind("static_obstacles[i].", 0) == 0) entries = s.static_obstacles.size();
    for (std::size_t i = 0; i < (listed ? entries : 1); ++i) {
      os << key.path << '#' << i << '=';
      putField(os, key.field(s, i));
      os << '\n';
    }
  }
  // Converted by the loader, outside the schema's fields.
  for (const auto& b : s.static_obstacles) os << "building shape=" << int(b.shape) << '\n';
  for (const auto& o : s.obstacles) os << "obstacle shape=" << int(o.shape) << '\n';
  if (!s.swarm.member_altitudes.empty()) {
    os << "swarm.member_altitudes=";
    for (double z : s.swarm.member_altitudes) {
      put(os, z);
      os << ';';
    }
    os << '\n';
  }
  return os.str();
}

const ReferenceFlight& referenceFlight(const Scenario& scenario, std::uint64_t seed) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<ReferenceFlight>> cache;
  const Scenario reference = referenceScenario(scenario);
  const std::string key = canonicalScenarioText(reference) + "seed=" + std::to_string(seed);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return *it->second;
  }
  NoPlanner planner;
  Simulator simulator(reference, planner, seed);
  simulator.setReferenceEnergy(false);  // the reference of the reference is itself
  DiscardSamples discard;               // only its energies and time are wanted
  simulator.streamSamplesTo(&discard);
  const Flight flight = simulator.run();
  auto r = std::make_unique<ReferenceFlight>();
  r->flight_energy = flight.metrics.flight_energy;
  for (const auto& u : flight.metrics.uavs) r->uav_flight_energy.push_back(u.flight_energy);
  r->flight_time = flight.metrics.flight_time;
  r->reached_goal = flight.metrics.reached_goal;
  const std::lock_guard<std::mutex> lock(mutex);
  return *cache.emplace(key, std::move(r)).first->second;
}

}  // namespace e2coop
