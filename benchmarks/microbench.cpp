// Micro-benchmarks (Google Benchmark; not tests):
//   build/bin/e2coop_microbench --benchmark_repetitions=5 --benchmark_report_aggregates_only
// - BM_PlanStep/<planner>/N/M: one planning step of every member of an N-member swarm avoiding M
//   obstacles, for every planner core side by side; the time per
//   member is 1 / items_per_second (the metric plan_time_mean_us measures the same in flights).
// - BM_FitnessKernel: E2Coop's fitness kernel, in field samples per second (the edge in metres
//   and the curvature proxy); BM_FitnessKernel/planner_defaults: configured as E2Coop's defaults,
//   on the vector path in use (its label; vector_path.hpp), and .../baseline on the baseline path.
// - BM_Guidance/N/drift: the guidance's separation (separatedArc, two passes over the swarm as a
//   simulator step makes them) of N members on a 20 m circle flying +x at 10 m/s, each turning
//   back to its slot; items are members. drift:1 culls in the frame moving with the swarm, as the
//   simulator does; drift:0 with the boxes of place alone (the same arcs).
// - BM_GuidanceLattice/N: the same over N members 4 m apart on a square lattice: a density that
//   does not grow with N.
// - BM_BenchFlight/<mode>: one solve() of an OMPL SwarmPlanner flying the front scenario with FFPSO
//   (obstacle at 5 m/s), wall-clock time: in_process, or isolated in its worker process as
//   `e2coop bench` flies (worker). worker - in_process is the process overhead per bench flight.
#include <benchmark/benchmark.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "e2coop/local_planner.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/ompl/e2coop_ompl_planner.hpp"
#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/ompl/swarm_space.hpp"
#include "e2coop/planners/e2coop.hpp"
#include "e2coop/planners/e2coop_fitness.hpp"
#include "e2coop/planners/ffpso.hpp"
#include "e2coop/planners/ppso.hpp"
#include "e2coop/simulator.hpp"
#include "e2coop/vector_path.hpp"

namespace {

using namespace e2coop;

/// The paper's front scenario when avoidance starts, generalised: N members on a circle of radius
/// 20 m (grown so neighbours stay 5 m apart) at 10 m/s, M obstacles spread on an arc 30-40 m ahead
/// of the front member, coming head-on at 5 m/s.
SwarmView frontView(int n, int m) {
  SwarmView v;
  const double radius = std::max(20.0, 5.0 * n / (2 * M_PI));
  for (int i = 0; i < n; ++i) {
    UavState u;
    u.id = i;
    u.position = Vec2(150, 0) + radius * Vec2(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
    u.heading = 0.0;
    u.speed = 10.0;
    v.members.push_back(u);
    v.previous_arcs.push_back({u.position - Vec2(2, 0), 0.0, 0.0, 2.0});
    v.nominal.push_back({u.position, 0.0, 0.0, 2.0});
    v.modes.push_back(Mode::Avoiding);
  }
  for (int j = 0; j < m; ++j) {
    ObstacleState o;
    o.id = j;
    const double a = m > 1 ? -0.6 + 1.2 * j / (m - 1) : 0.0;
    o.position = Vec2(150 + radius, 0) + (30.0 + 10.0 * (j % 2)) * Vec2(std::cos(a), std::sin(a));
    o.velocity = {-5, 0};
    o.radius = 0.5;
    v.obstacles.push_back(o);
    v.threats.push_back(j);
  }
  return v;
}

PlanningContext frontContext(const SwarmView& v) {
  PlanningContext c;
  c.destination = {400, 0};
  const Vec2 centre(150, 0);
  for (const auto& m : v.members) c.formation_offsets.push_back(m.position - centre);
  c.d_obs = 16;
  c.d_v2v = 0.5;
  return c;
}

template <class Core>
void BM_PlanStep(benchmark::State& state) {
  const int n = int(state.range(0)), m = int(state.range(1));
  CorePlanner<Core> planner;
  const SwarmView view = frontView(n, m);
  planner.reset(frontContext(view), 1);
  std::vector<Arc> arcs = view.nominal;
  for (auto _ : state) {
    planner.plan(view, arcs);
    benchmark::DoNotOptimize(arcs.data());
  }
  // Members planned per second; 1e6 / items_per_second is the time per member in microseconds.
  state.SetItemsProcessed(state.iterations() * n);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {2, 5, 10, 20, 50}) b->Args({n, 1});
  for (int m : {2, 5, 10, 20}) b->Args({5, m});
  b->ArgNames({"N", "M"})->Unit(benchmark::kMicrosecond);
}
BENCHMARK_TEMPLATE(BM_PlanStep, E2Coop)->Name("BM_PlanStep/E2Coop")->Apply(sizes);
BENCHMARK_TEMPLATE(BM_PlanStep, FFPSO)->Name("BM_PlanStep/FFPSO")->Apply(sizes);
BENCHMARK_TEMPLATE(BM_PlanStep, PPSO)->Name("BM_PlanStep/PPSO")->Apply(sizes);

void BM_FitnessKernel(benchmark::State& state) {
  const SwarmView view = frontView(5, 1);
  FieldParams fp;
  fp.d_obs = 16;
  const auto field = EnvironmentField::fromSwarm(view.members, {400, 0}, view.obstacles, fp);
  FitnessOptions o = {};
  o.samples = 10;
  o.horizon = 1;
  const UavState& u = view.members[0];
  const ArcFitness f(field, u.position, 0.0, field.value(u.position), 2.0, 0.2, o);
  double w = -0.2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(w, 0.01));
    w = w > 0.2 ? -0.2 : w + 1e-3;
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(double(state.iterations()) * o.samples, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FitnessKernel);

// The same kernel configured as E2Coop's defaults configure it (E2CoopParams, read from its
// parameter table): K = 2 samples per step over horizon_steps = 8, the edge in field units at the obstacle's forbidden edge
// (edge_in_field_units), and the turning priced by the power model of quad_industrial at the
// candidate's speed (power_energy, speed_choice); no clearance bodies. Samples are K x horizon per
// call. BM_FitnessKernel above keeps its older configuration (the edge in metres, which needs the
// field's gradient, and the curvature proxy) so that its history stays comparable.
void BM_FitnessKernelDefaults(benchmark::State& state, bool baseline) {
  // On the vector path in use (the widest this CPU has), or on the baseline path.
  const VectorPath saved = vectorPath();
  if (baseline) setVectorPath(VectorPath::Baseline);
  state.SetLabel(vectorPathName(vectorPath()));
  const SwarmView view = frontView(5, 1);
  FieldParams fp;
  fp.d_obs = 16;
  const auto field = EnvironmentField::fromSwarm(view.members, {400, 0}, view.obstacles, fp);
  const EnergyModel vehicle(vehiclePreset("quad_industrial"));
  const UavState& u = view.members[0];
  const E2CoopParams p = E2Coop::parameters().defaults();
  FitnessOptions o = E2Coop::fitnessOptions(p);
  if (p.edge_in_field_units != 0) o.edge_gradient = E2Coop::edgeGradient(u.speed, fp.d_obs);
  o.vehicle = &vehicle;
  o.cruise_speed = 10.0;
  o.entry_speed = u.speed;
  const ArcFitness f(field, u.position, 0.0, field.value(u.position), u.speed * 0.2, 0.2, o);
  double w = -0.2, v = 8.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(w, 0.01, v));
    w = w > 0.2 ? -0.2 : w + 1e-3;
    v = v > 10.0 ? 8.0 : v + 1e-2;  // the speed too, so that its powers are made each call
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      double(state.iterations()) * o.samples * o.horizon, benchmark::Counter::kIsRate);
  setVectorPath(saved);
}
BENCHMARK_CAPTURE(BM_FitnessKernelDefaults, in_use, false)->Name("BM_FitnessKernel/planner_defaults");
BENCHMARK_CAPTURE(BM_FitnessKernelDefaults, baseline, true)
    ->Name("BM_FitnessKernel/planner_defaults/baseline");

