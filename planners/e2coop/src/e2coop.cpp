#include "e2coop/planners/e2coop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "e2coop/arc.hpp"
#include "e2coop/closest_approach.hpp"
#include "e2coop/feasibility.hpp"
#include "e2coop/planners/e2coop_adjustment.hpp"
#include "e2coop/planners/e2coop_fitness.hpp"
#include "e2coop/planners/e2coop_vertical.hpp"
#include "e2coop/planners/pso.hpp"

namespace e2coop {

const ParamTable<E2CoopParams>& E2Coop::parameters() {
  using P = E2CoopParams;
  static const ParamTable<P> table =
      ParamTable<P>()
          .add("lambda1", &P::lambda1, 0.5, 0.0, 1.0,
               "weight of the energy term; the safety term gets 1 - lambda1")
          .add("particles", &P::particles, 20, 1, 1000, "PSO particles per member and step")
          .add("iterations", &P::iterations, 8, 0, 1000, "PSO iterations per member and step")
          .add("inertia", &P::inertia, 0.5, 0.0, 1.5, "PSO inertia weight mu0")
          .add("acceleration", &P::acceleration, 1.0, 0.0, 4.0,
               "mu1, mu2 ~ U[0, acceleration] (the paper: 1)")
          .add("arc_samples", &P::arc_samples, 2, 1, 200, "K, field samples per candidate arc")
          .add("horizon_steps", &P::horizon_steps, 8, 1, 100,
               "steps over which a candidate arc is continued to score its safety (1: the paper's C)")
          .add("edge_width", &P::edge_width, 8.0, 0.01, 100.0,
               "sigma, m: width of the smoothed edge of the binary field (with edge_in_field_units, "
               "as measured at an obstacle's forbidden edge)")
          .add("max_curvature", &P::max_curvature, 0.1, 0.0, 10.0,
               "kappa_max, 1/m: largest arc curvature (vehicle's turn limit)")
          .add("max_heading_jump_deg", &P::max_heading_jump_deg, 15.0, 0.0, 90.0,
               "dOmega_max, deg: largest heading change at the junction of two arcs")
          .add("turn_reference_deg", &P::turn_reference_deg, 180.0, 1.0, 3600.0,
               "deg: the turning whose energy term equals a whole arc off the contour")
          .add("bank_weighted", &P::bank_weighted, 1, 0, 1,
               "1: an arc's turning costs sin(bank angle) per radian, a heading jump 1 (the paper's "
               "e_v per arc); 0: every radian alike")
          .add("max_course_deviation_deg", &P::max_course_deviation_deg, 75.0, 0.0, 180.0,
               "deg: arcs point within this of the direction to the destination (180: no limit)")
          .add("adjust_iterations", &P::adjust_iterations, 5, 0, 100,
               "rounds of trajectory adjustment on the planned end points")
          .add("adjust_scaled", &P::adjust_scaled, 1, 0, 1,
               "1: level shift scaled by |grad Phi| (see e2coop_adjustment.hpp); 0: literal eq. 20")
          .add("adjust_gain", &P::adjust_gain, 1.0, 0.0, 100.0,
               "multiplier of the scaled level shift")
          .add("contact_margin", &P::contact_margin, 0.3, 0.0, 100.0,
               "m: the adjustment also keeps members this far beyond body contact when D_v2v "
               "is smaller than that")
          .add("continuous_conflicts", &P::continuous_conflicts, 1, 0, 1,
               "1: whether two members' expected paths come within a separation is judged over "
               "each step as a whole (the closest approach of the two segments), as collisions are "
               "measured; 0: at the step ends only")
          .add("clearance_weight", &P::clearance_weight, 8.0, 0.0, 1000.0,
               "weight of the clearance term (other members, buildings); 0: the paper's fitness")
          .add("separation_margin", &P::separation_margin, 2.0, 0.0, 100.0,
               "m: the clearance term keeps members' centres D_v2v + 2 uav_radius + this apart")
          .add("static_margin", &P::static_margin, 3.0, 0.0, 100.0,
               "m: the clearance term keeps members this far from buildings' surfaces")
          .add("obstacle_margin", &P::obstacle_margin, 3.0, 0.0, 100.0,
               "m: the clearance term keeps members this far beyond body contact with obstacles")
          .add("clearance_horizon", &P::clearance_horizon, 2.0, 0.0, 12.0,
               "s: how far ahead the clearance term looks at members and obstacles (the candidate "
               "flown one step, then straight on)")
          .add("obstacle_range", &P::obstacle_range, 100.0, 1.0, 10000.0,
               "R_o, m: influence range of an obstacle's field")
          .add("leader_plateau", &P::leader_plateau, 1.0, 0.01, 1000.0,
               "m: the swarm field is clamped below this distance to the virtual leader")
          .add("leader_plateau_ratio", &P::leader_plateau_ratio, 0.9, 0.0, 10.0,
               "the swarm field is also clamped below this fraction of the swarm's radius")
          .add("leader_advance_factor", &P::leader_advance_factor, 1.0, 0.0, 100.0,
               "S_adv as a multiple of the farthest member's distance to the swarm centre")
          .add("swarm_range_factor", &P::swarm_range_factor, 1.5, 1.0, 100.0,
               "R_s as a multiple of the farthest member's distance to the leader")
          .add("moving_leader", &P::moving_leader, 1, 0, 1,
               "1: candidate arcs see the swarm field move with the swarm (straight flight keeps "
               "its level); 0: the snapshot")
          .add("moving_obstacles", &P::moving_obstacles, 1, 0, 1,
               "1: candidate arcs see obstacle fields move with their obstacles; 0: the snapshot "
               "(the paper)")
          .add("continuous_field", &P::continuous_field, 1, 0, 1,
               "1: every field falls continuously to 0 at its range (R_o, R_s); 0: the paper's "
               "step there")
          .add("edge_in_field_units", &P::edge_in_field_units, 1, 0, 1,
               "1: the edge is smoothed in field units, edge_width measured at an obstacle's "
               "forbidden edge (faint where the field is flat); 0: in metres everywhere")
          .add("turning_prediction", &P::turning_prediction, 1, 0, 1,
               "1: the clearance term also predicts other members turning on at their arc's "
               "curvature and keeps clear of the closer prediction; 0: straight on only")
          .add("yield_rule", &P::yield_rule, 1, 0, 1,
               "1: of two avoiding members whose plans conflict, only the one the adjustment's "
               "rule sends away plans again; 0: both do")
          .add("speed_choice", &P::speed_choice, 1, 0, 1,
               "1: a particle also chooses the arc's speed, within [min_speed_ratio v_s, v_s] and "
               "max_acceleration; 0: every arc at the member's current speed (the paper)")
          .add("min_speed_ratio", &P::min_speed_ratio, 0.4, 0.05, 1.0,
               "the slowest an avoiding member flies, as a fraction of v_s (speed_choice)")
          .add("max_acceleration", &P::max_acceleration, 3.0, 0.1, 50.0,
               "m/s^2: the largest speed change per second of an avoiding member (speed_choice)")
          .add("power_energy", &P::power_energy, 1, 0, 1,
               "1: the energy term is the electrical energy of the vehicle's power model; 0: the "
               "paper's curvature proxy (both charge speed changes with the power model)")
          .add("keep_d_obs", &P::keep_d_obs, 1, 0, 1,
               "1: the clearance term keeps D_obs plus d_obs_margin from obstacles' surfaces over "
               "obstacle_horizon; 0: only body contact plus obstacle_margin over clearance_horizon")
          .add("d_obs_margin", &P::d_obs_margin, 1.0, 0.0, 100.0,
               "m: beyond D_obs, what keep_d_obs and release_clear keep from an obstacle")
          .add("obstacle_weight", &P::obstacle_weight, 2.0, 0.0, 1000.0,
               "multiplier of an obstacle's share of the clearance term with keep_d_obs")
          .add("obstacle_horizon", &P::obstacle_horizon, 8.0, 0.2, 12.0,
               "s: how far ahead keep_d_obs predicts obstacles (the candidate flown one step, then "
               "straight on at its speed)")
          .add("release_clear", &P::release_clear, 1, 0, 1,
               "1: an avoiding member flies its guidance arc while that arc, flown on, passes every "
               "threat D_obs plus d_obs_margin away (a receding obstacle is released); 0: avoids "
               "until the framework ends the encounter (the paper)")
          .add("release_horizon", &P::release_horizon, 6.0, 0.2, 60.0,
               "s: how far ahead release_clear checks the guidance arc")
          .add("vertical_avoidance", &P::vertical_avoidance, 0, 0, 1,
               "3-D, experimental: 1 lets an avoiding member pass the obstacles over or under on "
               "its guidance arc when the power model prices that below going round and it keeps "
               "the safeguard (e2coop_vertical.hpp); 0: the horizontal plane only. No effect in "
               "2-D")
          .add("pass_behind", &P::pass_behind, 1, 0, 1,
               "1: the search is also seeded with arcs toward each threat's stern (passing behind "
               "it) and, with speed_choice, with slowing down; 0: the straight and previous arcs "
               "only")
          .add("escape_turn_deg", &P::escape_turn_deg, 0.0, 0.0, 180.0,
               "deg: the clearance term sees a candidate keep turning at its curvature until its "
               "heading has changed this much, then straight on (0: straight after one step)")
          .add("d_obs_ramp", &P::d_obs_ramp, 0.0, 0.0, 100.0,
               "m: with keep_d_obs, an obstacle's shortfall counts per this many metres inside "
               "D_obs plus d_obs_margin (0: as a fraction of that distance, like members)")
          .add("d_obs_urgency", &P::d_obs_urgency, 0.0, 0.0, 60.0,
               "s: with keep_d_obs, a predicted shortfall t s ahead counts min(1, this / t) of "
               "itself (0: the closest approach over obstacle_horizon counts in full)")
          .add("speed_trend", &P::speed_trend, 0, 0, 2,
               "obstacles are checked against a candidate that keeps changing its speed as in its "
               "first step, within the speed band (speed_choice): 1 for D_obs and contact, 2 for "
               "contact only; 0: at its first step's speed")
          .add("contact_weight", &P::contact_weight, 10.0, 0.0, 1000.0,
               "multiplier of an obstacle's contact share of the clearance term (body contact "
               "plus obstacle_margin): above the D_obs share, so that keeping D_obs from one "
               "obstacle never buys a collision with another (1: as before)")
          .add("safeguard_shield", &P::safeguard_shield, 1, 0, 1,
               "1: an avoiding member flies only arcs after which some escape (a constant turn at "
               "the guidance's turn-rate limit, then straight) keeps D_obs plus shield_margin from "
               "every threat, else the nearest arc that does (docs/e2coop.md); 0: the PSO's arc")
          .add("shield_margin", &P::shield_margin, 0.5, 0.0, 100.0,
               "m: beyond D_obs, what the safeguard shield keeps from an obstacle's surface (and "
               "beyond body contact from a building's)")
          .add("shield_wall_horizon", &P::shield_wall_horizon, 6.0, 0.0, 60.0,
               "s: how long the safeguard shield's escapes must keep off the buildings near the "
               "member (0: buildings ignored, as by the feasibility criterion)")
          .add("shield_exact_buildings", &P::shield_exact_buildings, 1, 0, 1,
               "1: where the nearby buildings' tangent half-planes do not clear an escape's "
               "point, the safeguard shield asks the buildings' true distance; 0: half-planes only")
          .add("shield_holdable_only", &P::shield_holdable_only, 1, 0, 1,
               "1: the safeguard shield guards a threat only if D_obs from it was holdable when "
               "the member first saw it (the feasibility criterion's test); 0: every threat")
          .add("shield_all_seen", &P::shield_all_seen, 1, 0, 1,
               "1: the safeguard shield guards every perceived obstacle (holdable when first seen); "
               "0: only the threats being avoided")
          .add("shield_contact_unholdable", &P::shield_contact_unholdable, 1, 0, 1,
               "1: an obstacle the shield does not guard for D_obs (not holdable when first seen) "
               "is still guarded against contact plus obstacle_margin; 0: not guarded at all")
          .add("shield_rejudge_speed", &P::shield_rejudge_speed, 0.5, 0.0, 100.0,
               "m/s: when an obstacle's perceived velocity has moved this much from the one its "
               "holdability was judged on (a track that began at rest), judge it again on the "
               "first sight's geometry with the new velocity; 0: judged once, at first sight")
          .add("shield_rejudge_unholdable", &P::shield_rejudge_unholdable, 0, 0, 1,
               "1: an obstacle judged not holdable is judged again at every step, from the "
               "member's present state, and guarded for D_obs from the first step it is holdable; "
               "0: not holdable for the rest of the encounter")
          .add("shield_noise_margin", &P::shield_noise_margin, 0.0, 0.0, 100.0,
               "m: the safeguard shield keeps this much farther from an obstacle once the swarm's "
               "view of it has jumped (it was more than 1 um from where the previous step's view, "
               "flown on, put it: a noisy track; never under perfect sensing)")
          .add("shield_recover", &P::shield_recover, 1, 0, 1,
               "1: where no candidate keeps an escape with shield_margin, the safeguard shield "
               "flies, of those keeping one at D_obs, the best by fitness among those that win back "
               "the most of the margin (within shield_recover_tolerance); 0: the best by fitness")
          .add("shield_recover_tolerance", &P::shield_recover_tolerance, 0.0, 0.0, 100.0,
               "m: with shield_recover, how much less of the margin than the best candidate's a "
               "candidate may win back and still be chosen for its fitness")
          .add("shield_sigma_margin", &P::shield_sigma_margin, 0.0, 0.0, 10.0,
               "the safeguard shield keeps this many standard deviations of an obstacle's "
               "perceived position (its least certain axis) beyond shield_margin, given up with "
               "the margin where no escape keeps it (0: the track's uncertainty ignored; perfect "
               "sensing has none)")
          .add("shield_nominal", &P::shield_nominal, 1, 0, 1,
               "1: a member the shared guidance flies (nominal mode) is planned by E2Coop for the "
               "step whenever the guidance arc would leave it no escape from the obstacles the "
               "shield guards; 0: the guidance flies it (the paper)")
          .add("shield_lost_tolerance", &P::shield_lost_tolerance, 0.25, 0.0, 100.0,
               "m: where no escape is left, the safeguard shield keeps the planned arc unless its "
               "best escape comes this much closer to a threat than the best candidate's")
          .add("linger_weight", &P::linger_weight, 0.25, 0.0, 100.0,
               "with keep_d_obs, multiplier of the cost of flying along with an obstacle near it "
               "(its relative speed below linger_speed_ratio v_s within D_obs plus d_obs_margin "
               "plus linger_band); 0: off")
          .add("linger_speed_ratio", &P::linger_speed_ratio, 0.4, 0.0, 10.0,
               "the relative speed, as a fraction of v_s, below which flying near an obstacle "
               "costs (linger_weight)")
          .add("linger_band", &P::linger_band, 5.0, 0.0, 100.0,
               "m: how far beyond D_obs plus d_obs_margin flying along with an obstacle costs "
               "(linger_weight)");
  return table;
}

E2Coop::E2Coop() : params_(parameters().defaults()) {}

FitnessOptions E2Coop::fitnessOptions(const Params& params) {
  FitnessOptions options;
  options.lambda1 = params.lambda1;
  options.edge_width = params.edge_width;
  options.samples = params.arc_samples;
  options.horizon = params.horizon_steps;
  options.turn_reference = params.turn_reference_deg * M_PI / 180.0;
  options.bank_weighted = params.bank_weighted != 0;
  options.clearance_weight = params.clearance_weight;
  options.static_margin = params.static_margin;
  options.escape_turn = params.escape_turn_deg * M_PI / 180.0;
  options.power_energy = params.power_energy != 0;
  return options;
}

double E2Coop::edgeGradient(double speed, double d_s) {
  // The slope of the field at the edge, at the swarm's speed (its weakest).
  return 2.0 * std::max(speed, 1e-3) / (d_s * d_s * d_s);
}

void E2Coop::reset(const PlanningContext& context, std::uint64_t seed) {
  context_ = context;
  vehicle_ = EnergyModel(context.vehicle);
  rngs_.clear();
  holdable_.clear();
  jitter_.clear();
  vertical_targets_.clear();
  for (std::size_t i = 0; i < context.formation_offsets.size(); ++i)
    rngs_.emplace_back(Rng::derive(seed, i));
}

FieldParams E2Coop::fieldParams() const {
  FieldParams f;
  f.d_obs = std::max(context_.d_obs, 1e-3);
  f.uav_radius = context_.uav_radius;  // D_obs is kept from the obstacle's surface
  f.obstacle_range = params_.obstacle_range;
  f.leader_plateau = params_.leader_plateau;
  f.leader_plateau_ratio = params_.leader_plateau_ratio;
  f.leader_advance_factor = params_.leader_advance_factor;
  f.swarm_range_factor = params_.swarm_range_factor;
  f.moving_leader = params_.moving_leader != 0;
  f.moving_obstacles = params_.moving_obstacles != 0;
  f.continuous = params_.continuous_field != 0;
  return f;
}

double E2Coop::ownLevel(const EnvironmentField& field, const UavState& member,
                        const std::vector<ObstacleState>& obstacles) const {
  const FieldParams params = fieldParams();
  double level = field.value(member.position);
  for (const auto& o : obstacles) {
    const double d_s = params.forbiddenRadius(o.radius);
    const Vec2 rel = member.position - o.position;
    const double d = rel.norm();
    if (d >= d_s) continue;
    const Vec2 out = d > 1e-9 ? Vec2(rel / d) : Vec2(std::cos(member.heading + M_PI),
                                                     std::sin(member.heading + M_PI));
    // Just outside the edge, where the field starts to fall off.
    level = std::min(level, field.value(o.position + out * d_s * 1.001));
  }
  return level;
}

Arc E2Coop::planMember(const EnvironmentField& field, const UavState& member, const Arc& previous,
                       double level, Rng& rng, const Clearances* clearances,
                       double edge_radius, const std::vector<ObstacleState>* threats,
                       ShieldRequest* shield) const {
  const double dt = context_.time_step;
  const double length = member.speed * dt;
  const double jump_max = params_.max_heading_jump_deg * M_PI / 180.0;
  const double heading = arcEndHeading(previous);
  const bool speed_choice = params_.speed_choice != 0 && dt > 0.0;

  FitnessOptions options = fitnessOptions(params_);
  if (speed_choice || params_.power_energy != 0) {
    options.vehicle = &vehicle_;
    options.cruise_speed = context_.cruise_speed;
    options.entry_speed = member.speed;
  }
  if (params_.edge_in_field_units)
    options.edge_gradient =
        edgeGradient(member.speed, edge_radius > 0.0 ? edge_radius : fieldParams().d_obs);
  // The speed band of this step: [min_speed_ratio v_s, v_s] (and the simulator's limit), within
  // max_acceleration of the present speed.
  const double vs = context_.cruise_speed;
  const double dv = params_.max_acceleration * dt;
  double v_lo = std::max(params_.min_speed_ratio * vs, member.speed - dv);
  double v_hi = std::min(std::min(vs, context_.max_speed), member.speed + dv);
  v_hi = std::max(v_hi, v_lo);
  if (speed_choice && params_.speed_trend != 0) {
    options.speed_trend = true;
    options.min_speed = std::min(params_.min_speed_ratio * vs, v_lo);
    options.max_speed = std::max(std::min(vs, context_.max_speed), v_hi);
  }
  // No candidate of this step is faster (the PSO's band, the shield's present and slower speeds):
  // the clearance term may skip the bodies beyond every such candidate's reach.
  options.speed_bound = std::max(v_hi, member.speed);
  const ArcFitness fitness(field, member.position, heading, level, length, dt, options, clearances);
  // The safeguard shield, if asked for, ranks its candidates by this fitness.
  auto shielded = [&](const Arc& arc, const std::function<double(const Arc&)>& score) {
    if (shield == nullptr || shield->scene == nullptr) return arc;
    const Shielded out = shieldArc(member, arc, *shield->scene, shield->conflicts, score);
    shield->outcome = out.outcome;
    return out.arc;
  };

  // omega's interval: within the junction's jump of the current heading and, where possible, within
  // the course limit of the direction to the destination (a member never plans to fly backwards
  // when the limit is below 90 deg); a member already beyond the limit turns back at the jump rate.
  const Vec2 to_goal = context_.destination - member.position;
  const double course = std::atan2(to_goal.y(), to_goal.x());
  const double limit = params_.max_course_deviation_deg * M_PI / 180.0;
  const double offset = wrapAngle(heading - course);
  double w_lo = offset - jump_max, w_hi = offset + jump_max;
  if (limit < M_PI) {
    w_lo = std::max(w_lo, -limit);
    w_hi = std::min(w_hi, limit);
    if (w_lo > w_hi) w_lo = w_hi = offset > 0 ? offset - jump_max : offset + jump_max;
  }
  // Seeds: the straight continuation and the continuation of the previous arc's curvature; with
  // pass_behind also the arcs toward the threats' sterns (and, choosing speed, slowing down).
  const double straight = course + std::clamp(offset, w_lo, w_hi);
  std::vector<double> sterns;
  if (params_.pass_behind != 0 && threats != nullptr) {
    const FieldParams fp = fieldParams();
    for (const auto& o : *threats) {
      const double v = o.velocity.norm();
      if (v < 1e-6) continue;
      const Vec2 stern = o.position - o.velocity / v * (fp.forbiddenRadius(o.radius) + params_.d_obs_margin);
      const Vec2 to = stern - member.position;
      if (to.squaredNorm() < 1e-12) continue;
      sterns.push_back(course + std::clamp(wrapAngle(std::atan2(to.y(), to.x()) - course), w_lo, w_hi));
    }
  }
  pso::Options o;
  o.particles = params_.particles;
  o.iterations = params_.iterations;
  o.inertia = params_.inertia;
  o.acceleration = params_.acceleration;
  const double jump_lo = offset - jump_max, jump_hi = offset + jump_max;
  // The course limit must not hold a member on a way into a building or another member: when the
  // best arc within it is crowded, the arcs beyond it (within the junction's jump) are searched too.
  auto crowded = [&](double omega, double kappa, double speed) {
    return clearances != nullptr && (w_lo > jump_lo || w_hi < jump_hi) &&
           fitness.clearanceTerm(omega, kappa, speed) > 0.25;
  };
  // One search over [omega, kappa] (the paper's) or [omega, kappa, v]: within the course limit,
  // then, if the best arc there is crowded, within the junction's jump.
  auto search = [&](const auto& lo, const auto& hi, const auto& seeds, auto&& evaluate,
                    auto&& speed_of) {
    using V = std::decay_t<decltype(lo)>;
    constexpr int D = int(V::RowsAtCompileTime);
    auto best = pso::minimise<D>(evaluate, lo, hi, seeds, o, rng);
    if (crowded(best.best[0], best.best[1], speed_of(best.best))) {
      V wide_lo = lo, wide_hi = hi;
      wide_lo[0] = course + jump_lo;
      wide_hi[0] = course + jump_hi;
      const auto wide = pso::minimise<D>(evaluate, wide_lo, wide_hi, {best.best}, o, rng);
      if (wide.value < best.value) best = wide;
    }
    return best.best;
  };
  if (!speed_choice) {
    using V = Eigen::Vector2d;
    std::vector<V> seeds = {V(straight, 0.0), V(straight, previous.curvature)};
    for (double w : sterns) seeds.emplace_back(w, 0.0);
    const V best = search(V(course + w_lo, -params_.max_curvature),
                          V(course + w_hi, params_.max_curvature), seeds,
                          [&](const V& xi) { return fitness(xi[0], xi[1]); },
                          [&](const V&) { return member.speed; });
    return shielded({member.position, wrapAngle(best[0]), best[1], length},
                    [&](const Arc& a) { return fitness(a.heading, a.curvature); });
  }
  // Choosing speed too: [omega, kappa, v] within the speed band and the acceleration limit.
  using V = Eigen::Vector3d;
  const double v0 = std::clamp(member.speed, v_lo, v_hi);
  std::vector<V> seeds = {V(straight, 0.0, v0), V(straight, previous.curvature, v0)};
  if (params_.pass_behind != 0) seeds.emplace_back(straight, 0.0, v_lo);
  for (double w : sterns) seeds.emplace_back(w, 0.0, v0);
  const V best = search(V(course + w_lo, -params_.max_curvature, v_lo),
                        V(course + w_hi, params_.max_curvature, v_hi), seeds,
                        [&](const V& xi) { return fitness(xi[0], xi[1], xi[2]); },
                        [](const V& xi) { return xi[2]; });
  return shielded({member.position, wrapAngle(best[0]), best[1], best[2] * dt},
                  [&](const Arc& a) { return fitness(a.heading, a.curvature, a.length / dt); });
}

bool E2Coop::clearOf(const UavState& member, const Arc& guidance,
                     const std::vector<ObstacleState>& threats) const {
  const double dt = context_.time_step;
  if (!(dt > 0.0)) return false;
  const FieldParams fp = fieldParams();
  const int steps = std::max(1, int(std::ceil(params_.release_horizon / dt - 1e-9)));
  const double end = guidance.heading + guidance.curvature * guidance.length;
  const Vec2 step = guidance.length * Vec2(std::cos(end), std::sin(end));
  for (const auto& o : threats) {
    const double keep = fp.forbiddenRadius(o.radius) + params_.d_obs_margin;
    // Over the guidance arc (its chord), then straight on: the least distance of two points
    // moving linearly over each step.
    Vec2 a = member.position, b = o.position;
    for (int h = 1; h <= steps; ++h) {
      const Vec2 a1 = h == 1 ? arcEnd(guidance) : Vec2(a + step);
      const Vec2 b1 = b + o.velocity * dt;
      if (closestOffset(a, a1, b, b1).norm() < keep) return false;
      a = a1;
      b = b1;
    }
  }
  // Nor may the guidance arc lead into a building (it is not separated from buildings for an
  // avoiding member): its end and the straight continuation keep static_margin from every wall
  // within reach.
  const auto walls = nearbyWalls(member);
  Vec2 a = arcEnd(guidance);
  for (int h = 1; h <= std::max(1, params_.horizon_steps); ++h) {
    for (const auto& w : walls)
      if ((a - w.point).dot(w.normal) < params_.static_margin) return false;
    a += step;
  }
  return true;
}

safeguard::Family E2Coop::shieldFamily() const {
  safeguard::Family family;
  family.max_turn_rate = context_.max_turn_rate;
  family.time_step = context_.time_step;
  family.wall_horizon = params_.shield_wall_horizon;
  family.max_curvature = params_.max_curvature;
  return family;
}

E2Coop::Shielded E2Coop::shieldArc(const UavState& member, const Arc& planned,
                                   const safeguard::Scene& scene,
                                   const std::function<Conflict(const Arc&, bool)>& conflicts,
                                   const std::function<double(const Arc&)>& score) const {
  const double dt = context_.time_step;
  const safeguard::Family family = shieldFamily();
  if (scene.empty() || !(dt > 0.0) || safeguard::keepsEscape(planned, scene, family))
    return {planned, Shielded::Kept};
  // The candidates, best by score first.
  const double vs = std::max(context_.cruise_speed, 1e-3);
  const double planned_speed = planned.length / dt;
  // The present speed too: with the present heading and the family's rates it continues every
  // escape the previous step kept (the induction of e2coop_safeguard.hpp).
  std::vector<double> speeds = {planned_speed};
  if (std::abs(member.speed - planned_speed) > 1e-9) speeds.push_back(member.speed);
  if (params_.speed_choice != 0) {
    const double slowest =
        std::max(params_.min_speed_ratio * vs, member.speed - params_.max_acceleration * dt);
    if (slowest < std::min(planned_speed, member.speed) - 1e-9) speeds.push_back(slowest);
  }
  const double jump = params_.max_heading_jump_deg * M_PI / 180.0;
  const double headings[] = {planned.heading, member.heading, member.heading - jump,
                             member.heading + jump};
  std::vector<std::pair<double, Arc>> candidates;
  const int half = std::max(1, family.rates / 2);
  for (double v : speeds) {
    if (!(v > 0.0)) continue;
    for (double h : headings)
      for (int k = -half; k <= half; ++k) {
        const double kappa = safeguard::maxRate(family, v) * double(k) / double(half) / v;
        const Arc arc{member.position, wrapAngle(h), kappa, v * dt};
        candidates.emplace_back(score(arc), arc);
      }
  }
  candidates.emplace_back(score(planned), planned);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // With shield_margin; then, the margin used up, with D_obs itself; then with the threats alone
  // (the criterion's view: the buildings' half-planes are a conservative stand-in, and where they
  // leave no escape an escape past them is still better than none).
  safeguard::Scene bare = scene;
  for (auto& o : bare.threats) o.keep -= params_.shield_margin + o.uncertainty;
  for (auto& w : bare.walls) w.keep -= params_.shield_margin;
  bare.building_keep -= params_.shield_margin;
  const safeguard::Scene open = scene.threatsOnly();
  const safeguard::Scene* tiers[] = {&scene, &bare, &open};
  // `bare` only lowers keep distances (shield_margin >= 0, and every threat's uncertainty >= 0:
  // shield_sigma_margin >= 0 and sigma >= 0), so every margin in it is at least the
  // same margin in `scene`, rounding included: an arc without an escape in `bare` has none in
  // `scene`. Each candidate's `bare` answer is found once, first, and spares the `scene` search of
  // the arcs it rules out.
  std::vector<signed char> bare_keeps(candidates.size(), -1);
  auto keepsBare = [&](std::size_t k) {
    if (bare_keeps[k] < 0)
      bare_keeps[k] = safeguard::keepsEscape(candidates[k].second, bare, family) ? 1 : 0;
    return bare_keeps[k] == 1;
  };
  // How close the best escape after a candidate comes to the full keep distances (scene's margin:
  // below 0 where the candidate has no escape with shield_margin). The escape is judged from the
  // arc's end on: a member already inside the margin (a noisy track's jump) has the same shortfall
  // at the start of every candidate, and what differs is how much of it each wins back.
  auto recovered = [&](const Arc& arc) {
    const safeguard::AfterArc after = safeguard::flyArc(arc, scene, dt);
    return safeguard::bestEscape(after.state, after.scene, family,
                                 std::numeric_limits<double>::infinity());
  };
  for (const safeguard::Scene* tier : tiers) {
    if (tier == &open && scene.walls.empty()) break;
    // shield_recover: where shield_margin is used up (a noisy track's jump, or the PSO riding the
    // margin's edge), of the candidates that keep an escape at D_obs the best by score among those
    // that win back the most of the margin, within shield_recover_tolerance of the best.
    if (tier == &bare && params_.shield_recover != 0) {
      std::vector<double> values(candidates.size(), 0.0);
      std::vector<bool> eligible(candidates.size(), false);
      double best_value = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        if (!keepsBare(k) || conflicts(candidates[k].second, !bare.buildings) != Conflict::None)
          continue;
        eligible[k] = true;
        values[k] = recovered(candidates[k].second);
        best_value = std::max(best_value, values[k]);
      }
      const double enough = best_value - params_.shield_recover_tolerance;
      for (std::size_t k = 0; k < candidates.size(); ++k)
        if (eligible[k] && values[k] >= enough) return {candidates[k].second, Shielded::Escaped};
    }
    const Arc* yielding = nullptr;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const auto& c = candidates[k];
      const bool keeps = tier == &bare    ? keepsBare(k)
                         : tier == &scene ? keepsBare(k) && safeguard::keepsEscape(c.second, scene, family)
                                          : safeguard::keepsEscape(c.second, *tier, family);
      if (!keeps) continue;
      // Escapes judged on the buildings' true distance keep off them; the others are kept from
      // heading towards them by the conflict test.
      const Conflict conflict = conflicts(c.second, tier == &open || !tier->buildings);
      if (conflict == Conflict::None) return {c.second, Shielded::Escaped};
      if (conflict == Conflict::Members && yielding == nullptr) yielding = &c.second;
    }
    if (yielding != nullptr) return {*yielding, Shielded::Yield};
  }
  // No candidate keeps an escape (the encounter is lost, or the way out is blocked). What counts
  // now is coming no closer than need be: each candidate's value is the least margin its best
  // escape from the threats keeps. The planned arc stays unless it gives up more than
  // shield_lost_tolerance against the best; else the best by score within that of the best.
  // A candidate whose arc alone keeps less than `floor` has a value below it (its margin is at most
  // the arc's), and that value is returned as the arc's; the search for its best escape stops at
  // the arc's margin, which it cannot exceed.
  auto value = [&](const Arc& arc, double floor) {
    const safeguard::AfterArc after = safeguard::flyArc(arc, open, dt);
    if (after.margin < floor) return after.margin;
    return std::min(after.margin, safeguard::bestEscape(after.state, after.scene, family,
                                                        std::numeric_limits<double>::infinity(),
                                                        after.margin));
  };
  std::vector<double> values(candidates.size(), -std::numeric_limits<double>::infinity());
  double best_value = value(planned, -std::numeric_limits<double>::infinity());
  const double planned_value = best_value;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (conflicts(candidates[k].second, true) != Conflict::None) continue;
    // Below the best so far less the tolerance, a value can neither be the best nor be chosen.
    values[k] = value(candidates[k].second, best_value - params_.shield_lost_tolerance);
    best_value = std::max(best_value, values[k]);
  }
  const double enough = best_value - params_.shield_lost_tolerance;
  if (planned_value >= enough) return {planned, Shielded::Lost};
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (values[k] >= enough) return {candidates[k].second, Shielded::Lost};
  return {planned, Shielded::Lost};
}

