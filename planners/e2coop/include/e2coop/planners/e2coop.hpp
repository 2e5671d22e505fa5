#pragma once
// E2Coop (Huang, Zhang, Huang, ICAPS 2021) as a pure algorithm core: each step, every avoiding
// member builds the environment field from the swarm's virtual leader and the detected obstacles,
// shifts its binarisation level by the trajectory adjustment, and picks its next arc [omega, kappa]
// by PSO of the fitness in e2coop_fitness.hpp in its own 2-D sub-space. The adjustment is repeated
// on the planned end points until every pair is D_v2v apart or the iterations run out. Beyond the
// paper, the fitness also keeps each member clear of the others' predicted positions and of the
// buildings of the world (Clearances in e2coop_fitness.hpp; clearance_weight 0 turns it off).

#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "e2coop/field.hpp"
#include "e2coop/params.hpp"
#include "e2coop/planners/e2coop_fitness.hpp"
#include "e2coop/planners/e2coop_safeguard.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/swarm_view.hpp"

namespace e2coop {

struct E2CoopParams {
  double lambda1;
  int particles;
  int iterations;
  double inertia;
  double acceleration;
  int arc_samples;
  int horizon_steps;
  double edge_width;
  double max_curvature;
  double max_heading_jump_deg;
  double turn_reference_deg;
  int bank_weighted;
  double max_course_deviation_deg;
  int adjust_iterations;
  int adjust_scaled;
  double adjust_gain;
  double contact_margin;
  int continuous_conflicts;
  double clearance_weight;
  double separation_margin;
  double static_margin;
  double obstacle_margin;
  double clearance_horizon;
  double obstacle_range;
  double leader_plateau;
  double leader_plateau_ratio;
  double leader_advance_factor;
  double swarm_range_factor;
  int moving_leader;
  int moving_obstacles;
  int continuous_field;
  int edge_in_field_units;
  int turning_prediction;
  int yield_rule;
  // Beyond the paper (issue 13; docs/e2coop.md "Moving obstacles"): each is off at 0.
  int speed_choice;
  double min_speed_ratio;
  double max_acceleration;
  int power_energy;
  int keep_d_obs;
  double d_obs_margin;
  double obstacle_weight;
  double obstacle_horizon;
  int release_clear;
  double release_horizon;
  int vertical_avoidance;
  int pass_behind;
  double escape_turn_deg;
  double d_obs_ramp;
  double d_obs_urgency;
  int speed_trend;
  double contact_weight;
  int safeguard_shield;
  double shield_margin;
  double shield_wall_horizon;
  int shield_exact_buildings;
  int shield_holdable_only;
  int shield_all_seen;
  int shield_contact_unholdable;
  double shield_rejudge_speed;
  int shield_rejudge_unholdable;
  double shield_noise_margin;
  double shield_lost_tolerance;
  int shield_nominal;
  int shield_recover;
  double shield_recover_tolerance;
  double shield_sigma_margin;
  double linger_weight;
  double linger_speed_ratio;
  double linger_band;
};

class E2Coop {
 public:
  using Params = E2CoopParams;
  static const ParamTable<Params>& parameters();
  /// The fitness options that follow from the parameters alone (planMember adds the member's
  /// speeds, the vehicle and the edge's slope).
  static FitnessOptions fitnessOptions(const Params& params);
  /// The slope of an obstacle's field at its forbidden edge `d_s` (m) for a member at `speed`
  /// (edge_in_field_units).
  static double edgeGradient(double speed, double d_s);

  E2Coop();
  void configure(const Params& params) { params_ = params; }
  const Params& params() const { return params_; }
  void reset(const PlanningContext& context, std::uint64_t seed);
  void plan(const SwarmView& view, std::vector<Arc>& arcs);
  /// With safeguard_shield and shield_nominal: marks claimed[i] for each member in nominal mode
  /// whose guidance arc would leave no escape from the obstacles plan() guards
  /// (LocalPlanner::claim); plan() then plans it as an avoiding member.
  void claim(const SwarmView& view, std::vector<bool>& claimed) const;

  /// How a candidate arc of the safeguard shield meets the others: clear; within D_v2v of another
  /// member's expected path (the others can make way); in contact reach of a member, or too near
  /// a building.
  enum class Conflict { None, Members, Contact };
  struct Shielded {
    enum Outcome { Kept, Escaped, Yield, Lost };
    Arc arc;
    Outcome outcome = Kept;  ///< planned arc kept; a clear candidate keeping an escape; one that
                             ///< keeps it only if others make way; none keeps one
  };
  /// What planMember needs to shield its arc (safeguard_shield): the member's scene (threats with
  /// the distance to keep: forbidden radius plus shield_margin; nearby buildings) and how a
  /// candidate meets the others (and, when `buildings`, whether it heads within static_margin of a
  /// building). planMember writes the outcome.
  struct ShieldRequest {
    const safeguard::Scene* scene = nullptr;
    std::function<Conflict(const Arc&, bool buildings)> conflicts;
    Shielded::Outcome outcome = Shielded::Kept;
  };

