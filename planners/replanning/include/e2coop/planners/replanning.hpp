#pragma once
// OMPL's own geometric planners in the E2Coop closed loop, receding-horizon
// (docs/BASELINES.md, "OMPL's own planners in the same closed loop").
//
// OMPL 1.5 has no time dimension, so every avoiding member replans (every `replan_every` steps, and
// early when the plan it follows has become invalid) in its own 2-D space and follows the first
// stretch of the result:
//
//  - State space: Dubins (default, `state_space` = 1) with turning radius 1/max_curvature, or SE2
//    with straight-line interpolation (0). The space is a square window of half-side
//    window_factor * horizon centred on the member, in a frame translated to the member's position
//    (fixed bounds, so one SpaceInformation per member serves the whole flight).
//  - Start: the member's pose. Goal (PlanarGoal, any heading within goal_tolerance): the end of
//    the member's nominal arc continued toward its formation slot advanced `horizon` m along the
//    swarm's direction of travel, `horizon` m from the member in all (or at the slot's place at the
//    destination when that is nearer). If that point is invalid the goal is turned about the member
//    in steps of 10 degrees (up to 120 either side) to the first valid point.
//  - Validity (SnapshotValidityChecker, with clearance()): against the step's snapshot. Dynamic
//    obstacles (all that the swarm perceives) are discs of radius d_obs + obstacle_margin, moved
//    as `obstacle_model` says: 0 a disc at the current position inflated by |v| t_h
//    (t_h = `prediction_time`); 1 the swept capsule from the position now to the position at t_h;
//    2 (default) time-indexed: the disc swept from the position at t = |q - p0| / v (when the
//    member, flying straight, reaches q) to the position at time_stretch * t (paths are longer
//    than the chord). Model 2 kept 11-12 m at v_obs = 5 and 5-8 m at v_obs = 10 where the
//    conservative capsule (model 1) kept 7-9 m and 1-3 m: it makes escapes feasible that the
//    capsule forbids.
//    Other members are discs of radius d_v2v + member_margin at their current positions. Static
//    obstacles through StaticWorldQuery::staticClearance (context.world may be null) with `static_margin`.
//    A disc or capsule that already contains the member is shrunk to the member's current
//    distance to it (less 5 cm), so the start is valid and the planner looks for paths that do not
//    get closer; the step is counted in stats().start_inside. When no path exists (the front
//    member meets a head-on obstacle at D_a = 30 m with d_obs = 16 m: no turn of radius 10 m keeps
//    16 m), the solve is retried with d_obs scaled by 0.6, 0.3 and 0 (bodies + collision_margin)
//    (`relax_levels`, stats().relaxed), so the member still swerves as far as it can.
//  - Planning: a fresh OMPL planner per plan (obstacles move, so no roadmap or tree can be
//    reused), its ParamSet set from the configuration, solved under `time_budget_ms` (and, when
//    `iteration_budget` > 0, that many termination checks). Optimising planners use the
//    EnergyObjective by default (`objective` = 1; 0: path length). Solutions of non-optimising
//    planners are simplified (`simplify`). Approximate solutions (valid paths that end short of
//    the goal) are accepted when `accept_approximate` = 1 and at least one step long.
//  - Following the plan: pure pursuit of the point lookahead_steps * L further along the plan
//    than the member's closest point (L = speed * dt): the arc from the member's position that
//    starts with the member's heading (plus a heading jump of at most max_heading_jump_deg when
//    the curvature bound alone cannot reach it) and runs to that point, with |curvature| <=
//    max_curvature, of length L. Between replans the member follows its last plan.
//  - No solution: the member follows its previous plan when that is still valid and long enough,
//    otherwise the nominal arc (stats().failures, .fallback_previous, .fallback_nominal).
//
// Determinism: the state sampler and the goal sampler draw from OMPL RNGs seeded (setLocalSeed)
// from the flight's seed, member and plan. OMPL planners also draw from RNG instances of their own
// (goal bias, PRM's neighbour choices, ...) whose seeds come from OMPL's process-wide seed; that
// can only be fixed by ompl::RNG::setSeed before the first RNG is created, which this core does
// not do (it would be a process-wide side effect). Above all, a solve under a wall-clock budget
// runs as many iterations as the machine manages, so flights with OMPL planners are NOT
// bit-reproducible, not even with the same seed on the same machine. With `iteration_budget` > 0
// and a generous time budget, single-threaded planners (not the PRM family, which checks for
// solutions in a second thread) run a fixed amount of work, which removes the timing dependence
// but not the planners' own RNG seeds.
//
// The type of OMPL planner is chosen by name at construction (`Replanning("RRTstar")`), so
// CorePlanner<Replanning> does not apply (it default-constructs its core): ReplanningPlanner is
// the LocalPlanner adapter that takes the name, and ReplanningAs<Name> (ReplanningRRTstar, ...)
// are default-constructible wrappers for PlannerRegistry::add<T>(). The OMPL planner's own
// parameters (its ParamSet: range, goal_bias, rewire_factor, ...) are exposed through the
// LocalPlanner's paramSpecs/setParam/getParam next to the core's, under their OMPL names.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "e2coop/local_planner.hpp"
#include "e2coop/params.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/swarm_view.hpp"

namespace ompl::base {
class Planner;
class SpaceInformation;
}  // namespace ompl::base

