#include "e2coop/planners/ppso.hpp"

#include <algorithm>
#include <cmath>

#include "e2coop/arc.hpp"
#include "e2coop/planners/next_position.hpp"
#include "e2coop/planners/pso.hpp"

namespace e2coop {
namespace {

constexpr double kDeg = M_PI / 180.0;

using next_position::Body;
using next_position::unit;

}  // namespace

const ParamTable<PPSOParams>& PPSO::parameters() {
  using P = PPSOParams;
  static const ParamTable<P> table = next_position::withSafetyRequirement(
      ParamTable<P>()
          .add("particles", &P::particles, 24, 1, 1000, "PSO particles per member and step")
          .add("iterations", &P::iterations, 6, 0, 1000, "PSO iterations per member and step")
          .add("inertia", &P::inertia, 0.5, 0.0, 1.5, "PSO inertia weight w")
          .add("acceleration", &P::acceleration, 1.0, 0.0, 4.0,
               "mu1, mu2 ~ U[0, acceleration] (personal- and global-best terms)")
          .add("initial_velocity", &P::initial_velocity, 0.1, 0.0, 1.0,
               "initial particle speed per dimension, as a fraction of the box width")
          .add("attraction_gain", &P::attraction_gain, 1.0, 0.0, 1e6,
               "k_a, 1/m: conic attraction to the member's destination, k_a |q - g|")
          .add("obstacle_gain", &P::obstacle_gain, 2e4, 0.0, 1e9,
               "k_o, m^2: obstacle repulsion k_o/2 (1/d - 1/rho_o)^2 (Khatib's FIRAS)")
          .add("obstacle_range", &P::obstacle_range, 60.0, 0.1, 1e4,
               "rho_o, m: an obstacle's repulsive field acts within this distance")
          .add("member_gain", &P::member_gain, 500.0, 0.0, 1e9,
               "k_u, m^2: repulsion of the other members k_u/2 (1/d - 1/rho_u)^2")
          .add("member_range", &P::member_range, 20.0, 0.1, 1e4,
               "rho_u, m: another member's repulsive field acts within this distance")
          .add("smoothing_gain", &P::smoothing_gain, 3.0, 0.0, 1e6,
               "k_s: smoothing field k_s/2 |q - q_ahead|^2 / l_max^2 about the straight "
               "continuation")
          .add("distance_floor", &P::distance_floor, 0.1, 1e-6, 100.0,
               "m: distances to repulsive sources are clamped below at this (1/d stays finite)")
          .add("max_heading_jump_deg", &P::max_heading_jump_deg, 45.0, 0.0, 90.0,
               "deg: largest heading change at the junction of two arcs")
          .add("max_curvature", &P::max_curvature, 0.1, 0.0, 10.0,
               "1/m: largest arc curvature (vehicle's turn limit)")
          .add("max_course_deviation_deg", &P::max_course_deviation_deg, 75.0, 0.0, 180.0,
               "deg: steps point within this of the direction to the goal (180: no limit)")
          .add("min_speed_ratio", &P::min_speed_ratio, 0.8, 0.0, 1.0,
               "slowest step as a fraction of the cruise speed (fastest: the cruise speed)"),
      16.0);
  return table;
}

PPSOField::PPSOField(const PPSOParams& params, const PlanningContext& context, const Vec2& goal,
                     const std::vector<Body>& obstacles, const std::vector<Vec2>& members,
                     const Vec2& ahead, double step)
    : params_(params),
      context_(context),
      goal_(goal),
      obstacles_(obstacles),
      members_(members),
      ahead_(ahead),
      inv_step2_(step > 0.0 ? 1.0 / (step * step) : 0.0) {}

double PPSOField::firas(double n, double gain, double range) const {
  if (gain == 0.0 || n >= range) return 0.0;
  const double e = 1.0 / std::max(n, params_.distance_floor) - 1.0 / range;
  return 0.5 * gain * e * e;
}

double PPSOField::attraction(const Vec2& q) const {
  return params_.attraction_gain * (q - goal_).norm();
}
double PPSOField::obstacleRepulsion(const Vec2& q) const {
  double u = 0.0;
  for (const Body& o : obstacles_) {
    const double shift = next_position::fieldShift(context_, o, params_.fair_safety != 0,
                                                   params_.calibrated_clearance);
    u += firas((q - o.position).norm() - shift, params_.obstacle_gain, params_.obstacle_range);
  }
  return u;
}
double PPSOField::memberRepulsion(const Vec2& q) const {
  double u = 0.0;
  for (const Vec2& m : members_)
    u += firas((q - m).norm(), params_.member_gain, params_.member_range);
  return u;
}
double PPSOField::smoothing(const Vec2& q) const {
  return 0.5 * params_.smoothing_gain * (q - ahead_).squaredNorm() * inv_step2_;
}
double PPSOField::operator()(const Vec2& q) const {
  return attraction(q) + obstacleRepulsion(q) + memberRepulsion(q) + smoothing(q);
}

PPSO::PPSO() : params_(parameters().defaults()) {}

void PPSO::reset(const PlanningContext& context, std::uint64_t seed) {
  context_ = context;
  rngs_.clear();
  for (std::size_t i = 0; i < context.formation_offsets.size(); ++i)
    rngs_.emplace_back(Rng::derive(seed, i));
}

Vec2 PPSO::goal(std::size_t member) const {
  return context_.destination + context_.formation_offsets.at(member);
}

Arc PPSO::planMember(const UavState& member, const Arc& previous, const Vec2& goal,
                     const std::vector<Body>& obstacles, const std::vector<Vec2>& members,
                     Rng& rng) const {
  const double l_max = context_.cruise_speed * context_.time_step;
  const double l_min = params_.min_speed_ratio * l_max;
  const double jump = params_.max_heading_jump_deg * kDeg;
  const double cone = jump + params_.max_curvature * l_min / 2.0;
  const double heading = arcEndHeading(previous);
  const Vec2& p = member.position;
  const PPSOField field(params_, context_, goal, obstacles, members, p + l_max * unit(heading),
                        l_max);
  // The fair configuration ranks candidates by the safety requirement first
  // (safety_requirement.hpp).
  const next_position::SafetyRequirement safety(context_, obstacles, params_.fair_safety != 0);
  auto fitness = [&](const Vec2& q) { return safety.rank(q, field(q)); };

  // Directions: within the cone of the heading and, where possible, within the course limit of the
  // direction to the goal; a member already beyond the limit turns back at the cone's rate.
  const Vec2 to_goal = goal - p;
  const double course = std::atan2(to_goal.y(), to_goal.x());
  const double off = wrapAngle(heading - course);  // current deviation from the course
  const double limit = params_.max_course_deviation_deg * kDeg;
  double a_lo = std::max(-cone, -limit - off), a_hi = std::min(cone, limit - off);
  if (a_lo > a_hi) a_lo = a_hi = off > 0 ? -cone : cone;

  using V = Eigen::Vector2d;
  const std::vector<V> seeds = {V(std::clamp(0.0, a_lo, a_hi), l_max),
                                V(std::clamp(-off, a_lo, a_hi), l_max)};
  pso::Options o;
  o.particles = params_.particles;
  o.iterations = params_.iterations;
  o.inertia = params_.inertia;
  o.acceleration = params_.acceleration;
  o.initial_velocity = params_.initial_velocity;
  const auto best =
      pso::minimise<2>([&](const V& xi) { return fitness(p + xi[1] * unit(heading + xi[0])); },
                       V(a_lo, l_min), V(a_hi, l_max), seeds, o, rng);
  return next_position::arcToward(p, heading, best.best[0], best.best[1], jump,
                                  params_.max_curvature);
}

void PPSO::plan(const SwarmView& view, std::vector<Arc>& arcs) {
  next_position::forEachAvoiding(
      view, context_.time_step,
      [&](std::size_t i, const std::vector<Body>& obstacles, const std::vector<Vec2>& others) {
        arcs[i] = planMember(view.members[i], view.previous_arcs[i], goal(i), obstacles, others,
                             rngs_[i]);
      });
}

}  // namespace e2coop