  /// Plans one member's arc at binarisation level `level` (exposed for tests and benchmarks).
  /// `edge_radius`: the forbidden radius whose edge's slope measures the edge in field units
  /// (plan() passes that of the obstacle whose edge is nearest the member); 0: D_obs.
  /// `threats`: the obstacles being avoided (with pass_behind, the arcs toward their sterns seed the
  /// search). `shield`: the safeguard shield's request (shieldArc), or none.
  Arc planMember(const EnvironmentField& field, const UavState& member, const Arc& previous,
                 double level, Rng& rng, const Clearances* clearances = nullptr,
                 double edge_radius = 0.0,
                 const std::vector<ObstacleState>* threats = nullptr,
                 ShieldRequest* shield = nullptr) const;
  /// Whether `member`, flying `guidance` and then straight on at its speed, stays at least its
  /// forbidden radius plus d_obs_margin from every obstacle of `threats` (constant velocity) over
  /// release_horizon: with release_clear it then flies the guidance arc instead of avoiding.
  bool clearOf(const UavState& member, const Arc& guidance,
               const std::vector<ObstacleState>& threats) const;
  /// The safeguard shield (e2coop_safeguard.hpp): `planned` if it keeps an escape from every
  /// threat; else, of the candidate arcs (the planned and present headings and the junction's
  /// largest jumps, each at the family's turn rates; at the planned speed and the slowest), the
  /// best by `score` (lower is better: planMember passes the PSO's fitness) that keeps one and
  /// meets no conflict; else the best that keeps one with only a Members conflict (Yield); each
  /// first with shield_margin, then with D_obs itself. Else, of the planned arc and the candidates
  /// without conflict, the one whose best escape keeps the largest margin (the planned arc wins
  /// ties). The conflict test's buildings are skipped where the escapes are judged on the
  /// buildings' true distance (Scene::buildings).
  Shielded shieldArc(const UavState& member, const Arc& planned, const safeguard::Scene& scene,
                     const std::function<Conflict(const Arc&, bool)>& conflicts,
                     const std::function<double(const Arc&)>& score) const;
  /// The escape family the shield tests against: the guidance's turn-rate limit, the step.
  safeguard::Family shieldFamily() const;
  /// The member's own level Phi(p) or, inside a forbidden area, the level just outside its edge
  /// (so that a member that entered one is drawn back to the boundary, paper Fig. 9).
  double ownLevel(const EnvironmentField& field, const UavState& member,
                  const std::vector<ObstacleState>& obstacles) const;
  FieldParams fieldParams() const;
  /// The environment field plan() plans in for `view` (after reset(): the context's destination and
  /// D_obs, the configured field parameters): the swarm's virtual leader and the perceived obstacles.
  EnvironmentField fieldFor(const SwarmView& view) const;

  /// Levels used in the last plan() (NaN for members not planned), for plots and tests.
  const std::vector<double>& lastLevels() const { return levels_; }
  const std::vector<double>& lastAdjustments() const { return adjustments_; }
  /// Whether the shield guards obstacle `obstacle` for member `member` for D_obs as judged so far
  /// (shield_holdable_only; true when the pair was never judged). For tests and diagnostics.
  bool guardsForD_obs(int member, int obstacle) const;
  /// The shield's extra keep distance from an obstacle (m): shield_noise_margin once the swarm's
  /// view of it has jumped, else 0.
  double noiseMargin(int obstacle) const;

 private:
  /// Centre-to-centre distance the clearance term keeps between members.
  double separationDistance() const;
  /// The half-planes of the buildings within reach of `member`'s horizon.
  std::vector<Clearances::Wall> nearbyWalls(const UavState& member) const;

  Params params_;
  PlanningContext context_;
  EnergyModel vehicle_{VehicleParams{}};
  std::vector<Rng> rngs_;  ///< one stream per member: results do not depend on planning order
  std::vector<double> levels_, adjustments_;
  /// Whether D_obs was holdable when a member first saw an obstacle (shield_holdable_only), and
  /// what it was judged on: the member's state and the obstacle's perceived position then, and
  /// the perceived velocity of the latest judgement (shield_rejudge_speed).
  struct HoldJudgement {
    bool holdable = true;
    UavState member;
    Vec2 obstacle{0, 0};
    Vec2 velocity{0, 0};
  };
  /// (member id, obstacle id) -> its judgement.
  std::map<std::pair<int, int>, HoldJudgement> holdable_;
  /// Whether the swarm's view of an obstacle has jumped from one step to the next
  /// (shield_noise_margin): the view of the last step, and whether it ever did.
  struct TrackJitter {
    int step = -1;
    Vec2 position{0, 0};
    Vec2 velocity{0, 0};
    bool noisy = false;
  };
  /// obstacle id -> its jitter.
  std::map<int, TrackJitter> jitter_;
  /// 3-D, vertical_avoidance: the vertical escape each avoiding member is committed to, by member
  /// id: its altitude and whether it is over (else under). Kept while the member avoids, so that
  /// an escape once begun is neither left half-way nor turned round.
  struct VerticalEscape {
    double target = 0.0;
    bool over = true;
  };
  std::map<int, VerticalEscape> vertical_targets_;
  /// Updates jitter_ with the view's obstacles.
  void updateJitter(const SwarmView& view);
  /// The shield's judgement of whether `member` can hold D_obs from `o`, where one is due: none
  /// yet, or judged again (shield_rejudge_speed, shield_rejudge_unholdable). Writes it to
  /// `judgement` and returns true when it is to be kept; false: the kept one stands.
  bool judgeHold(const UavState& member, const ObstacleState& o, HoldJudgement& judgement) const;
  /// The obstacles of `view` the swarm is avoiding (SwarmView::threats).
  static std::vector<ObstacleState> threatsOf(const SwarmView& view);
  /// The obstacles the shield guards (claim() and plan() alike): every perceived one with
  /// shield_all_seen or while none is being avoided, else `threats` (threatsOf(view)).
  const std::vector<ObstacleState>& guardedObstacles(
      const SwarmView& view, const std::vector<ObstacleState>& threats) const;
  /// Adds `o` to the shield's scene: D_obs plus shield_margin where it is holdable, else contact
  /// plus obstacle_margin (shield_contact_unholdable) or nothing.
  void addThreat(const ObstacleState& o, bool holdable, safeguard::Scene& scene) const;
};

}  // namespace e2coop