namespace e2coop {

struct ReplanningParams {
  double time_budget_ms;
  int iteration_budget;
  int replan_every;
  double horizon;
  double window_factor;
  double goal_tolerance;
  int state_space;
  double max_curvature;
  double max_heading_jump_deg;
  double lookahead_steps;
  int obstacle_model;
  double prediction_time;
  double time_stretch;
  int relax_levels;
  double collision_margin;
  double obstacle_margin;
  double member_margin;
  double static_margin;
  double check_resolution;
  int objective;
  double length_weight;
  int vehicle_preset;
  int simplify;
  int accept_approximate;
};

/// What happened over a flight (reset() clears it).
struct ReplanningStats {
  int plans = 0;              ///< OMPL solves
  int exact = 0;              ///< ... that reached the goal region
  int approximate = 0;        ///< ... accepted approximate solutions
  int failures = 0;           ///< ... with no usable solution
  int followed = 0;           ///< member-steps flown on an earlier plan between replans
  int fallback_previous = 0;  ///< member-steps on the previous plan after a failed solve
  int fallback_nominal = 0;   ///< member-steps on the nominal arc after a failed solve
  int relaxed = 0;            ///< solves that succeeded only at a relaxed level (d_obs scaled down)
  int start_inside = 0;       ///< solves whose start was inside an inflated region (shrunk)
  int goal_moved = 0;         ///< solves whose goal was turned to a valid point
};

/// Builds the named OMPL planner on `si`. Throws std::invalid_argument listing the supported names.
std::shared_ptr<ompl::base::Planner> makeOmplPlanner(
    const std::string& name, const std::shared_ptr<ompl::base::SpaceInformation>& si);

class Replanning {
 public:
  using Params = ReplanningParams;
  static const ParamTable<Params>& parameters();

  /// The OMPL planners that work in the closed loop (see replanning.cpp for those that do not).
  static const std::vector<std::string>& supportedPlanners();
  /// Whether the planner optimises a cost (and then uses the EnergyObjective by default).
  static bool isOptimising(const std::string& name);
  /// OMPL's other geometric planners, for ordinary OMPL problems only (not flown).
  static const std::vector<std::string>& ordinaryOnlyPlanners();
  /// Whether this planner flies in the closed loop (reset() of one that does not throws).
  bool flies() const { return flies_; }

  /// Throws std::invalid_argument listing the supported names when `ompl_planner` is not one.
  explicit Replanning(std::string ompl_planner);
  ~Replanning();
  Replanning(Replanning&&) noexcept;
  Replanning& operator=(Replanning&&) noexcept;

  const std::string& omplPlanner() const { return name_; }
  void configure(const Params& params);
  const Params& params() const { return params_; }
  void reset(const PlanningContext& context, std::uint64_t seed);
  void plan(const SwarmView& view, std::vector<Arc>& arcs);

  /// The OMPL planner's ParamSet as ParamSpecs (numeric and boolean parameters; defaults are the
  /// planner's own, ranges parsed from its range suggestions "min:max" / "min:step:max" / "0,1").
  const std::vector<ParamSpec>& omplParamSpecs() const { return ompl_specs_; }
  bool hasOmplParam(const std::string& name) const;
  /// Throws std::invalid_argument (unknown) or std::out_of_range (outside the range).
  void setOmplParam(const std::string& name, double value);
  double getOmplParam(const std::string& name) const;
  /// Sets on `planner` (one of this type's OMPL planners, on any space) the OMPL parameters that
  /// were set here, as OMPL's text; the others keep the planner's own defaults.
  void applyOmplParams(ompl::base::Planner& planner) const;
  /// The OMPL planner's name ("RRTstar").
  const std::string& omplName() const { return name_; }

  const ReplanningStats& stats() const { return stats_; }
  /// The last plan of member i in world coordinates (empty when none), for plots and tests.
  const std::vector<Vec2>& lastPlan(std::size_t i) const;

 private:
  struct Member;
  bool solve(std::size_t i, const SwarmView& view);
  bool attempt(std::size_t i, const SwarmView& view);
  Arc follow(Member& m, const UavState& member) const;

  std::string name_;
  Params params_;
  PlanningContext context_;
  std::uint64_t seed_ = 0;
  std::vector<ParamSpec> ompl_specs_;
  std::vector<double> ompl_values_;
  std::vector<bool> ompl_set_;
  bool flies_ = true;
  std::vector<std::unique_ptr<Member>> members_;
  ReplanningStats stats_;
};

/// The LocalPlanner of one OMPL planner type: the core's parameters and the OMPL planner's, by name.
class ReplanningPlanner : public LocalPlanner {
 public:
  explicit ReplanningPlanner(const std::string& ompl_planner);

  const std::vector<ParamSpec>& paramSpecs() const override { return specs_; }
  void setParam(const std::string& name, double value) override;
  double getParam(const std::string& name) const override;
  void reset(const PlanningContext& context, std::uint64_t seed) override;
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override { core_.plan(view, arcs); }

  Replanning& core() { return core_; }
  const Replanning& core() const { return core_; }

 private:
  Replanning::Params params_;
  Replanning core_;
  std::vector<ParamSpec> specs_;
};

/// Default-constructible wrapper for registries: ReplanningAs<kRRTstarName>.
template <const char* Name>
class ReplanningAs final : public ReplanningPlanner {
 public:
  ReplanningAs() : ReplanningPlanner(Name) {}
};

inline constexpr char kRRTConnectName[] = "RRTConnect";
inline constexpr char kRRTstarName[] = "RRTstar";
inline constexpr char kInformedRRTstarName[] = "InformedRRTstar";
inline constexpr char kBITstarName[] = "BITstar";
inline constexpr char kPRMstarName[] = "PRMstar";
using ReplanningRRTConnect = ReplanningAs<kRRTConnectName>;
using ReplanningRRTstar = ReplanningAs<kRRTstarName>;
using ReplanningInformedRRTstar = ReplanningAs<kInformedRRTstarName>;
using ReplanningBITstar = ReplanningAs<kBITstarName>;
using ReplanningPRMstar = ReplanningAs<kPRMstarName>;

}  // namespace e2coop