EnvironmentField E2Coop::fieldFor(const SwarmView& view) const {
  return EnvironmentField::fromSwarm(view.members, context_.destination, view.obstacles,
                                     fieldParams());
}

void E2Coop::updateJitter(const SwarmView& view) {
  // m: a jump of the view beyond rounding (the simulator's own step is repeated to the bit here,
  // but a build that contracts the multiply-add differently may round differently).
  constexpr double kJump = 1e-6;
  const double dt = context_.time_step;
  for (const auto& o : view.obstacles) {
    TrackJitter& t = jitter_[o.id];
    if (t.step >= 0 && t.step == view.step - 1 &&
        (o.position - (t.position + t.velocity * dt)).norm() > kJump)
      t.noisy = true;
    t.step = view.step;
    t.position = o.position;
    t.velocity = o.velocity;
  }
}

bool E2Coop::guardsForD_obs(int member, int obstacle) const {
  const auto it = holdable_.find({member, obstacle});
  return it == holdable_.end() || it->second.holdable;
}

double E2Coop::noiseMargin(int obstacle) const {
  const auto it = jitter_.find(obstacle);
  return it != jitter_.end() && it->second.noisy ? params_.shield_noise_margin : 0.0;
}

bool E2Coop::judgeHold(const UavState& member, const ObstacleState& o,
                       HoldJudgement& judgement) const {
  const auto seen = holdable_.find(std::make_pair(member.id, o.id));
  // A tracked obstacle is first seen at rest (its track's velocity starts at 0) and its velocity
  // settles over the next steps: judged on the first sight's geometry again once the velocity has
  // moved (never under perfect sensing, where it is right from the start).
  const bool rejudge = seen != holdable_.end() && params_.shield_rejudge_speed > 0.0 &&
                       params_.shield_holdable_only != 0 &&
                       (o.velocity - seen->second.velocity).norm() > params_.shield_rejudge_speed;
  // One not holdable when first seen may become holdable later (the member has turned, or the
  // obstacle has passed in front of it): from then on it is guarded, and the judgement's geometry
  // is that step's.
  const bool upgrade = seen != holdable_.end() && !rejudge && !seen->second.holdable &&
                       params_.shield_rejudge_unholdable != 0;
  if (seen != holdable_.end() && !rejudge && !upgrade) return false;
  if (rejudge) {
    judgement = seen->second;
  } else {
    judgement.member = member;
    judgement.obstacle = o.position;
  }
  judgement.velocity = o.velocity;
  const UavState& m = judgement.member;
  EncounterLimits limits;
  limits.required_distance = fieldParams().forbiddenRadius(o.radius);
  limits.max_turn_rate = context_.max_turn_rate;
  limits.time_step = context_.time_step;
  // Buildings left out: an encounter they alone make unholdable is still guarded (the shield's
  // escapes keep off the buildings near the member as well as they can).
  judgement.holdable =
      params_.shield_holdable_only == 0 ||
      canHoldSafeguard({m.position, m.heading, m.speed, judgement.obstacle, o.velocity, {}, {}},
                       limits);
  return !(upgrade && !judgement.holdable);  // still not holdable: as it was judged
}

