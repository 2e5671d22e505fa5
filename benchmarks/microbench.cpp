// Micro-benchmarks: one E2Coop planning step per member, and the fitness kernel's throughput.
//   build/benchmarks/e2coop_microbench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cmath>

#include "e2coop/planners/e2coop.hpp"
#include "e2coop/planners/e2coop_fitness.hpp"

namespace {

using namespace e2coop;

/// The paper's front scenario at the moment avoidance starts: N = 5 on a 20 m circle at 10 m/s,
/// one obstacle 30 m ahead of the front member coming head-on at 5 m/s.
SwarmView frontView(int n) {
  SwarmView v;
  for (int i = 0; i < n; ++i) {
    UavState m;
    m.id = i;
    m.position = 150.0 * Vec2(1, 0) + 20.0 * Vec2(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
    m.heading = 0.0;
    m.speed = 10.0;
    v.members.push_back(m);
    v.previous_arcs.push_back({m.position - Vec2(2, 0), 0.0, 0.0, 2.0});
    v.modes.push_back(Mode::Avoiding);
  }
  ObstacleState o;
  o.position = {200, 0};
  o.velocity = {-5, 0};
  o.radius = 0.5;
  v.obstacles = {o};
  v.threats = {0};
  return v;
}

PlanningContext frontContext(int n) {
  PlanningContext c;
  c.destination = {400, 0};
  c.formation_offsets.assign(std::size_t(n), Vec2(0, 0));
  c.d_obs = 16;
  c.d_v2v = 0.5;
  return c;
}

void BM_E2CoopStepPerMember(benchmark::State& state) {
  const int n = 5;
  E2Coop planner;
  planner.configure(E2Coop::parameters().defaults());
  planner.reset(frontContext(n), 1);
  const SwarmView view = frontView(n);
  std::vector<Arc> arcs(static_cast<std::size_t>(n));
  for (auto _ : state) {
    planner.plan(view, arcs);
    benchmark::DoNotOptimize(arcs.data());
  }
  // Time per member: the step plans all n members.
  state.counters["s_per_member"] = benchmark::Counter(
      double(state.iterations() * n), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_E2CoopStepPerMember)->Unit(benchmark::kMicrosecond);

void BM_FitnessKernel(benchmark::State& state) {
  const SwarmView view = frontView(5);
  FieldParams fp;
  fp.d_obs = 16;
  const auto field = EnvironmentField::fromSwarm(view.members, {400, 0}, view.obstacles, fp);
  FitnessOptions o = {};
  o.samples = 10;
  o.horizon = 1;
  const UavState& m = view.members[0];
  const ArcFitness f(field, m.position, 0.0, field.value(m.position), 2.0, 0.2, o);
  double w = -0.2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(w, 0.01));
    w = w > 0.2 ? -0.2 : w + 1e-3;
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(double(state.iterations()) * o.samples, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FitnessKernel);

}  // namespace

BENCHMARK_MAIN();
