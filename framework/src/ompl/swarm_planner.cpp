#include "e2coop/ompl/swarm_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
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

/// The scenario flown from a start: members at `positions` (the formation slots are their offsets
/// from that start), all with `heading`.
Scenario scenarioFrom(const SwarmSpaceInformation& si, const std::vector<Vec2>& positions,
                      double heading) {
  Scenario s = si.scenario();
  s.swarm.formation = "members";
  s.swarm.members = positions;
  s.swarm.count = int(positions.size());
  s.swarm.heading = heading;
  return s;
}

/// Flies `scenario` with `local` until it is finished or `stop` says so; on_step sees every state.
Flight fly(const Scenario& scenario, LocalPlanner& local, unsigned long seed, const std::string& name,
           const std::string& type, const std::function<bool()>& stop,
           const std::function<void(const Simulator&)>& on_step, bool& stopped) {
  Simulator sim(scenario, local, seed);
  DiscardSamples discard;  // the path is made from on_step's states; the samples are not needed
  sim.streamSamplesTo(&discard);
  on_step(sim);
  while (!sim.finished()) {
    if (stop()) {
      stopped = true;
      break;
    }
    sim.step();
    on_step(sim);
  }
  return sim.finish(name, type);
}

void addHex(std::string& line, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, line.empty() ? "%a" : " %a", v);
  line += buf;
}

/// Doubles written by addHex, read back exactly.
std::vector<double> readNumbers(std::string_view text) {
  std::vector<double> v;
  std::string token;
  for (std::size_t i = 0; i < text.size();) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ') ++j;
    if (j > i) {
      token.assign(text.substr(i, j - i));
      v.push_back(std::strtod(token.c_str(), nullptr));
    }
    i = j;
  }
  return v;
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
      "seed", [this](unsigned long s) { setSeed(s); }, [this] { return seed_; });
  addPlannerProgressProperty("turning energy so far REAL", [this] { return number(progress_energy_); });
  addPlannerProgressProperty("distance to destination REAL",
                             [this] { return number(progress_distance_); });
}

std::string SwarmPlanner::ordinaryRefusal(const ob::StateSpace& space) const {
  return getName() + ": this planner flies swarm scenarios (an e2coop SwarmSpaceInformation), not a '" +
         space.getName() + "' problem";
}

void SwarmPlanner::setup() {
  ob::Planner::setup();
  const bool swarm = std::dynamic_pointer_cast<SwarmSpaceInformation>(si_) != nullptr;
  specs_.recognizedGoal = swarm ? ob::GOAL_REGION : ob::GOAL_SAMPLEABLE_REGION;
  if (!swarm) {
    const std::string why = ordinaryRefusal(*si_->getStateSpace());
    if (!why.empty()) {
      setup_ = false;
      throw ompl::Exception(why);
    }
  }
}

ob::PlannerStatus SwarmPlanner::solveOrdinary(const ob::PlannerTerminationCondition&) {
  OMPL_ERROR("%s: this planner flies swarm scenarios (an e2coop SwarmSpaceInformation)",
             getName().c_str());
  return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
}

namespace {

/// One step of the flight on the wire: "ENERGY DISTANCE x0 y0 h0 x1 y1 h1 ..." (hexadecimal).
void addStep(std::string& line, const Simulator& sim) {
  addHex(line, sim.turningEnergy());
  addHex(line, sim.distanceToGoal());
  for (const auto& m : sim.members()) {
    addHex(line, m.position.x());
    addHex(line, m.position.y());
    addHex(line, m.heading);
  }
}

/// Steps travel in batches, "STEP;STEP;...", at most this many or this old: a message per step
/// would wake the parent several hundred times a flight.
constexpr std::size_t kBatchSteps = 64;
constexpr double kBatchSeconds = 0.02;

/// A flight as a worker's request: "SEED HEADING x0 y0 x1 y1 ..." (the seed in decimal, the rest
/// hexadecimal, exact).
std::string flightRequest(unsigned long seed, double heading, const std::vector<Vec2>& positions) {
  std::string request = std::to_string(seed);
  addHex(request, heading);
  for (const Vec2& p : positions) {
    addHex(request, p.x());
    addHex(request, p.y());
  }
  return request;
}

/// The worker's side of flightRequest: flies it with `local` (the worker's copy), streams the steps
/// (progress, in batches), then the metrics; returns the end's payload, "1" when a stop request
/// ended the flight.
std::string flyRequest(const SwarmSpaceInformation& si, LocalPlanner& local, const std::string& name,
                       const std::string& type, const std::string& request, exec::Channel& channel) {
  const std::size_t space = std::min(request.find(' '), request.size());
  const unsigned long seed = std::strtoul(request.substr(0, space).c_str(), nullptr, 10);
  const std::vector<double> v = readNumbers(std::string_view(request).substr(space));
  const std::size_t n = v.empty() ? 0 : (v.size() - 1) / 2;
  if (n < 1 || v.size() != 1 + 2 * n) throw std::invalid_argument("a malformed flight request");
  std::vector<Vec2> at;
  for (std::size_t i = 0; i < n; ++i) at.emplace_back(v[1 + 2 * i], v[2 + 2 * i]);
  std::string batch;
  std::size_t steps = 0;
  auto last = std::chrono::steady_clock::now();
  auto flush = [&] {
    channel.progress(batch);
    batch.clear();
    steps = 0;
    last = std::chrono::steady_clock::now();
  };
  bool stopped = false;
  const Flight flight = fly(
      scenarioFrom(si, at, v[0]), local, seed, name, type, [] { return exec::stopRequested(); },
      [&](const Simulator& sim) {
        if (!batch.empty()) batch += ';';
        addStep(batch, sim);
        if (++steps >= kBatchSteps ||
            std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() >=
                kBatchSeconds)
          flush();
      },
      stopped);
  if (!batch.empty()) flush();
  channel.metrics(encodeMetrics(flight.metrics));
  return stopped ? "1" : "0";
}

}  // namespace

