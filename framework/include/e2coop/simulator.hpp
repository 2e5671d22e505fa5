#pragma once
// The closed loop: sensing triggers (R_d, D_a), NOMINAL/AVOIDING modes with one shared nominal
// guidance, a two-phase step (everyone plans from the same snapshot, then everyone moves), the time
// limit and the goal criterion. The local planner under test decides the avoiding members' arcs.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "e2coop/energy.hpp"
#include "e2coop/local_planner.hpp"
#include "e2coop/metrics.hpp"
#include "e2coop/feasibility.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/swarm_view.hpp"
#include "e2coop/world.hpp"

namespace e2coop {

class Perception;

/// One row of trajectory.csv per member per step, and of obstacles.csv per obstacle per step.
struct TrajectorySample {
  double t;
  int uav;
  UavState state;
  Mode mode;
};
struct ObstacleSample {
  double t;
  int obstacle;
  Vec2 position;
  double altitude = 0.0;  ///< m (3-D; 0 in 2-D)
};

struct Flight {
  FlightMetrics metrics;
  /// Every sample of the flight, unless they were streamed (Simulator::streamSamplesTo).
  std::vector<TrajectorySample> trajectory;
  std::vector<ObstacleSample> obstacles;
};

/// Where a flight's samples go when they are not kept in the Flight: a long flight's samples need
/// not fit in memory (Simulator::streamSamplesTo). Each sample is handed over once, in time order.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void trajectory(const TrajectorySample& sample) = 0;
  virtual void obstacle(const ObstacleSample& sample) = 0;
};

/// Drops every sample: for flights of which only the metrics are wanted.
class DiscardSamples final : public SampleSink {
 public:
  void trajectory(const TrajectorySample&) override {}
  void obstacle(const ObstacleSample&) override {}
};

/// The shared NOMINAL guidance: steer toward the formation slot ahead of the swarm centre with
/// bounded turn rate, adapting speed to close the along-track slot error. Exposed for tests.
Arc nominalArc(const UavState& member, const Vec2& slot_target, double along_track_error,
               const Scenario& scenario);

/// The guidance's separation for member i, a dynamic-window choice: among the arcs the guidance
/// can fly this step from `desired`'s start and heading (11 turns within the turn-rate limit x 5
/// speeds within max_speed_ratio, no heading jump), the one of least cost
///   ((turn - desired turn) / max turn)^2 + ((speed - desired speed) / (v_s max_speed_ratio))^2
///   + 20 separation_gain * sum over the other members of (w^2 + the mean of x(t)^2), x(t) =
///     max(0, 1 - d(t) / separation) at the samples t = dt, 2 dt, .. <= horizon, w the same for
///     the closest approach (the two moving linearly between samples),
/// d(t) the distance between i continuing the candidate (its turn for 1 s, then straight on) and j
/// flying `expected[j]` (the arc it is expected to fly this step) and then straight on, plus, per
/// building near (its nearest surface as a half-plane, World::nearbySurfaces), the same weight
/// times max(0, max over the samples of 1 - c(t) / separation)^2, c(t) the candidate's clearance
/// from it, plus 20 separation_gain x 10^6 per other member the candidate touches within this step
/// (centres closer than 2 uav_radius along both arcs: in four chords each, within twice the
/// pieces' sagittas) and x 100 per other it touches only later (between the samples): a
/// collision now loses to any number of predicted ones. `desired` itself when it keeps
/// `separation` from everyone and everything (so open formations fly exactly the plain guidance).
/// Exposed for tests.
Arc separatedArc(std::size_t i, const Arc& desired, const std::vector<Arc>& expected,
                 double separation, const Scenario& scenario,
                 const std::vector<World::SurfaceHalfPlane>& buildings = {});

/// The other members' predicted paths of separatedArc, kept from call to call (one step's
/// passes over the swarm): a member's path is made again only when its expected arc changed.
class GuidancePredictions {
 public:
  GuidancePredictions();
  ~GuidancePredictions();
  GuidancePredictions(const GuidancePredictions&) = delete;
  GuidancePredictions& operator=(const GuidancePredictions&) = delete;
  /// The motion, per time step, of the frame whose boxes cull the members that cannot come near
  /// (the swarm's: its travel at v_s). Only the speed of the search depends on it, never its
  /// result. Zero at first; changing it makes every prediction again.
  void setDrift(const Vec2& per_step);
  struct Impl;

 private:
  friend Arc separatedArc(std::size_t, const Arc&, const std::vector<Arc>&, double,
                          const Scenario&, const std::vector<World::SurfaceHalfPlane>&,
                          GuidancePredictions&);
  std::unique_ptr<Impl> impl_;
};

/// The same, with the predictions kept in `predictions` (the same result).
Arc separatedArc(std::size_t i, const Arc& desired, const std::vector<Arc>& expected,
                 double separation, const Scenario& scenario,
                 const std::vector<World::SurfaceHalfPlane>& buildings,
                 GuidancePredictions& predictions);