void E2Coop::addThreat(const ObstacleState& o, bool holdable, safeguard::Scene& scene) const {
  const double noise = noiseMargin(o.id);
  const double uncertainty = params_.shield_sigma_margin * o.position_sigma;
  if (holdable)
    scene.threats.push_back({o.position, o.velocity,
                             fieldParams().forbiddenRadius(o.radius) + params_.shield_margin +
                                 noise + uncertainty,
                             uncertainty});
  else if (params_.shield_contact_unholdable != 0)
    scene.threats.push_back({o.position, o.velocity,
                             o.radius + context_.uav_radius + params_.obstacle_margin + noise +
                                 uncertainty,
                             uncertainty});
}

std::vector<ObstacleState> E2Coop::threatsOf(const SwarmView& view) {
  std::vector<ObstacleState> threats;
  for (int j : view.threats) threats.push_back(view.obstacles[std::size_t(j)]);
  return threats;
}

const std::vector<ObstacleState>& E2Coop::guardedObstacles(
    const SwarmView& view, const std::vector<ObstacleState>& threats) const {
  return params_.shield_all_seen != 0 || threats.empty() ? view.obstacles : threats;
}

namespace {

/// 3-D: whether obstacle `o` stays vertically beyond the safeguard (d_obs_vertical, from the two
/// bodies' surfaces) of member `m` until their horizontal closest approach, both holding their
/// climb rates (the member its guidance's, `climb_rate`): then the member, planning in the plane,
/// has nothing to guard against it. The vertical gap is linear in time, so its ends bound it.
bool verticallyClear(const UavState& m, double climb_rate, const ObstacleState& o,
                     const PlanningContext& c) {
  const Vec2 r = o.position - m.position;
  const Vec2 v = o.velocity - m.speed * Vec2(std::cos(m.heading), std::sin(m.heading));
  const double vv = v.squaredNorm();
  const double t = vv > 0.0 ? std::max(0.0, -r.dot(v) / vv) : 0.0;
  auto gap = [&](double s) {
    return std::abs((o.altitude + o.climb_rate * s) - (m.altitude + climb_rate * s)) -
           0.5 * o.height - o.radius - c.uav_radius;
  };
  return std::min(gap(0.0), gap(t)) > c.d_obs_vertical;
}

/// 3-D: whether `member`, flying `arc` and then straight on while climbing at `rate` until it
/// reaches `target` (then level), keeps every threat beyond `keep` (D_obs plus the d_obs margin,
/// from the surfaces) in the safeguard's metric (vertical offsets d_obs / d_obs_vertical times)
/// over `steps` steps: checked at four points a step, each short of `keep` by half the scaled
/// relative motion between points (the distance moves no faster), so that no pass between them is
/// missed.
bool climbClearOf(const UavState& member, const Arc& arc, double rate, double target,
                  const std::vector<ObstacleState>& threats, double keep_margin, int steps,
                  const PlanningContext& c) {
  const double dt = c.time_step;
  const double k = c.d_obs > 0.0 && c.d_obs_vertical > 0.0 ? c.d_obs / c.d_obs_vertical : 1.0;
  const double end = arc.heading + arc.curvature * arc.length;
  const Vec2 step = arc.length * Vec2(std::cos(end), std::sin(end));
  constexpr int kPoints = 4;
  auto at = [&](double t) {  // the member at time t (s)
    const double h = t / dt;
    const Vec2 p = h <= 1.0 ? arcPoint(arc, arc.length * h) : Vec2(arcEnd(arc) + step * (h - 1.0));
    double z = member.altitude + rate * t;
    z = rate > 0.0 ? std::min(z, std::max(target, member.altitude))
                   : std::max(z, std::min(target, member.altitude));
    return std::make_pair(p, z);
  };
  for (const auto& o : threats) {
    const double keep = c.d_obs + keep_margin;
    auto surface = [&](const Vec2& p, double z, double t) {
      return surfaceDistance3(p - (o.position + o.velocity * t),
                              z - (o.altitude + o.climb_rate * t), o.radius, 0.5 * o.height,
                              c.uav_radius, k);
    };
    auto [p0, z0] = at(0.0);
    double d0 = surface(p0, z0, 0.0);
    for (int m = 1; m <= steps * kPoints; ++m) {
      const double t = dt * m / kPoints;
      const auto [p1, z1] = at(t);
      const double d1 = surface(p1, z1, t);
      const Vec2 moved = (p1 - p0) - o.velocity * (dt / kPoints);
      const double rose = (z1 - z0) - o.climb_rate * (dt / kPoints);
      const double motion = std::sqrt(moved.squaredNorm() + rose * rose * k * k);
      if (0.5 * (d0 + d1 - motion) < keep) return false;
      p0 = p1, z0 = z1, d0 = d1;
    }
  }
  return true;
}

}  // namespace