SwarmPlanner::~SwarmPlanner() = default;

std::vector<double> SwarmPlanner::localParameters() const {
  std::vector<double> values;
  for (const ParamSpec& spec : local_->paramSpecs()) values.push_back(local_->getParam(spec.name));
  return values;
}

void SwarmPlanner::addSolution(const std::shared_ptr<og::PathGeometric>& path, bool exact,
                               double difference) {
  pdef_->addSolutionPath(path, !exact, difference, getName());
  // A copy: the problem definition's path may be simplified in place (ompl::tools::Benchmark
  // does), and the planner data are the flown path.
  path_ = std::make_shared<og::PathGeometric>(*path);
  path_exact_ = exact;
}

ob::PlannerStatus SwarmPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  seed_ = fixed_seed_ ? *fixed_seed_
                      : static_cast<unsigned long>(rng_.uniformInt(0, std::numeric_limits<int>::max()));
  const auto swarm = std::dynamic_pointer_cast<SwarmSpaceInformation>(si_);
  if (!swarm) return solveOrdinary(ptc);
  const ob::State* start = pis_.nextStart();
  if (start == nullptr || !swarm->startValid(start)) return ob::PlannerStatus::INVALID_START;

  const std::size_t members = si_->getStateSpace()->as<SwarmStateSpace>()->members();
  std::vector<Vec2> positions;
  for (std::size_t i = 0; i < members; ++i) positions.push_back(SwarmStateSpace::member(start, i).position);
  const double heading = SwarmStateSpace::member(start, 0).heading;
  auto path = std::make_shared<og::PathGeometric>(si_);
  ob::State* scratch = si_->allocState();
  auto record = [&](const double* pose) {  // pose: x, y, heading per member
    for (std::size_t i = 0; i < members; ++i)
      SwarmStateSpace::setMember(scratch, i, Vec2(pose[3 * i], pose[3 * i + 1]), pose[3 * i + 2]);
    path->append(scratch);
  };

  bool stopped = false;
  double remaining = 0.0;
  std::optional<FlightMetrics> metrics;
  std::string failure;  // the local planner's exception
  if (!isolated_) {
    std::vector<double> pose(3 * members);
    try {
      const Flight flight = fly(scenarioFrom(*swarm, positions, heading), *local_, seed_, getName(),
                                type_, [&ptc] { return bool(ptc); },
                                [&](const Simulator& sim) {
                                  for (std::size_t i = 0; i < members; ++i) {
                                    pose[3 * i] = sim.members()[i].position.x();
                                    pose[3 * i + 1] = sim.members()[i].position.y();
                                    pose[3 * i + 2] = sim.members()[i].heading;
                                  }
                                  record(pose.data());
                                  progress_energy_ = sim.turningEnergy();
                                  progress_distance_ = remaining = sim.distanceToGoal();
                                },
                                stopped);
      metrics = flight.metrics;
    } catch (const std::exception& e) {
      failure = e.what();
    }
  } else {
    // A worker process flies one flight per request (flightRequest) with the local planner's
    // parameters of the moment it was forked: a worker whose parameters are no longer the
    // planner's is replaced. It streams the steps, then the metrics and the end ("1" when the
    // termination condition stopped the flight); an exception of the local planner is its error
    // message and ends the worker.
    const std::vector<double> parameters = localParameters();
    if (!worker_ || parameters.size() != worker_parameters_.size() ||
        std::memcmp(parameters.data(), worker_parameters_.data(),
                    parameters.size() * sizeof(double)) != 0) {
      worker_ = std::make_unique<exec::Worker>(
          [this, swarm](const std::string& request, exec::Channel& channel) {
            return flyRequest(*swarm, *local_, getName(), type_, request, channel);
          });
      worker_parameters_ = parameters;
    }
    const std::string request = flightRequest(seed_, heading, positions);
    bool ended = false;
    const exec::Outcome outcome = worker_->call(
        request, [&ptc] { return bool(ptc) || exec::stopRequested(); }, grace_s_,
        [&](const exec::Message& m) {
          if (m.kind == exec::MessageKind::Progress) {
            const std::string_view payload(m.payload);
            for (std::size_t from = 0; from <= payload.size();) {
              std::size_t to = payload.find(';', from);
              if (to == std::string_view::npos) to = payload.size();
              const std::vector<double> v = readNumbers(payload.substr(from, to - from));
              from = to + 1;
              if (v.size() != 2 + 3 * members) continue;
              progress_energy_ = v[0];
              progress_distance_ = remaining = v[1];
              record(v.data() + 2);
            }
          } else if (m.kind == exec::MessageKind::Metrics) {
            metrics = decodeMetrics(m.payload);
          } else if (m.kind == exec::MessageKind::End) {
            stopped = m.payload == "1";
            ended = true;
          } else if (m.kind == exec::MessageKind::Error) {
            failure = m.payload;
          }
        });
    if (outcome.status == exec::Outcome::Status::Stopped) {
      si_->freeState(scratch);
      OMPL_ERROR("%s: the local planner did not stop within %g s of the termination condition; "
                 "its flight was killed",
                 getName().c_str(), grace_s_);
      return ob::PlannerStatus::TIMEOUT;
    }
    if (failure.empty() && (!outcome.ok() || !ended || !metrics))
      failure = "the flight's process ended abnormally (" + outcome.describe() + ")";
  }
  si_->freeState(scratch);
  if (!failure.empty()) {
    OMPL_ERROR("%s: the local planner failed: %s", getName().c_str(), failure.c_str());
    return ob::PlannerStatus::CRASH;
  }
  metrics_ = metrics;
  const bool reached = metrics_->reached_goal;
  addSolution(path, reached, reached ? 0.0 : remaining);
  (void)stopped;  // stopped or not, a path that does not reach the goal is an approximate solution
  return reached ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