class Simulator {
 public:
  /// `planner` must outlive the simulator. The planner is reset with the context and `seed`.
  Simulator(const Scenario& scenario, LocalPlanner& planner, std::uint64_t seed);
  ~Simulator();

  /// Advances one planning step; false once the flight has ended (goal reached or time is up).
  bool step();
  bool finished() const { return finished_; }
  /// Runs to the end and returns the flight (metrics named after `planner_name`/`planner_type`).
  Flight run(const std::string& planner_name = "", const std::string& planner_type = "");
  /// The flight so far (for a flight stopped early, e.g. by a termination condition); the
  /// simulator cannot be stepped afterwards.
  Flight finish(const std::string& planner_name = "", const std::string& planner_type = "");
  /// Whether finish() fills the reference and avoidance energies and the flight's safety figures
  /// are measured (on by default; the reference flight itself, which needs only its energy, turns
  /// both off).
  void setReferenceEnergy(bool on) { reference_energy_ = on; }
  /// Hands every sample from now on to `sink` instead of keeping it in the Flight (the samples
  /// kept so far are handed over first); null keeps them again. `sink` must outlive the
  /// simulator's stepping. Samples are never read back: the flight is the same either way.
  void streamSamplesTo(SampleSink* sink);
  /// Distance of the swarm centre to the destination, m.
  double distanceToGoal() const;
  /// Total turning energy so far, J.
  double turningEnergy() const;
  /// Member i's turning and flight energy so far, J.
  std::pair<double, double> memberEnergy(std::size_t i) const;

  const std::vector<UavState>& members() const { return members_; }
  const std::vector<ObstacleState>& obstacles() const { return obstacles_; }
  const std::vector<Mode>& modes() const { return modes_; }
  double time() const { return time_; }
  /// The snapshot the planner saw in the last step.
  const SwarmView& lastView() const { return view_; }
  /// The obstacles as the swarm perceives them now, one per obstacle (meaningful where detected):
  /// the ground truth under perfect sensing, else the tracked view (docs/e2coop.md, "Perception").
  const std::vector<ObstacleState>& perceivedObstacles() const { return perceived_; }
  /// Whether each obstacle is in the swarm's view now.
  const std::vector<bool>& detected() const { return detected_; }
  /// The members' tracks; null under perfect sensing (Scenario::perfectSensing()).
  const Perception* perception() const { return perception_.get(); }

 private:
  class Recorder;
  void sense();
  void buildView();
  void updateThreats();
  void record();

  const Scenario& scenario_;
  bool reference_energy_ = true;
  LocalPlanner& planner_;
  std::uint64_t seed_;
  EnergyModel energy_;
  World world_;
  PlanningContext context_;
  std::vector<UavState> members_;
  std::vector<Arc> previous_arcs_;
  std::vector<ObstacleState> obstacles_;  ///< ground truth
  std::vector<ObstacleState> perceived_;  ///< what the swarm perceives (see perceivedObstacles())
  std::unique_ptr<Perception> perception_;  ///< null under perfect sensing
  std::vector<bool> detected_, active_;
  /// Per member and obstacle: could the member hold d_obs when the encounter started (1), not
  /// (0), not started yet (-1).
  std::vector<std::vector<signed char>> encounters_;
  /// The same, by the joint criterion: the member could hold d_obs from this obstacle and, with the
  /// same manoeuvre, from every other obstacle the swarm had detected and it was outside d_obs of
  /// (judged when the encounter started, and again, while it holds, whenever the swarm detects
  /// another obstacle); 0 wherever encounters_ is 0.
  std::vector<std::vector<signed char>> joint_;
  std::vector<bool> ever_detected_;  ///< per obstacle: detected by the swarm at some step
  /// Member i's encounter with obstacle j from the present true states (its buildings and, with
  /// `joint`, the other obstacles of the joint criterion).
  Encounter encounterNow(std::size_t i, std::size_t j, bool joint) const;
  /// The criterion's limits for obstacle j (d_obs plus both radii, the guidance's turn rate).
  EncounterLimits encounterLimits(std::size_t j) const;
  /// Per member and obstacle whose encounter could not hold d_obs: the surface distance the best
  /// manoeuvre of the criterion's family keeps (bestSafeguardDistance); NaN otherwise.
  std::vector<std::vector<double>> predicted_best_;
  std::vector<Mode> modes_;
  /// 3-D: the altitude the guidance flies each member to (the destination's, plus the member's
  /// offset from the swarm's altitude at the start).
  std::vector<double> altitude_targets_;
  SwarmView view_;
  double time_ = 0.0;
  int steps_ = 0;
  bool finished_ = false;
  bool reached_goal_ = false;
  std::unique_ptr<Recorder> recorder_;
};

}  // namespace e2coop