void E2Coop::claim(const SwarmView& view, std::vector<bool>& claimed) const {
  const std::size_t n = view.members.size();
  if (params_.safeguard_shield == 0 || params_.shield_nominal == 0 || view.obstacles.empty() ||
      view.nominal.size() != n || claimed.size() != n)
    return;
  // The obstacles plan() would guard (the threats, or with shield_all_seen every perceived one),
  // each judged as plan() judges it: the judgement so far, or the one plan() would make now (not
  // kept: plan() makes its own when it first guards the pair).
  const std::vector<ObstacleState> threats = threatsOf(view);
  const auto& guarded = guardedObstacles(view, threats);
  const safeguard::Family family = shieldFamily();
  for (std::size_t i = 0; i < n; ++i) {
    if (view.modes[i] != Mode::Nominal) continue;
    safeguard::Scene scene;
    for (const auto& o : guarded) {
      // 3-D: an obstacle that passes above or below is no reason to take the member over.
      if (context_.three_d &&
          verticallyClear(view.members[i], view.nominal[i].climb * view.members[i].speed, o,
                          context_))
        continue;
      HoldJudgement judgement;
      bool holdable = guardsForD_obs(view.members[i].id, o.id);
      if (judgeHold(view.members[i], o, judgement)) holdable = judgement.holdable;
      addThreat(o, holdable, scene);
    }
    // The guidance keeps off the buildings itself: the escapes are judged on the obstacles.
    if (!scene.empty() && !safeguard::keepsEscape(view.nominal[i], scene, family))
      claimed[i] = true;
  }
}

