#include "e2coop/field.hpp"

#include "e2coop/vector_path.hpp"

#include <algorithm>
#include <cmath>

namespace e2coop {

EnvironmentField EnvironmentField::fromSwarm(const std::vector<UavState>& members,
                                             const Vec2& destination,
                                             const std::vector<ObstacleState>& obstacles,
                                             const FieldParams& params) {
  EnvironmentField field;
  if (members.empty()) return field;

  Vec2 centroid = Vec2::Zero();
  double mean_speed = 0.0;
  for (const auto& m : members) {
    centroid += m.position;
    mean_speed += m.speed;
  }
  centroid /= static_cast<double>(members.size());
  mean_speed /= static_cast<double>(members.size());

  double spread = 0.0;
  for (const auto& m : members) spread = std::max(spread, (m.position - centroid).norm());
  const double advance = std::max(params.leader_advance_factor * spread, params.min_leader_advance);
  const double plateau = std::max(params.leader_plateau, params.leader_plateau_ratio * spread);

  const Vec2 to_goal = destination - centroid;
  const double to_goal_norm = to_goal.norm();
  // At the destination the direction is undefined; the leader then coincides with the centroid.
  const Vec2 direction = to_goal_norm > 1e-9 ? Vec2(to_goal / to_goal_norm) : Vec2(Vec2::Zero());
  field.leader_ = centroid + direction * std::min(advance, to_goal_norm);

  double reach = 0.0;
  for (const auto& m : members) reach = std::max(reach, (m.position - field.leader_).norm());
  const double swarm_range = std::max(params.swarm_range_factor * reach, plateau);
  field.add({field.leader_, params.moving_leader ? Vec2(direction * mean_speed) : Vec2(Vec2::Zero()),
             mean_speed, plateau, swarm_range, false, params.continuous});

  for (const auto& o : obstacles) {
    const double strength = std::max(o.velocity.norm(), mean_speed);
    const double inner = params.forbiddenRadius(o.radius);
    const double outer = std::max(params.obstacle_range, inner);
    const Vec2 velocity = params.moving_obstacles ? o.velocity : Vec2(Vec2::Zero());
    field.add({o.position, velocity, strength, inner, outer, true, params.continuous});
  }
  return field;
}

void EnvironmentField::addSource(const FieldSource& source) { add(source); }

void EnvironmentField::add(const FieldSource& source) {
  sources_.push_back(source);
  Lane lane;
  lane.cx = source.center.x();
  lane.cy = source.center.y();
  lane.vx = source.velocity.x();
  lane.vy = source.velocity.y();
  lane.outer2 = source.outer * source.outer;
  lane.inner2 = source.inner * source.inner;
  // phi - 0.0 is phi to the bit (also -0.0), so a source that is not continuous takes off 0.
  lane.offset = source.continuous ? source.strength / (source.outer * source.outer) : 0.0;
  lane.plateau = source.strength / (source.inner * source.inner);
  lane.strength = source.strength;
  lane.inner = source.inner;
  lane.forbidden = source.forbidden;
  lanes_.push_back(lane);
}

namespace {

/// The field's value at q and time t, the forbidden depth, and with kGradient its gradient: one
/// sum for valueAndGradient and valueAndDepth, so that both give the same value to the bit.
template <bool kGradient, class Lane>
double fieldSum(const std::vector<FieldSource>& sources, const std::vector<Lane>& lanes,
                const Vec2& q, double t, Vec2* gradient, double* forbidden_depth) {
  double phi = 0.0;
  if constexpr (kGradient) gradient->setZero();
  double depth = 0.0;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const FieldSource& s = sources[i];
    const Lane& c = lanes[i];
    const Vec2 d = q - (s.center + s.velocity * t);
    const double r2 = d.squaredNorm();
    if (r2 > c.outer2) continue;
    if (s.continuous) phi -= c.offset;
    if (r2 <= c.inner2) {
      phi += c.plateau;  // plateau: flat, no gradient
      if (s.forbidden) depth = std::max(depth, 1.0 - std::sqrt(r2) / s.inner);
      continue;
    }
    // Phi = k / r^2, grad Phi = -2 k / r^4 * (q - c)
    const double inv_r2 = 1.0 / r2;
    const double term = s.strength * inv_r2;
    phi += term;
    if constexpr (kGradient) *gradient -= (2.0 * term * inv_r2) * d;
  }
  if (forbidden_depth) *forbidden_depth = depth;
  return phi;
}

/// One source's share of fieldSum<false> at n points, each branch a select: per point the same
/// operations in the same order as fieldSum (the centre moved by velocity * t, r^2 = dx^2 + dy^2,
/// the offset taken off, then the plateau or k / r^2 added; with kForbidden the deeper depth kept
/// as std::max keeps it), so that every value and depth is the same to the bit.
template <bool kForbidden, class Lane>
inline __attribute__((always_inline)) void sourceBatch(const Lane s, int n,
                                                       const double* __restrict__ xs,
                                                       const double* __restrict__ ys,
                                                       const double* __restrict__ ts,
                                                       double* __restrict__ phi,
                                                       double* __restrict__ depth) {
  // s by value: its numbers stay in registers (a reference could alias the outputs).
  for (int i = 0; i < n; ++i) {
    const double dx = xs[i] - (s.cx + s.vx * ts[i]);
    const double dy = ys[i] - (s.cy + s.vy * ts[i]);
    const double r2 = dx * dx + dy * dy;
    const bool in = !(r2 > s.outer2);
    const bool plate = r2 <= s.inner2;
    const double term = s.strength * (1.0 / r2);  // made for every point, kept where used
    const double added = (phi[i] - s.offset) + (plate ? s.plateau : term);
    phi[i] = in ? added : phi[i];
    if constexpr (kForbidden) {
      const double deeper = 1.0 - std::sqrt(r2) / s.inner;
      depth[i] = (in & plate & (depth[i] < deeper)) ? deeper : depth[i];
    }
  }
}

/// fieldSum<false> at n points: the sources' loop outside, the points' inside (sourceBatch).
/// Inlined into one function per vector path, each compiled for its instruction set.
template <class Lane>
inline __attribute__((always_inline)) void fieldBatch(const Lane* lanes, std::size_t count, int n,
                                                      const double* xs, const double* ys,
                                                      const double* ts, double* phi,
                                                      double* depth) {
  for (int i = 0; i < n; ++i) {
    phi[i] = 0.0;
    depth[i] = 0.0;
  }
  for (std::size_t j = 0; j < count; ++j) {
    if (lanes[j].forbidden)
      sourceBatch<true>(lanes[j], n, xs, ys, ts, phi, depth);
    else
      sourceBatch<false>(lanes[j], n, xs, ys, ts, phi, depth);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
template <class Lane>
__attribute__((target("avx2"))) void fieldBatchAvx2(const Lane* lanes, std::size_t count, int n,
                                                    const double* xs, const double* ys,
                                                    const double* ts, double* phi, double* depth) {
  fieldBatch(lanes, count, n, xs, ys, ts, phi, depth);
}
#endif

}  // namespace

void EnvironmentField::valuesAndDepths(int n, const double* xs, const double* ys, const double* ts,
                                       double* values, double* depths) const {
#if defined(__x86_64__) && defined(__GNUC__)
  if (vectorPath() == VectorPath::Avx2) {
    fieldBatchAvx2(lanes_.data(), lanes_.size(), n, xs, ys, ts, values, depths);
    return;
  }
#endif
  fieldBatch(lanes_.data(), lanes_.size(), n, xs, ys, ts, values, depths);
}

double EnvironmentField::valueAndGradient(const Vec2& q, Vec2& gradient, double t,
                                          double* forbidden_depth) const {
  return fieldSum<true>(sources_, lanes_, q, t, &gradient, forbidden_depth);
}

double EnvironmentField::valueAndDepth(const Vec2& q, double t, double* forbidden_depth) const {
  return fieldSum<false>(sources_, lanes_, q, t, nullptr, forbidden_depth);
}

double EnvironmentField::value(const Vec2& q, double t) const {
  double phi = 0.0;
  for (const auto& s : sources_) {
    const double r2 = (q - (s.center + s.velocity * t)).squaredNorm();
    if (r2 > s.outer * s.outer) continue;
    phi += s.strength / std::max(r2, s.inner * s.inner);
    if (s.continuous) phi -= s.strength / (s.outer * s.outer);
  }
  return phi;
}

Vec2 EnvironmentField::gradient(const Vec2& q, double t) const {
  Vec2 g;
  valueAndGradient(q, g, t);
  return g;
}

}  // namespace e2coop
