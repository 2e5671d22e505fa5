#include "e2coop/planners/e2coop_safeguard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "e2coop/arc.hpp"
#include "e2coop/closest_approach.hpp"

namespace e2coop {
namespace safeguard {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSubsteps = 4;  // samples per planning step along a turn (chord error ~mm)

/// Least |r0 + s dr| over s in [0, 1]: two points moving linearly between samples.
double segmentLeast(const Vec2& r0, const Vec2& dr) { return closestOffset(r0, dr).norm(); }

/// Least |r0 + s dr| over s >= 0: straight relative motion followed to its closest approach.
double rayLeast(const Vec2& r0, const Vec2& dr) {
  const double dd = dr.squaredNorm();
  const double s = dd > 0.0 ? std::max(0.0, -r0.dot(dr) / dd) : 0.0;
  return (r0 + s * dr).norm();
}

/// Where the member is t seconds into a turn at `rate` from `state`.
Vec2 turned(const State& state, double rate, double t) {
  const double length = state.speed * t;
  if (!(length > 0.0)) return state.position;
  return arcPoint(Arc{state.position, state.heading, rate / state.speed, length}, length);
}

/// The least wall margin at point p (infinite without walls).
double wallMargin(const Vec2& p, const std::vector<Wall>& walls) {
  double least = kInf;
  for (const auto& w : walls) least = std::min(least, (p - w.point).dot(w.normal) - w.keep);
  return least;
}

/// The buildings' margin at p: the walls' where they clear it (a lower bound of the true margin),
/// else the true distance's.
double buildingMargin(const Vec2& p, const Scene& scene) {
  const double planes = wallMargin(p, scene.walls);
  if (planes >= 0.0 || !scene.buildings) return planes;
  return scene.buildings(p) - scene.building_keep;
}

constexpr double kLeastMarch = 0.5;  // m: the longest stride a march takes blind (2.5 cm per
                                      // sample at 10 m/s and 0.2 s, as kSubsteps along a turn)

/// The least buildings' margin along the segment from p to p + d, or any value below `floor` once
/// it is known to be below it. The walls' margins are linear along it, so their least is at an
/// end; where they do not clear it, the true distance is marched (sphere tracing: a margin m leaves
/// the next m metres clear; strides of at least kLeastMarch).
double segmentBuildings(const Vec2& p, const Vec2& d, const Scene& scene, double floor) {
  const double planes = std::min(wallMargin(p, scene.walls), wallMargin(p + d, scene.walls));
  if (planes >= 0.0 || !scene.buildings) return planes;
  const double length = d.norm();
  const Vec2 u = length > 0.0 ? Vec2(d / length) : Vec2(1, 0);
  double least = kInf;
  for (double at = 0.0;;) {
    const double m = buildingMargin(p + u * at, scene);
    least = std::min(least, m);
    if (m < 0.0 || least < floor || at >= length) return least;
    at = std::min(length, at + std::max(m, kLeastMarch));
  }
}

/// The least margin of the straight flight from (p, heading) at time t, every threat moved on to t
/// and followed to its closest approach; the buildings until the walls' horizon. Once the margin
/// is known to be below `floor`, any value below it.
double tailMargin(const Vec2& p, double heading, double speed, double t, const Scene& scene,
                  const Family& family, double floor = -kInf) {
  const Vec2 v = speed * Vec2(std::cos(heading), std::sin(heading));
  double least = kInf;
  for (const auto& o : scene.threats) {
    const Vec2 r = p - (o.position + o.velocity * t);
    least = std::min(least, rayLeast(r, v - o.velocity) - o.keep);
  }
  if (least < floor) return least;
  if (!scene.walls.empty() && t < family.wall_horizon)
    least = std::min(least, segmentBuildings(p, v * (family.wall_horizon - t), scene, floor));
  return least;
}

/// The points of one turn (`turned`), the last one made kept: the next stretch starts there and
/// the straight flight after it too, when their times are the same to the bit.
struct Turn {
  const State& state;
  double rate;
  double last_t = std::numeric_limits<double>::quiet_NaN();
  Vec2 last{0, 0};
  Vec2 at(double t) {
    if (t != last_t) {
      last = turned(state, rate, t);
      last_t = t;
    }
    return last;
  }
};

/// The least margin over one stretch of the turn, [t0, t1], sampled kSubsteps times. Once it is
/// known to be below `floor` (at or below, with `or_equal`), any value that is.
double turnMargin(Turn& turn, double t0, double t1, const Scene& scene, const Family& family,
                  double floor = -kInf, bool or_equal = false) {
  double least = kInf;
  Vec2 a = turn.at(t0);
  for (int k = 1; k <= kSubsteps; ++k) {
    if (least < floor || (or_equal && least <= floor)) return least;
    const double ta = t0 + (t1 - t0) * double(k - 1) / kSubsteps;
    const double tb = t0 + (t1 - t0) * double(k) / kSubsteps;
    const Vec2 b = turn.at(tb);
    for (const auto& o : scene.threats) {
      const Vec2 r0 = a - (o.position + o.velocity * ta);
      const Vec2 r1 = b - (o.position + o.velocity * tb);
      least = std::min(least, segmentLeast(r0, r1 - r0) - o.keep);
    }
    if (tb <= family.wall_horizon) least = std::min(least, buildingMargin(b, scene));
    a = b;
  }
  return least;
}

double rateOf(const Family& family, double speed, int k) {
  // 0 first, then outwards alternating sides: the gentle manoeuvres are tried first.
  const int half = std::max(1, family.rates / 2);
  const int side = (k % 2 == 0) ? 1 : -1;
  return side * maxRate(family, speed) * double((k + 1) / 2) / double(half);
}

}  // namespace

double maxRate(const Family& family, double speed) {
  return std::min(family.max_turn_rate, family.max_curvature * std::max(speed, 0.0));
}

double escapeMargin(const State& state, const Scene& scene, double rate, double tau,
                    const Family& family) {
  if (scene.empty()) return kInf;
  const double dt = std::max(family.time_step, 1e-3);
  double least = family.wall_horizon > 0.0 ? buildingMargin(state.position, scene) : kInf;
  double t = 0.0;
  Turn turn{state, rate};
  while (t < tau - 1e-12) {
    const double t1 = std::min(tau, t + dt);
    least = std::min(least, turnMargin(turn, t, t1, scene, family));
    t = t1;
  }
  const double heading = state.heading + rate * tau;
  return std::min(least, tailMargin(turn.at(tau), heading, state.speed, tau, scene, family));
}

double bestEscape(const State& state, const Scene& scene, const Family& family, double enough,
                  double cap) {
  if (scene.empty()) return kInf;
  const double dt = std::max(family.time_step, 1e-3);
  const bool stop = std::isfinite(enough);
  double best = -kInf;
  const int rates = std::max(1, family.rates);
  const double start = family.wall_horizon > 0.0 ? buildingMargin(state.position, scene) : kInf;
  for (int k = 0; k < rates; ++k) {
    const double rate = rateOf(family, state.speed, k);
    const double longest = std::abs(rate) > 1e-12 ? kPi / std::abs(rate) : 0.0;
    // The turn's least margin so far only falls as tau grows: once it is below what is needed
    // (or no better than the best), no longer turn at this rate can do better.
    double turning = start;
    Turn turn{state, rate};
    for (int step = 0;; ++step) {
      const double tau = dt * step;
      if (tau > longest + 1e-9) break;
      // The stretch's margin only decides whether to go on: it may stop short once it does.
      if (step > 0)
        turning = std::min(turning, turnMargin(turn, tau - dt, tau, scene, family,
                                               stop ? enough : best, !stop));
      if (stop ? turning < enough : turning <= best) break;
      const double margin =
          std::min(turning, tailMargin(turn.at(tau), state.heading + rate * tau,
                                       state.speed, tau, scene, family, stop ? enough : best));
      best = std::max(best, margin);
      if ((stop && best >= enough) || best >= cap) return best;
      if (std::abs(rate) <= 1e-12 || !(state.speed > 0.0)) break;  // tau does not matter
    }
  }
  return best;
}

AfterArc flyArc(const Arc& arc, const Scene& scene, double dt) {
  AfterArc after;
  after.state.position = arcEnd(arc);
  after.state.heading = arcEndHeading(arc);
  after.state.speed = dt > 0.0 ? arc.length / dt : 0.0;
  after.scene = scene;
  after.margin = kInf;
  Vec2 a = arc.start;
  for (int k = 1; k <= kSubsteps; ++k) {
    const double fa = double(k - 1) / kSubsteps, fb = double(k) / kSubsteps;
    const Vec2 b = arcPoint(arc, arc.length * fb);
    for (const auto& o : scene.threats) {
      const Vec2 r0 = a - (o.position + o.velocity * (dt * fa));
      const Vec2 r1 = b - (o.position + o.velocity * (dt * fb));
      after.margin = std::min(after.margin, segmentLeast(r0, r1 - r0) - o.keep);
    }
    after.margin = std::min(after.margin, buildingMargin(b, scene));
    a = b;
  }
  for (auto& o : after.scene.threats) o.position += o.velocity * dt;
  return after;
}

bool keepsEscape(const Arc& arc, const Scene& scene, const Family& family) {
  if (scene.empty()) return true;
  const AfterArc after = flyArc(arc, scene, family.time_step);
  return after.margin >= 0.0 && bestEscape(after.state, after.scene, family, 0.0) >= 0.0;
}

}  // namespace safeguard
}  // namespace e2coop