void E2Coop::plan(const SwarmView& view, std::vector<Arc>& arcs) {
  const std::size_t n = view.members.size();
  if (params_.shield_noise_margin > 0.0) updateJitter(view);
  const EnvironmentField field = fieldFor(view);
  const std::vector<ObstacleState> threats = threatsOf(view);
  const auto& avoided = threats.empty() ? view.obstacles : threats;

  std::vector<AdjustmentInput> inputs(n);
  std::vector<double> base(n), edge_radius(n, 0.0);
  const FieldParams field_params = fieldParams();
  for (std::size_t i = 0; i < n; ++i) {
    const UavState& m = view.members[i];
    Vec2 g;
    inputs[i].id = m.id;
    inputs[i].position = m.position;
    inputs[i].speed = m.speed;
    inputs[i].level = field.valueAndGradient(m.position, g);
    inputs[i].gradient_norm = g.norm();
    double nearest = std::numeric_limits<double>::infinity();
    double nearest_edge = std::numeric_limits<double>::infinity();
    for (const auto& o : avoided) {
      const double d = (m.position - o.position).norm();
      nearest = std::min(nearest, d);
      // The forbidden edge nearest the member sets the edge's slope (planMember).
      const double d_s = field_params.forbiddenRadius(o.radius);
      if (std::abs(d - d_s) < nearest_edge) {
        nearest_edge = std::abs(d - d_s);
        edge_radius[i] = d_s;
      }
    }
    inputs[i].obstacle_distance = nearest;
    base[i] = ownLevel(field, m, view.obstacles);
  }

  levels_.assign(n, std::numeric_limits<double>::quiet_NaN());
  adjustments_.assign(n, 0.0);
  const bool scaled = params_.adjust_scaled != 0;
  // D_v2v is measured between the bodies' surfaces: the adjustment keeps the centres D_v2v plus
  // both radii apart, and at least contact plus a margin.
  const double separation = 2.0 * context_.uav_radius +
                            std::max(context_.d_v2v, params_.contact_margin);

  // Where every member is expected over the clearance horizon: its arc of this step (nominal
  // members their guidance arc, avoiding members their previous curvature at first, then their arc
  // of the last round), then straight on.
  const bool clearing = params_.clearance_weight > 0.0;
  const int steps = std::clamp(int(std::ceil(params_.clearance_horizon / context_.time_step - 1e-9)), 1, 64);
  std::vector<std::vector<Vec2>> predicted(n), turning(n);
  const bool turning_on = params_.turning_prediction != 0;
  // An arc's end points over the horizon: its own end, then straight on at its length per step.
  auto straightOn = [&](const Arc& arc, std::vector<Vec2>& path) {
    path.resize(std::size_t(steps));
    path[0] = arcEnd(arc);
    const double end = arc.heading + arc.curvature * arc.length;
    const Vec2 step = arc.length * Vec2(std::cos(end), std::sin(end));
    for (int h = 1; h < steps; ++h) path[std::size_t(h)] = path[std::size_t(h - 1)] + step;
  };
  auto predict = [&](std::size_t j, const Arc& arc) {
    straightOn(arc, predicted[j]);
    if (turning_on) {
      auto& bent = turning[j];
      bent.resize(std::size_t(steps));
      const Arc on{arc.start, arc.heading, arc.curvature, arc.length * steps};
      for (int h = 1; h <= steps; ++h) bent[std::size_t(h - 1)] = arcPoint(on, arc.length * h);
    }
  };
  std::vector<Clearances> clearances(n);
  if (clearing && n > 0) {
    // The swarm's mean motion per step: the frame in which members flying in formation keep small
    // boxes, for the clearance term's culling (Clearances::drift; its value does not depend on it).
    Vec2 drift = Vec2::Zero();
    for (const UavState& m : view.members)
      drift += m.speed * Vec2(std::cos(m.heading), std::sin(m.heading));
    drift *= context_.time_step / double(n);
    for (auto& c : clearances) c.drift = drift;
  }
  if (clearing) {
    for (std::size_t j = 0; j < n; ++j) {
      const UavState& m = view.members[j];
      predict(j, view.modes[j] == Mode::Avoiding
                     ? Arc{m.position, m.heading, view.previous_arcs[j].curvature, m.speed * context_.time_step}
                     : view.nominal[j]);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (view.modes[i] == Mode::Avoiding) clearances[i].walls = nearbyWalls(view.members[i]);
  }
  const double sep = separationDistance();
  // The obstacles the swarm perceives, at constant velocity: with keep_d_obs each is kept D_obs
  // (plus d_obs_margin) away over obstacle_horizon, else only clear of contact over the clearance
  // horizon.
  const bool keep = params_.keep_d_obs != 0;
  const int obstacle_steps =
      keep ? std::clamp(int(std::ceil(params_.obstacle_horizon / context_.time_step - 1e-9)), 1, 64)
           : steps;
  std::vector<Clearances::Body> obstacle_bodies;
  std::vector<int> body_obstacle;  // which obstacle each body is
  std::vector<std::vector<Vec2>> obstacle_paths(clearing ? view.obstacles.size() : 0);
  if (clearing) {
    for (std::size_t j = 0; j < view.obstacles.size(); ++j) {
      const ObstacleState& o = view.obstacles[j];
      for (int h = 1; h <= obstacle_steps; ++h)
        obstacle_paths[j].push_back(o.position + o.velocity * (context_.time_step * h));
      // Contact (plus obstacle_margin), as with every body: never capped.
      Clearances::Body b;
      b.start = o.position;
      b.separation = context_.uav_radius + o.radius + params_.obstacle_margin;
      b.weight = params_.contact_weight;
      b.speed_trend = params_.speed_trend != 0;
      b.straight_on = true;
      b.path = &obstacle_paths[j];
      obstacle_bodies.push_back(b);
      body_obstacle.push_back(int(j));
      if (keep) {
        // D_obs (plus d_obs_margin), per d_obs_ramp metres, at most one ramp's worth: kept as
        // firmly as the planner can without being pushed into a building or a member.
        b.separation = field_params.forbiddenRadius(o.radius) + params_.d_obs_margin;
        b.weight = params_.obstacle_weight;
        b.ramp = params_.d_obs_ramp;
        if (b.ramp > 0.0) b.cap = 1.0;
        b.urgency = params_.d_obs_urgency;
        b.speed_trend = params_.speed_trend == 1;
        b.linger_speed = params_.linger_speed_ratio * context_.cruise_speed;
        b.linger_band = params_.linger_band;
        b.linger_weight = params_.linger_weight;
        obstacle_bodies.push_back(b);
        body_obstacle.push_back(int(j));
      }
    }
  }
  auto neighbours = [&](std::size_t i) {
    auto& out = clearances[i].bodies;
    out.clear();
    const double reach_i = view.members[i].speed * context_.time_step * steps;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double reach = reach_i + view.members[j].speed * context_.time_step * steps + sep;
      if ((view.members[i].position - view.members[j].position).norm() < reach)
        out.push_back({view.members[j].position, &predicted[j], sep, true,
                       turning_on ? &turning[j] : nullptr});
    }
    const double obstacle_reach =
        view.members[i].speed * context_.time_step * obstacle_steps;
    for (std::size_t j = 0; j < obstacle_bodies.size(); ++j) {
      const auto& b = obstacle_bodies[j];
      const double travel = view.obstacles[std::size_t(body_obstacle[j])].velocity.norm() *
                            context_.time_step * obstacle_steps;
      if ((view.members[i].position - b.start).norm() < obstacle_reach + travel + b.separation)
        out.push_back(b);
    }
  };
  // Whether member i's planned arc, continued, comes within the separation of another's and i is
  // the one of the pair to plan again. With yield_rule, of two avoiding members the one the
  // adjustment's rule sends away (movesAway) plans again and the other keeps its arc, so the one
  // that gives way plans against a plan that stays put (both planning again against each other's
  // previous plan can swerve to the same side, round after round); a member in conflict with one
  // that is not avoiding always plans again.
  const bool yield_rule = params_.yield_rule != 0;
  // How close two members' expected paths come (continuous_conflicts: over each step as a whole).
  const bool continuous = params_.continuous_conflicts != 0;
  // Members whose arc keeps their escape only if others make way (Shielded::Yield) this step.
  std::vector<bool> urgent(n, false);
  // A member keeping its escape only because others make way (the shield's Yield) has the right of
  // way: it does not plan again for a conflict with one that has not, and the other always does.
  auto crowded = [&](std::size_t i, bool yielding) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || predicted[j].empty()) continue;
      if (urgent[i] && !urgent[j]) continue;
      if (yielding && view.modes[j] == Mode::Avoiding && !urgent[j] &&
          !movesAway(inputs[i], inputs[j]))
        continue;
      if (pathsClosest(view.members[i].position, predicted[i], view.members[j].position,
                       predicted[j], continuous) < sep)
        return true;
    }
    return false;
  };

  // The safeguard shield: the threats with the distance it keeps, and whether a candidate arc of
  // member i runs into another member's expected path or towards a building it is near.
  const bool shield = params_.safeguard_shield != 0;
  const safeguard::Family family = shieldFamily();
  // With shield_holdable_only, whether each member could hold D_obs from each obstacle is judged
  // once, the first time the shield guards it for that member, by the feasibility criterion itself
  // (feasibility.hpp; on the perceived state): the shield guards only the encounters that were
  // holdable when they began, and spends nothing on one that never was (the planner still avoids
  // it through the field and the clearance term).
  // With shield_all_seen every perceived obstacle is guarded, not only the threats being avoided:
  // one that becomes a threat later then finds the member with an escape from it as well.
  const auto& guarded = guardedObstacles(view, threats);
  if (shield)
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& o : guarded) {
        HoldJudgement judgement;
        if (judgeHold(view.members[i], o, judgement))
          holdable_[std::make_pair(view.members[i].id, o.id)] = judgement;
      }
  // Each avoiding member's scene: its holdable guarded obstacles, and the buildings it could reach
  // within the walls' horizon (their nearest surfaces), kept its radius plus shield_margin away.
  std::vector<safeguard::Scene> scenes(shield ? n : 0);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (view.modes[i] != Mode::Avoiding) continue;
    for (const auto& o : guarded)
      addThreat(o, holdable_[std::make_pair(view.members[i].id, o.id)].holdable, scenes[i]);
    if (context_.world == nullptr || scenes[i].threats.empty() || !(family.wall_horizon > 0.0))
      continue;
    const double wall_keep = context_.uav_radius + params_.shield_margin;
    // The escapes start after the step's arc: over the step and the walls' horizon after it.
    const double reach =
        context_.max_speed * (family.wall_horizon + context_.time_step) + wall_keep;
    for (const auto& plane : context_.world->nearbySurfaces(view.members[i].position, reach))
      scenes[i].walls.push_back({plane.surface, plane.normal, wall_keep});
    if (params_.shield_exact_buildings != 0 && !scenes[i].walls.empty()) {
      scenes[i].buildings = [world = context_.world](const Vec2& p) {
        return world->staticClearance(p);
      };
      scenes[i].building_keep = wall_keep;
    }
  }
  // Whether a candidate arc of member i, then straight on, runs within D_v2v of another member's
  // expected path (or within contact plus contact_margin: Conflict::Contact) or closer than
  // static_margin to a building, and closer than it is now. Members are kept apart as firmly as
  // the adjustment keeps them (`separation`: D_v2v, or contact plus contact_margin), not by the
  // clearance term's wider separation, which would leave two members squeezed by an obstacle no
  // escape.
  const double contact_separation = 2.0 * context_.uav_radius + params_.contact_margin;
  std::vector<Vec2> path;  // reused by every candidate of the step
  auto conflicts = [&](std::size_t i, const Arc& arc, bool buildings) {
    straightOn(arc, path);
    if (buildings)
      for (const auto& w : clearances[i].walls) {
        const double now = (view.members[i].position - w.point).dot(w.normal);
        for (const Vec2& p : path) {
          const double d = (p - w.point).dot(w.normal);
          if (d < params_.static_margin && d < now) return Conflict::Contact;
        }
      }
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || predicted[j].empty()) continue;
      least = std::min(least, pathsClosest(arc.start, path, view.members[j].position, predicted[j],
                                           continuous));
    }
    return least >= separation ? Conflict::None
           : least >= contact_separation ? Conflict::Members
                                         : Conflict::Contact;
  };
  std::vector<bool> released(n, false);
  std::vector<double> vertical_rate(n, std::numeric_limits<double>::quiet_NaN());
  // 3-D, vertical_avoidance: an avoiding member the vertical choice sends over or under the
  // obstacles (e2coop_vertical.hpp; every perceived one, not only the threats: its guidance arc
  // passes them all) flies its guidance arc while climbing (or descending) to the chosen
  // altitude, provided that keeps the safeguard from every perceived obstacle over the release
  // horizon and runs into no other member's expected path; the others plan in the plane below.
  if (context_.three_d && params_.vertical_avoidance != 0 && view.nominal.size() == n) {
    VerticalLimits limits;
    limits.time_step = context_.time_step;
    limits.d_obs = context_.d_obs;
    limits.d_obs_vertical = context_.d_obs_vertical;
    limits.uav_radius = context_.uav_radius;
    limits.floor = context_.altitude_floor;
    limits.ceiling = context_.altitude_ceiling;
    limits.margin = params_.d_obs_margin;
    limits.max_climb_rate = context_.vehicle.max_climb_rate;
    limits.max_descent_rate = context_.vehicle.max_descent_rate;
    limits.max_vertical_accel = context_.vehicle.max_vertical_accel;
    const double dt = context_.time_step;
    const int release_steps = std::max(1, int(std::ceil(params_.release_horizon / dt - 1e-9)));
    // A commitment ends when its member no longer avoids (the guidance returns it).
    for (std::size_t i = 0; i < n; ++i)
      if (view.modes[i] != Mode::Avoiding) vertical_targets_.erase(view.members[i].id);
    for (std::size_t i = 0; i < n; ++i) {
      if (view.modes[i] != Mode::Avoiding) continue;
      const UavState& m = view.members[i];
      // Against every obstacle the swarm perceives: the guidance arc passes them all.
      // (straight on, and on the heading its guidance arc turns it to)
      const VerticalChoice choice =
          chooseVertical(m, view.obstacles, limits, vehicle_, arcEndHeading(view.nominal[i]));
      // A vertical choice commits the member to it. One begun is kept (to the end of its
      // avoidance) even where going round is now the cheaper estimate or the conflicts have
      // changed, and is only raised (over) or lowered (under) by a later choice the same way.
      auto committed = vertical_targets_.find(m.id);
      if (choice.vertical) {
        if (committed == vertical_targets_.end())
          committed = vertical_targets_.emplace(m.id, VerticalEscape{choice.target, choice.over}).first;
        else if (committed->second.over == choice.over)
          committed->second.target = choice.over ? std::max(committed->second.target, choice.target)
                                                 : std::min(committed->second.target, choice.target);
      }
      if (committed == vertical_targets_.end()) continue;
      const double target = committed->second.target;
      // The rate that gets there a step before the first pass, within the vehicle's rates.
      const double dz = target - m.altitude;
      const double time = std::max(choice.deadline - dt, dt);
      const double rate =
          std::clamp(dz / time, -limits.max_descent_rate, limits.max_climb_rate);
      vertical_rate[i] = rate;
      Arc arc = view.nominal[i];
      arc.climb = arc.length > 0.0 ? rate * dt / arc.length : 0.0;
      // Where the guidance arc would not keep the safeguard, the member plans in the plane below
      // and keeps climbing to the committed altitude (the end of plan()).
      if (!climbClearOf(m, arc, rate, target, view.obstacles, params_.d_obs_margin,
                        release_steps, context_))
        continue;
      if (clearing) {
        const std::vector<Vec2> before = predicted[i], bent_before = turning[i];
        predict(i, arc);
        if (crowded(i, false)) {
          predicted[i] = before;
          turning[i] = bent_before;
          continue;
        }
      }
      released[i] = true;
      arcs[i] = arc;
    }
  }
  // release_clear: a member whose guidance arc passes every threat at a safe distance flies it
  // (while no other member's plan runs into it: see the rounds below).
  if (params_.release_clear != 0 && view.nominal.size() == n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (view.modes[i] != Mode::Avoiding || released[i] ||
          !clearOf(view.members[i], view.nominal[i], avoided))
        continue;
      // (clearOf has kept the guidance arc off the buildings; its escapes are judged on the
      // threats, and with shield_exact_buildings on the buildings too.)
      if (shield &&
          !safeguard::keepsEscape(view.nominal[i],
                                  params_.shield_exact_buildings != 0 ? scenes[i]
                                                                      : scenes[i].threatsOnly(),
                                  family))
        continue;
      if (clearing) {
        // Nor into another member: the guidance arc of an avoiding member is not separated from
        // the others, so it is released only while it keeps clear of every other's expected path.
        const std::vector<Vec2> before = predicted[i], bent_before = turning[i];
        predict(i, view.nominal[i]);
        if (crowded(i, false)) {
          predicted[i] = before;
          turning[i] = bent_before;
          continue;
        }
      }
      released[i] = true;
      arcs[i] = view.nominal[i];
    }
  }

  // Round 0: the paper's adjustment from the current positions.
  std::vector<double> delta = levelAdjustments(inputs, separation, scaled, params_.adjust_gain);
  std::vector<bool> replan(n, true);
  for (std::size_t i = 0; i < n; ++i) replan[i] = !released[i];
  for (int round = 0;; ++round) {
    if (clearing)
      for (std::size_t i = 0; i < n; ++i)
        if (view.modes[i] == Mode::Avoiding && replan[i]) neighbours(i);
    for (std::size_t i = 0; i < n; ++i) {
      if (view.modes[i] != Mode::Avoiding || !replan[i]) continue;
      adjustments_[i] += delta[i];
      levels_[i] = base[i] + adjustments_[i];
      ShieldRequest request;
      if (shield) {
        request.scene = &scenes[i];
        request.conflicts = [&, i](const Arc& candidate, bool buildings) {
          return conflicts(i, candidate, buildings);
        };
      }
      arcs[i] = planMember(field, view.members[i], view.previous_arcs[i], levels_[i], rngs_[i],
                           clearing ? &clearances[i] : nullptr, edge_radius[i], &avoided,
                           shield ? &request : nullptr);
      urgent[i] = request.outcome == Shielded::Yield;
      released[i] = false;
    }
    if (clearing)
      for (std::size_t i = 0; i < n; ++i)
        if (view.modes[i] == Mode::Avoiding) predict(i, arcs[i]);
    if (round >= params_.adjust_iterations) break;
    // Further rounds: adjust again where the planned end points are still too close, and plan
    // again the members whose arcs run into another's.
    std::vector<AdjustmentInput> predicted_ends = inputs;
    for (std::size_t i = 0; i < n; ++i) predicted_ends[i].position = arcEnd(arcs[i]);
    delta = levelAdjustments(predicted_ends, separation, scaled, params_.adjust_gain);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      // A released member keeps its guidance arc unless another's plan runs into it.
      replan[i] = view.modes[i] == Mode::Avoiding &&
                  ((!released[i] && delta[i] != 0.0) || (clearing && crowded(i, yield_rule)));
      any = any || replan[i];
    }
    if (!any) break;
  }
  // 3-D: a member committed to a vertical escape climbs (or descends) to it on whatever arc it
  // flies.
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isnan(vertical_rate[i]) && arcs[i].length > 0.0)
      arcs[i].climb = vertical_rate[i] * context_.time_step / arcs[i].length;
}

double E2Coop::separationDistance() const {
  // D_v2v between the surfaces: the centres keep it plus both radii.
  return context_.d_v2v + 2.0 * context_.uav_radius + params_.separation_margin;
}

std::vector<Clearances::Wall> E2Coop::nearbyWalls(const UavState& member) const {
  std::vector<Clearances::Wall> walls;
  if (context_.world == nullptr || params_.static_margin <= 0.0) return walls;
  const double reach = member.speed * context_.time_step * std::max(1, params_.horizon_steps);
  for (const auto& plane : context_.world->nearbySurfaces(member.position, params_.static_margin + reach))
    walls.push_back({plane.surface, plane.normal});
  return walls;
}

}  // namespace e2coop