/// Times the guidance's two passes over the swarm flying `nominal`, member by member as a
/// simulator step makes them; with `drifting` culling in the frame moving with the swarm's travel
/// (+x at v_s), as the simulator does. Items are members.
void timeGuidancePasses(benchmark::State& state, const Scenario& scenario,
                        const std::vector<Arc>& nominal, bool drifting) {
  const double separation = scenario.safety.d_v2v + 2.0 * scenario.swarm.uav_radius +
                            scenario.guidance.separation_margin;
  for (auto _ : state) {
    std::vector<Arc> expected = nominal;
    GuidancePredictions predictions;
    if (drifting) predictions.setDrift(Vec2(scenario.swarm.speed * scenario.time_step, 0.0));
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t i = 0; i < expected.size(); ++i)
        expected[i] = separatedArc(i, nominal[i], expected, separation, scenario, {}, predictions);
    benchmark::DoNotOptimize(expected.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(nominal.size()));
}

/// The guidance's two passes over a swarm on the 20 m circle; drift:1 culls in the frame moving with
/// the swarm, as the simulator does (GuidancePredictions::setDrift), drift:0 by the boxes of place
/// alone (the same arcs).
void BM_Guidance(benchmark::State& state) {
  const int n = int(state.range(0));
  const bool drifting = state.range(1) != 0;
  const Scenario scenario =
      loadScenario(E2COOP_SOURCE_DIR "/benchmarks/scenarios/obstacle_in_front.yaml",
                   {"swarm.count=" + std::to_string(n)});
  const double dt = scenario.time_step, speed = scenario.swarm.speed;
  std::vector<Arc> nominal(std::size_t(n), Arc{});
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    // Headings a little off the course, each turning back: neighbours' paths cross.
    const double heading = 0.2 * std::sin(3.0 * a);
    nominal[std::size_t(i)] = {20.0 * Vec2(std::cos(a), std::sin(a)), heading, -heading / (speed * dt * 5),
                               speed * dt};
  }
  timeGuidancePasses(state, scenario, nominal, drifting);
}
BENCHMARK(BM_Guidance)
    ->ArgsProduct({{5, 20, 100, 200}, {0, 1}})
    ->ArgNames({"N", "drift"})
    ->Unit(benchmark::kMicrosecond);

