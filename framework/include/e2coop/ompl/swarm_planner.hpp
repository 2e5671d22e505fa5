#pragma once
// A local planner as an ompl::base::Planner. solve(ptc) flies the scenario of the
// SwarmSpaceInformation closed loop (the Simulator), honouring the termination condition, and
// returns the swarm's flight as an og::PathGeometric over the SwarmStateSpace (one state per
// planning step). The flight's metrics are planner-data properties ("turning_energy REAL", ...),
// live progress is reported as "turning energy so far REAL" and "distance to destination REAL"
// (not "turning energy": ompl_benchmark_statistics would make it the column turning_energy), and every
// parameter the local planner declares is an OMPL parameter (params()), plus "seed". The planner
// data are the path's states, start to end, each joined to the next; the last is a goal vertex when
// the path reaches the goal. A solve stopped by its termination condition with a path returns
// APPROXIMATE_SOLUTION, as OMPL's planners do (TIMEOUT only when there is no path).

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "e2coop/local_planner.hpp"
#include "e2coop/metrics.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/registry.hpp"

namespace e2coop::exec {
class Worker;
}

namespace e2coop::omplx {

class SwarmPlanner : public ompl::base::Planner {
 public:
  SwarmPlanner(const ompl::base::SpaceInformationPtr& si, std::unique_ptr<LocalPlanner> local,
               const std::string& name, const std::string& type);
  ~SwarmPlanner() override;

  /// Refuses (ompl::Exception, as OMPL's planners refuse a space they cannot plan in) a problem
  /// that is neither a swarm scenario nor one solveOrdinary() plans; sets the goal type it
  /// recognises: GOAL_REGION on a swarm scenario (its SwarmGoal), GOAL_SAMPLEABLE_REGION otherwise.
  void setup() override;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  LocalPlanner& localPlanner() { return *local_; }
  /// The last flight's metrics (empty before the first solve and after clear()).
  const std::optional<FlightMetrics>& lastMetrics() const { return metrics_; }
  /// The seed of the last solve (or of the running one). Each solve draws its seed from the
  /// planner's ompl::RNG, as OMPL's planners draw their samples (so ompl::RNG::setSeed makes a
  /// benchmark reproducible, and its runs differ), unless the "seed" parameter or setSeed() fixed
  /// it; then every solve flies with that seed.
  unsigned long seed() const { return seed_; }
  void setSeed(unsigned long seed) {
    fixed_seed_ = seed;
    seed_ = seed;
  }

  /// Isolation (off by default): each solve() flies in a child process, a worker that flies
  /// solve after solve (exec::Worker; a new one when the local planner's parameters changed), so
  /// that a local planner that crashes ends the run with CRASH and one that keeps flying past the
  /// termination condition is killed `grace_s` seconds later and ends it with TIMEOUT, instead of
  /// taking the caller down or hanging it; the next solve then starts a fresh worker. Results are
  /// identical to flying in-process, bit for bit. `e2coop bench` turns it on for every swarm
  /// planner.
  void setIsolated(bool isolated, double grace_s = 2.0) {
    isolated_ = isolated;
    grace_s_ = grace_s;
  }
  bool isolated() const { return isolated_; }
  /// The worker process of isolated solves (null before the first and when not isolated).
  const exec::Worker* worker() const { return worker_.get(); }

 protected:
  /// Problems that are not a swarm scenario. The base class cannot plan them (returns
  /// UNRECOGNIZED_GOAL_TYPE after an error message); E2Coop overrides it with its single-robot mode.
  virtual ompl::base::PlannerStatus solveOrdinary(const ompl::base::PlannerTerminationCondition& ptc);
  /// Why solveOrdinary() cannot plan in `space` (empty when it can). The base class plans none.
  virtual std::string ordinaryRefusal(const ompl::base::StateSpace& space) const;
  /// Adds `path` to the problem definition as the solve's solution (approximate unless `exact`,
  /// `difference` from the goal) and keeps it for getPlannerData().
  void addSolution(const std::shared_ptr<ompl::geometric::PathGeometric>& path, bool exact,
                   double difference);
  /// The progress properties of a solve under way (read by OMPL's progress thread).
  void setProgress(double energy, double distance) {
    progress_energy_ = energy;
    progress_distance_ = distance;
  }

 private:
  std::vector<double> localParameters() const;

  std::unique_ptr<LocalPlanner> local_;
  std::string type_;
  ompl::RNG rng_;                            ///< draws each solve's seed unless one is fixed
  std::optional<unsigned long> fixed_seed_;  ///< the "seed" parameter, once set
  unsigned long seed_ = 0;                   ///< the seed of the last (or running) solve
  /// The path of the last solve, for getPlannerData (its states are the data's vertices).
  std::shared_ptr<ompl::geometric::PathGeometric> path_;
  bool path_exact_ = false;
  std::optional<FlightMetrics> metrics_;
  bool isolated_ = false;
  double grace_s_ = 2.0;
  std::unique_ptr<exec::Worker> worker_;
  std::vector<double> worker_parameters_;  ///< the local planner's parameters the worker has
  std::atomic<double> progress_energy_{0.0}, progress_distance_{0.0};  ///< read by OMPL's progress thread
};

/// The OMPL planner of `type` around `local` (a planner from type.create(), configured or not),
/// named `name`: the type's own OMPL face when it has one (PlannerType::ompl), else a SwarmPlanner.
/// Either way its params() are local's paramSpecs() plus "seed".
ompl::base::PlannerPtr plannerFor(const PlannerType& type, const std::string& name,
                                  std::unique_ptr<LocalPlanner> local,
                                  const ompl::base::SpaceInformationPtr& si);

/// An OMPL allocator for a registered planner type with its default parameters:
/// PlannerPtr(const SpaceInformationPtr&).
ompl::base::PlannerAllocator plannerAllocator(const PlannerType& type, const std::string& name);

/// The configuration `name` of `config` as an OMPL planner on `si`, named after it: the planner
/// instantiate() builds (the same parameters, the same checks and messages, planner_config.hpp)
/// inside plannerFor(). Throws InputError naming the configuration file (or "--set") and key for an
/// unknown type, an unknown parameter or a rejected value.
ompl::base::PlannerPtr instantiateOmpl(
    const PlannerConfig& config, const std::string& name, const PlannerRegistry& registry,
    const ompl::base::SpaceInformationPtr& si,
    const std::vector<std::pair<std::string, double>>& overrides = {});

}  // namespace e2coop::omplx
