// E2Coop against OMPL's planners on ordinary OMPL problems, with OMPL's own benchmark tooling:
// ompl::tools::Benchmark writes one log per problem; ompl_benchmark_statistics turns the logs into
// the SQLite database Planner Arena reads (and a PDF of plots).
//
//   ompl_benchmark OUT_DIR [RUNS] [SECONDS]     defaults: 10 runs, 1 s per run
//
// Problems (unit square, a point robot in RealVector(2), start (0.05, 0.05), goal (0.95, 0.95)):
//   disc    OMPL's optimal-planning demo: a disc of radius 0.25 at (0.5, 0.5)
//   wall    a wall across the square at x = 0.48..0.52 with a gap of 0.04 at y = 0.5
//   closed  the goal inside a closed ring (radius 0.15, 0.06 thick, round (0.95, 0.95) moved to
//           (0.8, 0.8)): no planner solves it; each returns its closest approach, an approximate
//           solution
// Planners: E2Coop (its default parameters, made as OMPL's planners are: the installed
// e2coop::e2coop_planner library's E2CoopOmplPlanner), RRTstar, RRTConnect.
// ompl::RNG::setSeed(1) first: the benchmark is reproducible, and E2Coop draws each run's seed
// from OMPL's RNG as OMPL's planners draw their samples, so its runs differ (the log's `seed`).
#include <ompl/base/ScopedState.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "e2coop/ompl/e2coop_ompl_planner.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

enum class Problem { Disc, Wall, Closed };

/// Distance to the problem's obstacles (> 0 free), which E2Coop builds its field from.
class Obstacles : public ob::StateValidityChecker {
 public:
  Obstacles(const ob::SpaceInformationPtr& si, Problem problem)
      : ob::StateValidityChecker(si), problem_(problem) {}
  bool isValid(const ob::State* s) const override { return clearance(s) > 0.0; }
  double clearance(const ob::State* s) const override {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    switch (problem_) {
      case Problem::Disc: return std::hypot(v[0] - 0.5, v[1] - 0.5) - 0.25;
      case Problem::Wall:
        return std::min(box(v[0], v[1], 0.48, -1.0, 0.52, 0.48), box(v[0], v[1], 0.48, 0.52, 0.52, 2.0));
      case Problem::Closed: return std::abs(std::hypot(v[0] - 0.8, v[1] - 0.8) - 0.15) - 0.03;
    }
    return 0.0;
  }

 private:
  static double box(double x, double y, double x0, double y0, double x1, double y1) {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    if (dx > 0.0 || dy > 0.0) return std::hypot(dx, dy);
    return -std::min({x - x0, x1 - x, y - y0, y1 - y});
  }
  Problem problem_;
};

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::cerr << "usage: ompl_benchmark OUT_DIR [RUNS] [SECONDS]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const unsigned runs = argc > 2 ? unsigned(std::strtoul(argv[2], nullptr, 10)) : 10u;
  const double seconds = argc > 3 ? std::strtod(argv[3], nullptr) : 1.0;
  if (runs < 1 || !(seconds > 0.0)) {
    std::cerr << "ompl_benchmark: RUNS must be a positive integer and SECONDS a positive number\n";
    return 2;
  }
  std::filesystem::create_directories(out);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(1);
  {
    for (const Problem problem : {Problem::Disc, Problem::Wall, Problem::Closed}) {
      const std::string name = problem == Problem::Disc ? "disc" : problem == Problem::Wall ? "wall" : "closed";
      auto space = std::make_shared<ob::RealVectorStateSpace>(2);
      space->setBounds(0.0, 1.0);
      og::SimpleSetup setup(space);
      setup.setStateValidityChecker(std::make_shared<Obstacles>(setup.getSpaceInformation(), problem));
      setup.getSpaceInformation()->setStateValidityCheckingResolution(0.002);
      ob::ScopedState<> start(space), goal(space);
      start[0] = start[1] = 0.05;
      goal[0] = goal[1] = problem == Problem::Closed ? 0.8 : 0.95;
      setup.setStartAndGoalStates(start, goal);
      setup.setup();

      ompl::tools::Benchmark benchmark(setup, name);
      const auto si = setup.getSpaceInformation();
      benchmark.addPlanner(std::make_shared<e2coop::omplx::E2CoopOmplPlanner>(si));
      benchmark.addPlanner(std::make_shared<og::RRTstar>(si));
      benchmark.addPlanner(std::make_shared<og::RRTConnect>(si));
      ompl::tools::Benchmark::Request request(seconds, 4096.0, runs);
      request.displayProgress = false;
      request.saveConsoleOutput = false;  // no ompl_HOST_DATE.console file in the working directory
      benchmark.benchmark(request);
      const std::string log = (out / (name + ".log")).string();
      if (!benchmark.saveResultsToFile(log.c_str())) {
        std::cerr << "ompl_benchmark: cannot write " << log << "\n";
        return 1;
      }
      std::cout << name << ": " << runs << " runs of E2Coop, RRTstar, RRTConnect -> " << log << "\n";
    }
  }
  return 0;
}