void SwarmPlanner::clear() {
  ob::Planner::clear();
  path_.reset();
  path_exact_ = false;
  metrics_.reset();
  progress_energy_ = 0.0;
  progress_distance_ = 0.0;
}

void SwarmPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (path_ && !path_->getStates().empty()) {
    const std::vector<ob::State*>& states = path_->getStates();
    data.addStartVertex(ob::PlannerDataVertex(states.front()));
    for (std::size_t k = 1; k < states.size(); ++k) {
      const ob::PlannerDataVertex v(states[k]);
      if (k + 1 == states.size() && path_exact_) {
        data.addGoalVertex(v);
      } else {
        data.addVertex(v);
      }
      data.addEdge(ob::PlannerDataVertex(states[k - 1]), v);
    }
  }
  // The seed the last solve flew with: a benchmark's run can be flown again with it.
  if (path_) data.properties["seed INTEGER"] = std::to_string(seed_);
  if (!metrics_) return;
  const auto& fields = scalarMetricFields();
  const auto values = scalarMetricValues(*metrics_);
  for (std::size_t i = 0; i < fields.size(); ++i)
    data.properties[fields[i].name + " " + fields[i].type] = values[i];
}

ob::PlannerPtr plannerFor(const PlannerType& type, const std::string& name,
                          std::unique_ptr<LocalPlanner> local, const ob::SpaceInformationPtr& si) {
  if (type.ompl) return type.ompl(si, name, std::move(local));
  return std::make_shared<SwarmPlanner>(si, std::move(local), name, type.name);
}

ob::PlannerAllocator plannerAllocator(const PlannerType& type, const std::string& name) {
  return [type, name](const ob::SpaceInformationPtr& si) {
    return plannerFor(type, name, type.create(), si);
  };
}

ob::PlannerPtr instantiateOmpl(const PlannerConfig& config, const std::string& name,
                               const PlannerRegistry& registry, const ob::SpaceInformationPtr& si,
                               const std::vector<std::pair<std::string, double>>& overrides) {
  const bool swarm = std::dynamic_pointer_cast<SwarmSpaceInformation>(si) != nullptr;
  auto local = instantiate(config, name, registry, overrides, swarm);
  return plannerFor(config.typeOf(name, registry), name, std::move(local), si);
}

}  // namespace e2coop::omplx
