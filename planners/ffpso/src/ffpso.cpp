#include "e2coop/planners/ffpso.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "e2coop/arc.hpp"
#include "e2coop/planners/next_position.hpp"

namespace e2coop {
namespace {

constexpr double kDeg = M_PI / 180.0;

using next_position::Body;
using next_position::unit;

/// The reach set R_i of one step: step lengths in [l_min, l_max], directions heading + a with
/// a in [a_lo, a_hi] (polar coordinates about the member).
struct Reach {
  Vec2 origin;
  double heading, l_min, l_max, a_lo, a_hi;

  Vec2 point(double offset, double length) const {
    return origin + length * unit(heading + offset);
  }
  /// P_R: clamps the step length and the direction of x about the origin.
  Vec2 project(const Vec2& x) const {
    const Vec2 r = x - origin;
    const double l = r.norm();
    const double offset = l > 1e-12 ? wrapAngle(std::atan2(r.y(), r.x()) - heading) : 0.0;
    return point(std::clamp(offset, a_lo, a_hi), std::clamp(l, l_min, l_max));
  }
};

}  // namespace

const ParamTable<FFPSOParams>& FFPSO::parameters() {
  using P = FFPSOParams;
  static const ParamTable<P> table = next_position::withSafetyRequirement(
      ParamTable<P>()
          .add("particles", &P::particles, 24, 1, 1000, "PSO particles per member and step")
          .add("iterations", &P::iterations, 6, 0, 1000, "PSO iterations per member and step")
          .add("inertia", &P::inertia, 0.5, 0.0, 1.5, "PSO inertia weight w")
          .add("acceleration", &P::acceleration, 1.0, 0.0, 4.0,
               "mu1, mu2 ~ U[0, acceleration] (personal- and global-best terms)")
          .add("initial_velocity", &P::initial_velocity, 0.1, 0.0, 1.0,
               "initial particle speed per axis, as a fraction of one step's reach")
          .add("obstacle_gain", &P::obstacle_gain, 200.0, 0.0, 1e6,
               "k_o, m^2: force-field gain of obstacles, k_o (1/d - 1/R_o) per iteration")
          .add("obstacle_range", &P::obstacle_range, 60.0, 0.1, 1e4,
               "R_o, m: an obstacle's force field acts within this distance")
          .add("member_gain", &P::member_gain, 30.0, 0.0, 1e6,
               "k_u, m^2: force-field gain of the other members, k_u (1/d - 1/R_u) per iteration")
          .add("member_range", &P::member_range, 10.0, 0.1, 1e4,
               "R_u, m: another member's force field acts within this distance")
          .add("distance_floor", &P::distance_floor, 0.1, 1e-6, 100.0,
               "m: distances to force-field sources are clamped below at this (1/d stays finite)")
          .add("max_heading_jump_deg", &P::max_heading_jump_deg, 45.0, 0.0, 90.0,
               "deg: largest heading change at the junction of two arcs")
          .add("max_curvature", &P::max_curvature, 0.1, 0.0, 10.0,
               "1/m: largest arc curvature (vehicle's turn limit)")
          .add("max_course_deviation_deg", &P::max_course_deviation_deg, 75.0, 0.0, 180.0,
               "deg: steps point within this of the direction to the goal (180: no limit)")
          .add("min_speed_ratio", &P::min_speed_ratio, 0.8, 0.0, 1.0,
               "slowest step as a fraction of the cruise speed (fastest: the cruise speed)"),
      26.0);
  return table;
}

FFPSO::FFPSO() : params_(parameters().defaults()) {}

void FFPSO::reset(const PlanningContext& context, std::uint64_t seed) {
  context_ = context;
  rngs_.clear();
  for (std::size_t i = 0; i < context.formation_offsets.size(); ++i)
    rngs_.emplace_back(Rng::derive(seed, i));
}

Vec2 FFPSO::goal(std::size_t member) const {
  return context_.destination + context_.formation_offsets.at(member);
}

Vec2 FFPSO::force(const Vec2& x, const std::vector<Body>& obstacles,
                  const std::vector<Vec2>& members) const {
  Vec2 f = Vec2::Zero();
  // One source at s whose distances enter the law shifted by `shift` (the fair field, see header).
  auto add = [&](const Vec2& s, double shift, double gain, double range) {
    const Vec2 r = x - s;
    const double n = r.norm();
    if (gain == 0.0 || n - shift >= range) return;
    const double d = std::max(n - shift, params_.distance_floor);
    // Direction away from the source; a particle on the source itself is pushed along +x.
    const Vec2 away = n > 1e-12 ? Vec2(r / n) : Vec2(1.0, 0.0);
    f += gain * (1.0 / d - 1.0 / range) * away;
  };
  for (const Body& o : obstacles)
    add(o.position,
        next_position::fieldShift(context_, o, params_.fair_safety != 0,
                                  params_.calibrated_clearance),
        params_.obstacle_gain, params_.obstacle_range);
  for (const Vec2& m : members) add(m, 0.0, params_.member_gain, params_.member_range);
  return f;
}

Arc FFPSO::planMember(const UavState& member, const Arc& previous, const Vec2& goal,
                      const std::vector<Body>& obstacles, const std::vector<Vec2>& members,
                      Rng& rng) const {
  const double l_max = context_.cruise_speed * context_.time_step;
  const double jump = params_.max_heading_jump_deg * kDeg;
  Reach reach;
  reach.origin = member.position;
  reach.heading = arcEndHeading(previous);
  reach.l_max = l_max;
  reach.l_min = params_.min_speed_ratio * l_max;
  const double cone = jump + params_.max_curvature * reach.l_min / 2.0;
  // Directions: within the cone of the heading and, where possible, within the course limit of the
  // direction to the goal; a member already beyond the limit turns back at the cone's rate.
  const Vec2 to_goal = goal - member.position;
  const double course = std::atan2(to_goal.y(), to_goal.x());
  const double off = wrapAngle(reach.heading - course);  // current deviation from the course
  const double limit = params_.max_course_deviation_deg * kDeg;
  reach.a_lo = std::max(-cone, -limit - off);
  reach.a_hi = std::min(cone, limit - off);
  if (reach.a_lo > reach.a_hi) reach.a_lo = reach.a_hi = off > 0 ? -cone : cone;

  // The fair configuration ranks candidates by the safety requirement first
  // (safety_requirement.hpp).
  const next_position::SafetyRequirement safety(context_, obstacles, params_.fair_safety != 0);
  auto fitness = [&](const Vec2& x) { return safety.rank(x, (x - goal).norm()); };
  const std::size_t n = std::size_t(std::max(1, params_.particles));
  std::vector<Vec2> x(n), v(n), pbest(n);
  std::vector<double> f(n), pbest_f(n, std::numeric_limits<double>::infinity());
  Vec2 gbest = reach.point(0.0, l_max);
  double gbest_f = std::numeric_limits<double>::infinity();
  auto evaluate = [&](std::size_t k) {
    f[k] = fitness(x[k]);
    if (f[k] < pbest_f[k]) {
      pbest_f[k] = f[k];
      pbest[k] = x[k];
    }
    if (f[k] < gbest_f) {
      gbest_f = f[k];
      gbest = x[k];
    }
  };

  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0) {
      x[k] = reach.point(std::clamp(0.0, reach.a_lo, reach.a_hi), l_max);
    } else if (k == 1) {
      x[k] = reach.point(std::clamp(-off, reach.a_lo, reach.a_hi), l_max);
    } else {
      const double offset = rng.uniform(reach.a_lo, reach.a_hi);
      const double length = rng.uniform(reach.l_min, reach.l_max);
      x[k] = reach.point(offset, length);
    }
    const double v0 = params_.initial_velocity * l_max;
    v[k] = Vec2(rng.uniform(-v0, v0), rng.uniform(-v0, v0));
    pbest[k] = x[k];
    evaluate(k);
  }
  for (int it = 0; it < params_.iterations; ++it) {
    for (std::size_t k = 0; k < n; ++k) {
      const double mu1 = rng.uniform(0.0, params_.acceleration);
      const double mu2 = rng.uniform(0.0, params_.acceleration);
      v[k] = params_.inertia * v[k] + mu1 * (pbest[k] - x[k]) + mu2 * (gbest - x[k]) +
             force(x[k], obstacles, members);
      const double speed = v[k].norm();
      if (speed > l_max) v[k] *= l_max / speed;
      const Vec2 moved = x[k] + v[k];
      const Vec2 projected = reach.project(moved);
      if ((projected - moved).squaredNorm() > 0.0) v[k] = projected - x[k];
      x[k] = projected;
      evaluate(k);
    }
  }
  // The member flies to its best particle as it stands now (see the header: not the memory).
  const std::size_t chosen = std::size_t(std::min_element(f.begin(), f.end()) - f.begin());
  const Vec2 r = x[chosen] - member.position;
  const double offset =
      std::clamp(wrapAngle(std::atan2(r.y(), r.x()) - reach.heading), reach.a_lo, reach.a_hi);
  const double length = std::clamp(r.norm(), reach.l_min, reach.l_max);
  return next_position::arcToward(member.position, reach.heading, offset, length, jump,
                                  params_.max_curvature);
}

void FFPSO::plan(const SwarmView& view, std::vector<Arc>& arcs) {
  next_position::forEachAvoiding(
      view, context_.time_step,
      [&](std::size_t i, const std::vector<Body>& obstacles, const std::vector<Vec2>& others) {
        arcs[i] = planMember(view.members[i], view.previous_arcs[i], goal(i), obstacles, others,
                             rngs_[i]);
      });
}

}  // namespace e2coop