/// The guidance's two passes over a swarm of fixed density: N members on a square lattice 4 m
/// apart (closer than the 3.1 m separation plus a step's travel, so every member searches), each
/// heading a little off the course (the scenario's circle only sets N; its radius grows with N so
/// that it is valid). Per member the work should not grow with N.
void BM_GuidanceLattice(benchmark::State& state) {
  const int n = int(state.range(0));
  const Scenario scenario =
      loadScenario(E2COOP_SOURCE_DIR "/benchmarks/scenarios/obstacle_in_front.yaml",
                   {"swarm.count=" + std::to_string(n), "swarm.radius=" + std::to_string(n)});
  const double dt = scenario.time_step, speed = scenario.swarm.speed;
  const int side = int(std::ceil(std::sqrt(double(n))));
  std::vector<Arc> nominal(std::size_t(n), Arc{});
  for (int i = 0; i < n; ++i) {
    const double heading = 0.2 * std::sin(1.7 * i);
    nominal[std::size_t(i)] = {4.0 * Vec2(i % side, i / side), heading,
                               -heading / (speed * dt * 5), speed * dt};
  }
  timeGuidancePasses(state, scenario, nominal, true);
}
BENCHMARK(BM_GuidanceLattice)
    ->Arg(100)->Arg(400)->Arg(1000)
    ->ArgName("N")
    ->Unit(benchmark::kMicrosecond);

void BM_BenchFlight(benchmark::State& state, bool isolated) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Scenario scenario = loadScenario(E2COOP_SOURCE_DIR "/benchmarks/scenarios/obstacle_in_front.yaml",
                                         {"obstacles[0].speed=5"});
  auto setup = omplx::makeSwarmSetup(scenario);
  auto planner = std::make_shared<omplx::SwarmPlanner>(
      setup->getSpaceInformation(), std::make_unique<CorePlanner<FFPSO>>(), "FFPSO", "ffpso/FFPSO");
  planner->setIsolated(isolated);
  setup->setPlanner(planner);
  setup->setup();
  for (auto _ : state) {
    setup->clear();
    const auto status = setup->solve(ompl::base::timedPlannerTerminationCondition(60.0));
    if (status != ompl::base::PlannerStatus::EXACT_SOLUTION) state.SkipWithError("the flight failed");
  }
  if (isolated && planner->worker() != nullptr)
    state.counters["workers_started"] = double(planner->worker()->started());
}
BENCHMARK_CAPTURE(BM_BenchFlight, in_process, false)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BenchFlight, worker, true)->UseRealTime()->Unit(benchmark::kMillisecond);

/// A wall across the unit square with a 0.04 gap at y = 0.5 (the narrow-passage problem of the
/// single-robot tests), clearance from the checker (with_clearance) or validity only.
class WallValidity : public ompl::base::StateValidityChecker {
 public:
  WallValidity(const ompl::base::SpaceInformationPtr& si, bool with_clearance)
      : ompl::base::StateValidityChecker(si), with_clearance_(with_clearance) {}
  bool isValid(const ompl::base::State* s) const override { return distance(s) > 0.0; }
  double clearance(const ompl::base::State* s) const override {
    return with_clearance_ ? distance(s) : 0.0;
  }

 private:
  static double box(double x, double y, double x0, double y0, double x1, double y1) {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    if (dx > 0.0 || dy > 0.0) return std::hypot(dx, dy);
    return -std::min({x - x0, x1 - x, y - y0, y1 - y});
  }
  double distance(const ompl::base::State* s) const {
    const auto* v = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    return std::min(box(v[0], v[1], 0.48, -1.0, 0.52, 0.48), box(v[0], v[1], 0.48, 0.52, 0.52, 2.0));
  }
  bool with_clearance_;
};

// Issue 16: how far past a 5 ms termination condition E2Coop's single-robot solve returns (the
// condition is polled once per step; the guide route is searched before the first). Real time per
// solve; counters: the mean and the largest overrun past the 5 ms, in ms.
void BM_SingleSolveOverrun(benchmark::State& state) {
  namespace ob = ompl::base;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<WallValidity>(si, state.range(0) != 0));
  si->setStateValidityCheckingResolution(0.002);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = start[1] = 0.05;
  goal[0] = goal[1] = 0.95;
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<omplx::E2CoopOmplPlanner>(si);
  planner->params().setParam("seed", "1");
  planner->setProblemDefinition(pdef);
  planner->setup();
  double total = 0.0, worst = 0.0;
  for (auto _ : state) {
    planner->clear();
    pdef->clearSolutionPaths();
    const auto t0 = std::chrono::steady_clock::now();
    planner->solve(ob::timedPlannerTerminationCondition(0.005));
    const double over =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - 0.005;
    total += over;
    worst = std::max(worst, over);
  }
  state.counters["overrun_ms"] = 1e3 * total / double(state.iterations());
  state.counters["worst_overrun_ms"] = 1e3 * worst;
}
BENCHMARK(BM_SingleSolveOverrun)->Arg(1)->Arg(0)->ArgName("clearance")->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
