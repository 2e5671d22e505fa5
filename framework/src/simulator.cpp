#include "e2coop/simulator.hpp"

#include "e2coop/box.hpp"
#include "e2coop/feasibility.hpp"
#include "e2coop/reference_flight.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "e2coop/arc.hpp"
#include "e2coop/closest_approach.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/perception.hpp"

namespace e2coop {
namespace {

using Clock = std::chrono::steady_clock;

Vec2 centroidOf(const std::vector<UavState>& members) {
  Vec2 c = Vec2::Zero();
  for (const auto& m : members) c += m.position;
  return c / static_cast<double>(members.size());
}

Vec2 unitOr(const Vec2& v, const Vec2& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vec2(v / n) : fallback;
}

/// An arc the simulator can fly: finite, starting at the member, no longer than the guidance's
/// fastest step (with a little slack for rounding).
bool feasible(const Arc& arc, const UavState& member, const Scenario& s) {
  const double max_length = s.swarm.speed * (1.0 + s.guidance.max_speed_ratio) * s.time_step;
  return std::isfinite(arc.heading) && std::isfinite(arc.curvature) && std::isfinite(arc.length) &&
         arc.start.allFinite() && (arc.start - member.position).norm() < 1e-6 &&
         arc.length >= 0.0 && arc.length <= max_length * (1.0 + 1e-9);
}

/// Centre to centre, in 3-D (in 2-D every altitude is 0, and this is the plane's distance to the
/// bit: the norm is the square root of the squared norm, and adding 0 changes nothing).
double distance3(const Vec2& a, double za, const Vec2& b, double zb) {
  const double dz = za - zb;
  return std::sqrt((a - b).squaredNorm() + dz * dz);
}

/// 3-D: `rate` (m/s, positive up) as the vehicle can fly it this step: within its climb and
/// descent rates, within its vertical acceleration of the rate `member` holds, and never beyond
/// the altitude band at the step's end (the band wins over the acceleration).
double limitClimbRate(double rate, const UavState& member, const Scenario& s,
                      const VehicleParams& v) {
  const double dt = s.time_step;
  rate = std::clamp(rate, -v.max_descent_rate, v.max_climb_rate);
  const double change = v.max_vertical_accel * dt;
  rate = std::clamp(rate, member.climb_rate - change, member.climb_rate + change);
  const double down = (s.altitude.floor - member.altitude) / dt;
  const double up = (s.altitude.ceiling - member.altitude) / dt;
  return std::clamp(rate, std::min(down, 0.0), std::max(up, 0.0));
}

/// 3-D: `arc` climbing at `rate` m/s over the step (no climb on an arc of no length).
Arc withClimbRate(Arc arc, double rate, double dt) {
  arc.climb = arc.length > 0.0 ? rate * dt / arc.length : 0.0;
  return arc;
}

/// The closest approach of r(s) = r0 + s dr over s in [0, 1]: where (s) and r there.
struct Approach {
  double s;
  Vec2 r;
};
Approach closestApproach(const Vec2& r0, const Vec2& dr) {
  const double s = closestApproachFraction(r0, dr);
  return {s, r0 + s * dr};
}

/// The first s in [0, s_min] at which |r0 + s dr| < threshold, given that it is at s_min.
double entry(const Vec2& r0, const Vec2& dr, double threshold, double s_min) {
  const double c = r0.squaredNorm() - threshold * threshold;
  if (c < 0.0) return 0.0;
  const double a = dr.squaredNorm(), b = r0.dot(dr);
  return std::clamp((-b - std::sqrt(std::max(b * b - a * c, 0.0))) / a, 0.0, s_min);
}

/// Two bodies over one step, at common sample times (a[m], b[m]) and moving linearly between
/// them: their least surface distance (`radii`: the sum of their radii, m) and the first moments,
/// as fractions of the step, at which it is below `safeguard` and below 0 (infinite: never).
struct Pass {
  double surface = kInfinity, violation = kInfinity, contact = kInfinity;
};
Pass sweptPair(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double radii,
               double safeguard) {
  Pass out;
  const double pieces = double(a.size() - 1);
  for (std::size_t m = 0; m + 1 < a.size(); ++m) {
    const Vec2 r0 = a[m] - b[m], dr = (a[m + 1] - b[m + 1]) - r0;
    const Approach c = closestApproach(r0, dr);
    const double d = c.r.norm();
    out.surface = std::min(out.surface, d - radii);
    if (out.violation == kInfinity && d < radii + safeguard)
      out.violation = (double(m) + entry(r0, dr, radii + safeguard, c.s)) / pieces;
    if (out.contact == kInfinity && d < radii)
      out.contact = (double(m) + entry(r0, dr, radii, c.s)) / pieces;
  }
  return out;
}

/// 3-D: sweptPair for a member (a sphere of radius r_member about the centres a) and an obstacle
/// about the centres b: a sphere of radius r_body (half_height 0), or a vertical cylinder of it,
/// half_height above and below its centre. Vertical offsets count `z_scale` times (the
/// safeguard's shape, d_obs / d_obs_vertical; 1 for true distances). For a sphere this is
/// sweptPair's closed form in 3-D. For a cylinder, the distance from a point moving linearly to
/// the (scaled) cylinder is a convex function of time (a convex body), so on each chord its least
/// value is found by golden-section search, and the first moment below a threshold, on the
/// decreasing side before it, by bisection (both to about 1e-9 of the chord).
Pass sweptPair3(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double half_height,
                double r_body, double r_member, double safeguard, double z_scale) {
  Pass out;
  const double pieces = double(a.size() - 1);
  const Vec3 scale(1.0, 1.0, z_scale);
  if (half_height <= 0.0) {
    const double radii = r_body + r_member;
    for (std::size_t m = 0; m + 1 < a.size(); ++m) {
      const Vec3 r0 = (a[m] - b[m]).cwiseProduct(scale);
      const Vec3 dr = (a[m + 1] - b[m + 1]).cwiseProduct(scale) - r0;
      const double dd = dr.squaredNorm();
      const double s = dd > 0.0 ? std::clamp(-r0.dot(dr) / dd, 0.0, 1.0) : 0.0;
      const double d = (r0 + s * dr).norm();
      auto enter = [&](double threshold) {
        const double c = r0.squaredNorm() - threshold * threshold;
        if (c < 0.0) return 0.0;
        const double q = r0.dot(dr);
        return std::clamp((-q - std::sqrt(std::max(q * q - dd * c, 0.0))) / dd, 0.0, s);
      };
      out.surface = std::min(out.surface, d - radii);
      if (out.violation == kInfinity && d < radii + safeguard)
        out.violation = (double(m) + enter(radii + safeguard)) / pieces;
      if (out.contact == kInfinity && d < radii)
        out.contact = (double(m) + enter(radii)) / pieces;
    }
    return out;
  }
  auto surface = [&](const Vec3& r) {
    return surfaceDistance3(Vec2(r.x(), r.y()), r.z(), r_body, half_height, r_member, z_scale);
  };
  constexpr int kIterations = 45;  // golden section: 0.618^45, about 4e-10 of the chord
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (std::size_t m = 0; m + 1 < a.size(); ++m) {
    const Vec3 r0 = a[m] - b[m], dr = (a[m + 1] - b[m + 1]) - r0;
    auto at = [&](double f) { return surface(r0 + f * dr); };
    double lo = 0.0, hi = 1.0;
    double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
    double f1 = at(x1), f2 = at(x2);
    for (int k = 0; k < kIterations; ++k) {
      if (f1 <= f2) {
        hi = x2, x2 = x1, f2 = f1;
        x1 = hi - golden * (hi - lo), f1 = at(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2;
        x2 = lo + golden * (hi - lo), f2 = at(x2);
      }
    }
    // The least of the search's last point and the chord's ends (a minimum at an end).
    double s_min = 0.5 * (lo + hi), d_min = at(s_min);
    for (double f : {0.0, 1.0})
      if (const double d = at(f); d < d_min) s_min = f, d_min = d;
    auto enter = [&](double threshold) {
      // The first f in [0, s_min] with at(f) < threshold (at(s_min) is): decreasing there.
      if (at(0.0) < threshold) return 0.0;
      double l = 0.0, h = s_min;
      for (int k = 0; k < kIterations; ++k) {
        const double mid = 0.5 * (l + h);
        (at(mid) < threshold ? h : l) = mid;
      }
      return h;
    };
    out.surface = std::min(out.surface, d_min);
    if (out.violation == kInfinity && d_min < safeguard)
      out.violation = (double(m) + enter(safeguard)) / pieces;
    if (out.contact == kInfinity && d_min < 0.0) out.contact = (double(m) + enter(0.0)) / pieces;
  }
  return out;
}

/// sweep(): the largest distance of a chord from its arc, m, and the most chords per step.
constexpr double kChordError = 1e-3;
constexpr int kMaxChords = 64;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * double(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

}  // namespace

Arc nominalArc(const UavState& member, const Vec2& slot_target, double along_track_error,
               const Scenario& scenario) {
  const GuidanceSpec& g = scenario.guidance;
  const double dt = scenario.time_step;
  const double vs = scenario.swarm.speed;
  const double correction =
      std::clamp(g.speed_gain * along_track_error / vs, -g.max_speed_ratio, g.max_speed_ratio);
  const double speed = vs * (1.0 + correction);
  const double length = speed * dt;

  const Vec2 to_target = slot_target - member.position;
  double turn = 0.0;
  if (to_target.norm() > 1e-9) {
    const double desired = std::atan2(to_target.y(), to_target.x());
    const double max_turn = g.max_turn_rate_deg * M_PI / 180.0 * dt;
    turn = std::clamp(wrapAngle(desired - member.heading), -max_turn, max_turn);
  }
  // A smooth arc (no heading jump) whose end heading is turned by `turn`.
  return {member.position, member.heading, length > 0 ? turn / length : 0.0, length};
}

namespace {

/// The crowding cost's weight per unit of separation_gain: a predicted pass at half the separation
/// (5) outweighs the largest deviation (turning the other way at the limit, 4).
constexpr double kCrowdingWeight = 20.0;

/// What a candidate's touch of another member's path adds to its crowding: more than the
/// shortfalls of a packed swarm's neighbours can sum to (each is at most 2), so that a candidate
/// that touches none wins over one that does.
constexpr double kTouch = 100.0;

/// What a touch within the step being planned adds instead (the two would collide now, where a
/// later touch is a prediction that either may still undo): more than the later touches and the
/// shortfalls of thousands of near members can sum to (each at most kTouch + 2), so that a
/// candidate that flies into another this step loses to every one that does not.
constexpr double kTouchNow = 1e6;

/// The passes over the members whose guidance arcs touch another's after the two passes.
constexpr int kRepairs = 3;

/// Steps over which a guidance candidate's turn is continued before it flies straight on.
constexpr std::size_t kTurnSteps = 5;

/// `arc` continued: on its curvature for `turning` steps of its length, then straight on, at the
/// end of each of `samples` steps.
void continued(const Arc& arc, std::size_t turning, std::size_t samples, std::vector<Vec2>& out) {
  out.resize(samples);
  const std::size_t bend = std::min(std::max<std::size_t>(turning, 1), samples);
  for (std::size_t k = 0; k < bend; ++k) out[k] = arcPoint(arc, arc.length * double(k + 1));
  const double end = arc.heading + arc.curvature * arc.length * double(bend);
  const Vec2 step = arc.length * Vec2(std::cos(end), std::sin(end));
  for (std::size_t k = bend; k < samples; ++k) out[k] = out[k - 1] + step;
}

/// The pieces an arc of this step is followed in for a touch (each piece's sagitta is a
/// sixteenth of the arc's): the ends of its kPieces equal pieces.
constexpr int kPieces = 4;
using Pieces = std::array<Vec2, kPieces>;

Pieces piecesOf(const Arc& arc) {
  Pieces at;
  for (int m = 1; m <= kPieces; ++m)
    at[std::size_t(m - 1)] = arcPoint(arc, arc.length * (double(m) / kPieces));
  return at;
}

/// A hair beyond the separation, so that rounding never flips a test of it.
double clearOf(double separation) { return separation * (1.0 + 1e-9) + 1e-9; }

/// Another member as the guidance predicts it.
struct Predicted {
  Vec2 start = Vec2::Zero();  ///< where the other member is now
  Arc arc;  ///< the arc it is expected to fly this step
  Pieces pieces;  ///< of `arc`
  std::vector<Vec2> path;  ///< at t = (k + 1) dt
  Box box;  ///< of start and path (and so of the path between samples)
  Box drifting;  ///< Box::drifting of start and path (GuidancePredictions::setDrift)
};

/// Whether two members flying arcs `a` and `b` (`pa`, `pb`: their pieces) over the same step come
/// closer than sqrt(`c2`) (centre to centre), given that their chords do not come closer than
/// sqrt(`chord2`): the arcs are followed piece by piece where they could (each arc lies within its
/// sagitta, curvature length^2 / 8, of its chord).
bool arcsTouch(const Arc& a, const Pieces& pa, const Arc& b, const Pieces& pb, double c2,
               double chord2) {
  const double bulge = (std::abs(a.curvature) * a.length * a.length +
                        std::abs(b.curvature) * b.length * b.length) / 8.0;
  const double reach = std::sqrt(c2) + bulge;
  if (chord2 >= reach * reach) return false;
  // Each piece lies within its own sagitta (a sixteenth of its arc's) of its chord, and a point
  // at a fraction of the piece's length within about that of the chord's point at the same
  // fraction: chords that come within the contact plus twice both sagittas may touch.
  const double near = std::sqrt(c2) + 2.0 * bulge / double(kPieces * kPieces);
  const double n2 = near * near;
  Vec2 r0 = a.start - b.start;
  for (std::size_t m = 0; m < pa.size(); ++m) {
    const Vec2 r1 = pa[m] - pb[m];
    if (closestApproach(r0, r1 - r0).r.squaredNorm() < n2) return true;
    r0 = r1;
  }
  return false;
}

/// Crowding of a candidate (see separatedArc): for each other member, the worst shortfall
/// max over t of (1 - d(t) / separation)^2 plus the mean squared shortfall at the samples, summed;
/// `path` is the candidate's path at the samples.
/// `enough(cost so far)` is asked after each building and each other member: once it says true,
/// the cost so far is returned (every term is >= 0, so the whole cost is at least that: a search
/// stops summing a candidate that can no longer win). A candidate whose closest approach to
/// another's path is below `contact` (centre to centre: the two bodies touch; over this step along
/// both arcs, `pieces` the candidate's) costs kTouchNow more for it, and one whose predicted paths
/// touch only later kTouch: in a swarm packed tighter than the separation every candidate falls
/// short of it, and the shortfall alone tells a touch from a gap of a few centimetres by almost
/// nothing.
template <class Enough>
double crowding(const Arc& candidate, const Pieces& pieces,
                const std::vector<const Predicted*>& others, double separation, double contact,
                std::size_t samples,
                const std::vector<World::SurfaceHalfPlane>& buildings,
                const std::vector<Vec2>& path, const Enough& enough) {
  const double s2 = separation * separation;
  const double c2 = contact * contact;
  const double far = clearOf(separation);
  double cost = 0.0;
  for (const auto* building = buildings.data(); building != buildings.data() + buildings.size(); ++building) {
    double worst = 0.0;
    for (std::size_t k = 0; k < samples; ++k)
      worst = std::max(worst, 1.0 - (path[k] - building->surface).dot(building->normal) / separation);
    cost += worst * worst;  // uncapped: the deeper a candidate would cross the plane, the worse
    if (enough(cost)) return cost;
  }
  for (const Predicted* other_ptr : others) {
    const Predicted& other = *other_ptr;
    const std::vector<Vec2>& q = other.path;
    // The worst shortfall (the closest approach, the two moving linearly between samples, so
    // that a fast crossing is not missed) plus the mean squared shortfall at the samples (so that
    // of two candidates that start equally close, the one that opens up sooner is better).
    double worst = 0.0, mean = 0.0;
    bool touches = false, touches_now = false;
    Vec2 a = candidate.start, b = other.start;
    for (std::size_t k = 0; k < samples; ++k) {
      const Vec2 r0 = a - b;
      a = path[k];
      b = q[k];
      // Beyond the separation on one side over the whole step: neither term gains anything.
      const Vec2 r1 = a - b;
      if (apartOnOneSide(r0, r1, far)) continue;
      const double closest2 = closestApproach(r0, r1 - r0).r.squaredNorm();
      if (closest2 < s2) worst = std::max(worst, 1.0 - std::sqrt(closest2) / separation);
      // Over the step being planned the arcs themselves, not their chords: at a few centimetres
      // a chord's sagitta matters.
      if (k == 0)
        touches_now = arcsTouch(candidate, pieces, other.arc, other.pieces, c2, closest2);
      else
        touches = touches || closest2 < c2;
      const double d2 = r1.squaredNorm();
      if (d2 < s2) {
        const double x = 1.0 - std::sqrt(d2) / separation;
        mean += x * x;
      }
    }
    cost += worst * worst + mean / double(samples) +
            (touches_now ? kTouchNow : touches ? kTouch : 0.0);
    if (enough(cost)) return cost;
  }
  return cost;
}

/// Whether member i's arc of this step touches another member's (`contact`: centre to centre).
bool touchesAnother(const std::vector<Arc>& arcs, std::size_t i, double contact) {
  const Arc& a = arcs[i];
  const double c2 = contact * contact;
  for (std::size_t j = 0; j < arcs.size(); ++j) {
    const Arc& b = arcs[j];
    if (j == i || (a.start - b.start).norm() > contact + a.length + b.length) continue;
    const Vec2 r0 = a.start - b.start;
    const Vec2 r1 = arcEnd(a) - arcEnd(b);
    if (arcsTouch(a, piecesOf(a), b, piecesOf(b), c2, closestApproach(r0, r1 - r0).r.squaredNorm()))
      return true;
  }
  return false;
}

/// Some of a member's own paths (continued from its position over the same samples), as nearAny
/// tests the others against them: at each sample every path lies within `spread` of `centre`
/// (the centre of their bounding box there), and all of them within `box` (of place) and
/// `drifting` (Box::drifting).
struct PathGroup {
  std::vector<Vec2> centre;
  std::vector<double> spread;
  Box box, drifting;
};

PathGroup groupOf(const std::vector<const std::vector<Vec2>*>& paths, const Vec2& me,
                  std::size_t samples, const Vec2& drift) {
  PathGroup g;
  g.centre.resize(samples);
  g.spread.assign(samples, 0.0);
  for (std::size_t k = 0; k < samples; ++k) {
    Vec2 lo = (*paths[0])[k], hi = (*paths[0])[k];
    for (const auto* p : paths) {
      lo = lo.cwiseMin((*p)[k]);
      hi = hi.cwiseMax((*p)[k]);
    }
    g.centre[k] = 0.5 * (lo + hi);
    for (const auto* p : paths) g.spread[k] = std::max(g.spread[k], ((*p)[k] - g.centre[k]).norm());
  }
  for (const auto* p : paths) {
    g.box.add(Box::of(me, *p, int(samples)));
    g.drifting.add(Box::drifting(me, *p, int(samples), drift));
  }
  return g;
}

/// Whether `other` is apart from every path in the boxes (of place or of the moment, `clear`
/// beyond their separation): then it comes within the separation of none of them.
bool boxedApart(const Box& box, const Box& drifting, const Predicted& other, double clear) {
  return box.apartFrom(other.box, clear) || drifting.apartFrom(other.drifting, clear);
}

/// The members of `others` that come within `separation` of none of the group's paths at any
/// moment add nothing to those paths' crowding: the rest, in their order. A path between two
/// samples lies within the larger spread of the segment between the centres.
std::vector<const Predicted*> nearAny(const PathGroup& group, const Vec2& me,
                                      const std::vector<const Predicted*>& others,
                                      double separation) {
  const std::size_t samples = group.centre.size();
  std::vector<const Predicted*> near;
  near.reserve(others.size());
  const double clear = clearOf(separation);
  for (const Predicted* other : others) {
    if (boxedApart(group.box, group.drifting, *other, clear)) continue;  // the cheap tests first
    bool close = false;
    Vec2 a = me, b = other->start;
    double grown = 0.0;
    for (std::size_t k = 0; k < samples && !close; ++k) {
      const Vec2 r0 = a - b;
      const double within = std::max(grown, group.spread[k]) + clear;
      const Vec2 r1 = group.centre[k] - other->path[k];
      close = !apartOnOneSide(r0, r1, within) &&
              closestApproach(r0, r1 - r0).r.squaredNorm() < within * within;
      a = group.centre[k];
      b = other->path[k];
      grown = group.spread[k];
    }
    if (close) near.push_back(other);
  }
  return near;
}

}  // namespace

/// A member's own candidates in separatedArc: its desired arc continued and, once searched, the
/// kTurns x kSpeeds candidate arcs, each continued, their deviations and their search order. They
/// depend on the desired arc and the guidance's settings only, so the second pass over the swarm
/// finds them made.
struct OwnCandidates {
  bool made = false, searched = false;
  Arc desired;
  double dt = 0.0, speed = 0.0, speed_ratio = 0.0, turn_rate = 0.0;
  std::vector<Vec2> desired_path;
  Pieces desired_pieces;
  PathGroup desired_group;  ///< of the desired path alone
  std::vector<Arc> arcs;
  std::vector<double> deviation;  ///< each candidate's squared deviation from the desired arc
  std::vector<std::vector<Vec2>> paths;
  std::vector<Pieces> pieces;
  std::vector<PathGroup> groups;  ///< per turn: of its kSpeeds paths
  Box box, drifting;  ///< of every candidate's path
  std::vector<std::size_t> order;  ///< by deviation, the first of equals first

  bool madeFor(const Arc& d, double step, double vs, double ratio, double rate) const {
    return made && desired.start == d.start && desired.heading == d.heading &&
           desired.curvature == d.curvature && desired.length == d.length && dt == step &&
           speed == vs && speed_ratio == ratio && turn_rate == rate;
  }
};

struct GuidancePredictions::Impl {
  std::size_t samples = 0;
  Vec2 drift = Vec2::Zero();  ///< per step, of the predictions' drifting boxes
  std::vector<Arc> from;  ///< the expected arc each prediction was made from
  std::vector<char> made;
  std::vector<Predicted> paths;
  std::vector<OwnCandidates> own;  ///< per member
};

GuidancePredictions::GuidancePredictions() : impl_(std::make_unique<Impl>()) {}
GuidancePredictions::~GuidancePredictions() = default;

void GuidancePredictions::setDrift(const Vec2& per_step) {
  if (per_step == impl_->drift) return;
  impl_->drift = per_step;
  impl_->samples = 0;  // every prediction is made again
}

Arc separatedArc(std::size_t i, const Arc& desired, const std::vector<Arc>& expected,
                 double separation, const Scenario& scenario,
                 const std::vector<World::SurfaceHalfPlane>& buildings) {
  GuidancePredictions predictions;
  return separatedArc(i, desired, expected, separation, scenario, buildings, predictions);
}

Arc separatedArc(std::size_t i, const Arc& desired, const std::vector<Arc>& expected,
                 double separation, const Scenario& scenario,
                 const std::vector<World::SurfaceHalfPlane>& buildings,
                 GuidancePredictions& predictions) {
  const GuidanceSpec& g = scenario.guidance;
  const double dt = scenario.time_step;
  if (g.separation_gain <= 0.0 || separation <= 0.0) return desired;
  const Vec2 me = desired.start;
  const double vs = scenario.swarm.speed;
  const double fastest = vs * (1.0 + g.max_speed_ratio);
  const int samples = std::max(1, int(std::floor(std::max(g.separation_horizon, dt) / dt + 1e-9)));
  // The others within reach, each continuing the arc it is expected to fly, at its speed (made
  // again only when that arc changed since it was made).
  GuidancePredictions::Impl& cache = *predictions.impl_;
  if (cache.samples != std::size_t(samples) || cache.paths.size() != expected.size()) {
    cache.samples = std::size_t(samples);
    cache.from.assign(expected.size(), Arc{});
    cache.made.assign(expected.size(), 0);
    cache.paths.assign(expected.size(), Predicted{});
    cache.own.assign(expected.size(), OwnCandidates{});
  }
  std::vector<const Predicted*> all;
  all.reserve(expected.size());
  for (std::size_t j = 0; j < expected.size(); ++j) {
    const Arc& o = expected[j];
    if (j == i || (o.start - me).norm() > (fastest + o.length / dt) * dt * samples + separation)
      continue;
    const Arc& was = cache.from[j];
    if (cache.made[j] == 0 || was.start != o.start || was.heading != o.heading ||
        was.curvature != o.curvature || was.length != o.length) {
      Predicted& p = cache.paths[j];
      p.start = o.start;
      p.arc = o;
      p.pieces = piecesOf(o);
      continued(o, 1, std::size_t(samples), p.path);
      p.box = Box::of(p.start, p.path, samples);
      p.drifting = Box::drifting(p.start, p.path, samples, cache.drift);
      cache.from[j] = o;
      cache.made[j] = 1;
    }
    all.push_back(&cache.paths[j]);
  }
  const double desired_speed = desired.length / dt;
  if (all.empty() && buildings.empty()) return desired;
  const std::size_t n_samples = std::size_t(samples);
  OwnCandidates& own = cache.own[i];
  if (!own.madeFor(desired, dt, vs, g.max_speed_ratio, g.max_turn_rate_deg)) {
    own = OwnCandidates{};
    own.made = true;
    own.desired = desired;
    own.dt = dt;
    own.speed = vs;
    own.speed_ratio = g.max_speed_ratio;
    own.turn_rate = g.max_turn_rate_deg;
    continued(desired, kTurnSteps, n_samples, own.desired_path);
    own.desired_pieces = piecesOf(desired);
    own.desired_group = groupOf({&own.desired_path}, me, n_samples, cache.drift);
  }
  // The desired arc first, against every member within reach: most steps it is clear.
  const std::vector<Vec2>& desired_path = own.desired_path;
  // Clear when every term of the members near it is 0: the first positive one settles it.
  const double contact = 2.0 * scenario.swarm.uav_radius;
  if (crowding(desired, own.desired_pieces, nearAny(own.desired_group, me, all, separation),
               separation, contact, n_samples, buildings, desired_path,
               [](double cost) { return cost > 0.0; }) == 0.0)
    return desired;
  // The candidates (kTurns turns x kSpeeds speeds), each continued.
  constexpr int kTurns = 11, kSpeeds = 5;
  if (!own.searched) {
    own.searched = true;
    const double max_turn = g.max_turn_rate_deg * M_PI / 180.0 * dt;
    const double desired_turn = desired.curvature * desired.length;
    const double speed_span = std::max(vs * g.max_speed_ratio, 1e-9);
    own.arcs.reserve(kTurns * kSpeeds);
    for (int a = 0; a < kTurns; ++a) {
      const double turn = max_turn * (2.0 * a / (kTurns - 1) - 1.0);
      for (int b = 0; b < kSpeeds; ++b) {
        const double speed = vs * (1.0 + g.max_speed_ratio * (2.0 * b / (kSpeeds - 1) - 1.0));
        const double length = speed * dt;
        own.arcs.push_back({me, desired.heading, length > 0 ? turn / length : 0.0, length});
        const double dev_turn = max_turn > 0 ? (turn - desired_turn) / max_turn : 0.0;
        const double dev_speed = (speed - desired_speed) / speed_span;
        own.deviation.push_back(dev_turn * dev_turn + dev_speed * dev_speed);
      }
    }
    own.paths.resize(own.arcs.size());
    own.pieces.resize(own.arcs.size());
    for (std::size_t c = 0; c < own.arcs.size(); ++c) {
      continued(own.arcs[c], kTurnSteps, n_samples, own.paths[c]);
      own.pieces[c] = piecesOf(own.arcs[c]);
    }
    own.order.resize(own.arcs.size());
    for (std::size_t c = 0; c < own.order.size(); ++c) own.order[c] = c;
    std::stable_sort(own.order.begin(), own.order.end(), [&](std::size_t x, std::size_t y) {
      return own.deviation[x] < own.deviation[y];
    });
    std::vector<const std::vector<Vec2>*> every;
    for (const auto& p : own.paths) every.push_back(&p);
    for (int a = 0; a < kTurns; ++a) {
      own.groups.push_back(groupOf({every.begin() + a * kSpeeds, every.begin() + (a + 1) * kSpeeds},
                                   me, n_samples, cache.drift));
      own.box.add(own.groups.back().box);
      own.drifting.add(own.groups.back().drifting);
    }
  }
  const std::vector<Arc>& arcs = own.arcs;
  const std::vector<double>& deviation = own.deviation;
  const std::vector<std::vector<Vec2>>& paths = own.paths;
  // The members near each turn's candidates (its kSpeeds paths): a member that stays clear of
  // them all adds exactly 0 to their crowding and is left out. Those boxed apart from every
  // candidate are left out first, in one pass (a first pass of nearAny's own test over all the
  // candidates together did not pay: measured, 2026-12-21).
  std::vector<const Predicted*> local;
  local.reserve(all.size());
  const double clear = clearOf(separation);
  for (const Predicted* other : all)
    if (!boxedApart(own.box, own.drifting, *other, clear)) local.push_back(other);
  // Each turn's list is made when the search first reaches one of its candidates (about half of
  // the turns are never reached: their deviations alone lose).
  std::vector<std::vector<const Predicted*>> near(kTurns);
  std::array<bool, kTurns> listed{};
  auto nearOf = [&](std::size_t c) -> const std::vector<const Predicted*>& {
    const std::size_t a = c / kSpeeds;
    if (!listed[a]) near[a] = nearAny(own.groups[a], me, local, separation);
    listed[a] = true;
    return near[a];
  };
  // The cheapest candidate, the first of equals in the candidates' order; searched from the
  // smallest deviation up, and a candidate's crowding is summed only while it can still win.
  const std::vector<std::size_t>& order = own.order;
  const double weight = kCrowdingWeight * g.separation_gain;
  double best_cost = std::numeric_limits<double>::infinity();
  std::size_t best = arcs.size();
  auto loses = [&](double cost, std::size_t c) {
    return cost > best_cost || (cost == best_cost && c > best);
  };
  for (const std::size_t c : order) {
    if (loses(deviation[c], c)) continue;  // its crowding only adds
    const double crowd =
        crowding(arcs[c], own.pieces[c], nearOf(c), separation, contact, n_samples,
                 buildings, paths[c],
                 [&](double partial) { return loses(deviation[c] + weight * partial, c); });
    const double cost = deviation[c] + weight * crowd;
    if (cost < best_cost || (cost == best_cost && c < best)) {
      best_cost = cost;
      best = c;
    }
  }
  return best < arcs.size() ? arcs[best] : desired;
}

// ---------------------------------------------------------------------------------------------
// Recorder: samples, energies, distances, safety episodes -> Flight
// ---------------------------------------------------------------------------------------------
class Simulator::Recorder {
 public:
  Recorder(const Scenario& s, std::size_t n)
      : scenario_(s), uavs_(n), closest_(n, std::vector<double>(s.obstacles.size(), kInfinity)) {
    for (std::size_t i = 0; i < n; ++i) uavs_[i].id = int(i);
  }

  void samples(double t, const std::vector<UavState>& members, const std::vector<Mode>& modes,
               const std::vector<ObstacleState>& obstacles) {
    for (std::size_t i = 0; i < members.size(); ++i) {
      const TrajectorySample sample{t, int(i), members[i], modes[i]};
      if (sink_) {
        sink_->trajectory(sample);
      } else {
        flight_.trajectory.push_back(sample);
      }
    }
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      const ObstacleSample sample{t, int(j), obstacles[j].position, obstacles[j].altitude};
      if (sink_) {
        sink_->obstacle(sample);
      } else {
        flight_.obstacles.push_back(sample);
      }
    }
  }

  void streamTo(SampleSink* sink) {
    sink_ = sink;
    if (!sink_) return;
    // Each kind in its own time order (a sink keeps the two kinds apart, as the files do).
    for (const auto& sample : flight_.trajectory) sink_->trajectory(sample);
    for (const auto& sample : flight_.obstacles) sink_->obstacle(sample);
    flight_.trajectory = {};
    flight_.obstacles = {};
  }

  void motion(std::size_t i, const Arc& arc, double jump, const StepEnergy& e, bool avoiding,
              bool rejected) {
    UavMetrics& u = uavs_[i];
    u.turning_energy += e.turning;
    u.flight_energy += e.flight;
    u.total_turning += std::abs(jump) + std::abs(arc.curvature) * arc.length;
    u.path_length += arc.length;
    u.avoiding_steps += avoiding ? 1 : 0;
    u.rejected_arcs += rejected ? 1 : 0;
  }

  void planTime(double seconds_per_member) { plan_times_us_.push_back(seconds_per_member * 1e6); }

  std::pair<double, double> memberEnergy(std::size_t i) const {
    return {uavs_[i].turning_energy, uavs_[i].flight_energy};
  }

  double turningEnergy() const {
    double sum = 0.0;
    for (const auto& u : uavs_) sum += u.turning_energy;
    return sum;
  }

  /// Safety figures of one step, over [t0, t0 + dt] (closed: the first step checks t = 0 too):
  /// the members flying `arcs` (each at constant speed along its arc), the obstacles moving
  /// linearly from `obstacles` (their state at t0). Distances are surface to surface (centre
  /// distance minus both radii; a building's surface minus the member's radius). A pair counts a
  /// violation (a collision) in the step when its least distance over the step is below the
  /// safeguard distance (below 0); the episode starts at the first moment it is.
  /// `feasible[i][j]`: whether member i could hold d_obs from obstacle j when their encounter
  /// started (1), could not (0), or the encounter has not started (-1: counted as not feasible);
  /// `joint[i][j]` the same by the joint criterion.
  /// 3-D: `altitudes` are the members' at t0 (each climbs its arc's climb per metre); distances
  /// are in 3-D, a cylinder obstacle's from its surface, and the obstacles' safeguard counts
  /// vertical offsets d_obs / d_obs_vertical times (sweptPair3).
  void sweep(double t0, const std::vector<Arc>& arcs, const std::vector<double>& altitudes,
             const std::vector<ObstacleState>& obstacles, const World& world,
             const std::vector<std::vector<signed char>>& feasible,
             const std::vector<std::vector<signed char>>& joint) {
    const double dt = scenario_.time_step, r_uav = scenario_.swarm.uav_radius;
    const double d_obs = scenario_.safety.d_obs, d_v2v = scenario_.safety.d_v2v;
    const std::size_t n = arcs.size();
    // The arcs as chords between K + 1 sample times common to every body, K such that no chord
    // is farther than kChordError from its arc (the sagitta, curvature x (length / K)^2 / 8).
    int chords = 1;
    for (const Arc& a : arcs)
      chords = std::max(chords, int(std::ceil(a.length * std::sqrt(std::abs(a.curvature) /
                                                                    (8.0 * kChordError)))));
    const std::size_t k_chords = std::size_t(std::min(chords, kMaxChords));
    paths_.resize(n + obstacles.size());
    for (std::size_t b = 0; b < paths_.size(); ++b) {
      paths_[b].resize(k_chords + 1);
      for (std::size_t m = 0; m <= k_chords; ++m) {
        const double f = double(m) / double(k_chords);
        paths_[b][m] = b < n ? arcPoint(arcs[b], arcs[b].length * f)
                             : Vec2(obstacles[b - n].position + obstacles[b - n].velocity * (f * dt));
      }
    }
    const bool three_d = scenario_.threeD();
    if (three_d) {
      paths3_.resize(paths_.size());
      for (std::size_t b = 0; b < paths_.size(); ++b) {
        paths3_[b].resize(k_chords + 1);
        for (std::size_t m = 0; m <= k_chords; ++m) {
          const double f = double(m) / double(k_chords);
          const ObstacleState* o = b < n ? nullptr : &obstacles[b - n];
          const double z = b < n ? altitudes[b] + arcs[b].climb * arcs[b].length * f
                                 : o->altitude + o->climb_rate * (f * dt);
          paths3_[b][m] = Vec3(paths_[b][m].x(), paths_[b][m].y(), z);
        }
      }
    }
    const double d_obs_v = scenario_.safety.d_obs_vertical;
    const double z_scale = three_d && d_obs > 0.0 && d_obs_v > 0.0 ? d_obs / d_obs_v : 1.0;
    auto obstaclePass = [&](std::size_t i, std::size_t j) {
      const double r_obs = obstacles[j].radius;
      if (!three_d) return sweptPair(paths_[i], paths_[n + j], r_uav + r_obs, d_obs);
      const double half = 0.5 * obstacles[j].height;
      Pass p = sweptPair3(paths3_[i], paths3_[n + j], half, r_obs, r_uav, d_obs, 1.0);
      if (z_scale != 1.0)
        p.violation =
            sweptPair3(paths3_[i], paths3_[n + j], half, r_obs, r_uav, d_obs, z_scale).violation;
      return p;
    };
    auto memberPass = [&](std::size_t i, std::size_t k) {
      if (!three_d) return sweptPair(paths_[i], paths_[k], 2.0 * r_uav, d_v2v);
      return sweptPair3(paths3_[i], paths3_[k], 0.0, r_uav, r_uav, d_v2v, 1.0);
    };
    std::vector<bool> obs_violation(n, false), uav_violation(n, false), collided(n, false);
    std::vector<bool> feasible_violation(n, false), joint_violation(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      UavMetrics& u = uavs_[i];
      for (std::size_t j = 0; j < obstacles.size(); ++j) {
        const Pass p = obstaclePass(i, j);
        u.min_obstacle_distance = std::min(u.min_obstacle_distance, p.surface);
        if (feasible[i][j] == 0) closest_[i][j] = std::min(closest_[i][j], p.surface);
        if (p.violation < kInfinity) {
          obs_violation[i] = true;
          ++flight_.metrics.obstacle_violations;
          if (feasible[i][j] == 1) {
            feasible_violation[i] = true;
            ++flight_.metrics.feasible_obstacle_violations;
          }
          if (joint[i][j] == 1) {
            joint_violation[i] = true;
            ++flight_.metrics.jointly_feasible_obstacle_violations;
          }
          episode(EpisodeKind::ObstacleViolation, int(i), int(j), t0 + p.violation * dt, p.surface);
        }
        if (p.contact < kInfinity) {
          collided[i] = true;
          ++flight_.metrics.collisions;
          episode(EpisodeKind::CollisionObstacle, int(i), int(j), t0 + p.contact * dt, p.surface);
        }
      }
      for (std::size_t k = i + 1; k < n; ++k) {
        const Pass p = memberPass(i, k);
        u.min_uav_distance = std::min(u.min_uav_distance, p.surface);
        uavs_[k].min_uav_distance = std::min(uavs_[k].min_uav_distance, p.surface);
        if (p.violation < kInfinity) {
          uav_violation[i] = uav_violation[k] = true;
          ++flight_.metrics.uav_violations;
          episode(EpisodeKind::UavViolation, int(i), int(k), t0 + p.violation * dt, p.surface);
        }
        if (p.contact < kInfinity) {
          collided[i] = collided[k] = true;
          ++flight_.metrics.collisions;
          episode(EpisodeKind::CollisionUav, int(i), int(k), t0 + p.contact * dt, p.surface);
        }
      }
      if (world.hasStaticObstacles()) {
        const World::SweptClearance swept = world.sweptClearance(
            arcs[i], r_uav, u.min_static_distance, three_d ? altitudes[i] : 0.0);
        u.min_static_distance = std::min(u.min_static_distance, swept.surface);
        for (const auto& c : swept.contacts) {
          collided[i] = true;
          ++flight_.metrics.collisions;
          const double f = arcs[i].length > 0.0 ? c.s / arcs[i].length : 0.0;
          episode(EpisodeKind::CollisionStatic, int(i), c.building, t0 + f * dt, c.surface);
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      uavs_[i].obstacle_violations += obs_violation[i] ? 1 : 0;
      uavs_[i].feasible_obstacle_violations += feasible_violation[i] ? 1 : 0;
      uavs_[i].jointly_feasible_obstacle_violations += joint_violation[i] ? 1 : 0;
      uavs_[i].uav_violations += uav_violation[i] ? 1 : 0;
      uavs_[i].collisions += collided[i] ? 1 : 0;
    }
    closeEpisodes();
  }

  Flight finish(int steps, double time, bool reached_goal) {
    FlightMetrics& m = flight_.metrics;
    m.reached_goal = reached_goal;
    m.steps = steps;
    m.flight_time = time;
    for (const auto& u : uavs_) {
      m.min_obstacle_distance = std::min(m.min_obstacle_distance, u.min_obstacle_distance);
      m.min_uav_distance = std::min(m.min_uav_distance, u.min_uav_distance);
      m.min_static_distance = std::min(m.min_static_distance, u.min_static_distance);
      m.turning_energy += u.turning_energy;
      m.flight_energy += u.flight_energy;
      m.total_turning += u.total_turning;
      m.path_length += u.path_length;
      m.rejected_arcs += u.rejected_arcs;
    }
    m.uavs = uavs_;
    double sum = 0.0;
    for (double v : plan_times_us_) sum += v;
    m.plan_time_mean_us = plan_times_us_.empty() ? 0.0 : sum / double(plan_times_us_.size());
    m.plan_time_p99_us = percentile(plan_times_us_, 0.99);
    for (auto& [key, e] : open_) m.episodes.push_back(e);
    open_.clear();
    // EpisodeKind is declared in the order of the kinds' names: the order of metrics.json.
    std::sort(m.episodes.begin(), m.episodes.end(), [](const auto& a, const auto& b) {
      return std::tie(a.start, a.kind, a.uav, a.other) < std::tie(b.start, b.kind, b.uav, b.other);
    });
    return std::move(flight_);
  }

 private:
  using Key = std::tuple<EpisodeKind, int, int>;

  void episode(EpisodeKind kind, int uav, int other, double t, double d) {
    const Key key{kind, uav, other};
    touched_.push_back(key);
    auto it = open_.find(key);
    if (it == open_.end()) {
      it = open_.emplace(key, SafetyEpisode{kind, uav, other, t, 0, kInfinity}).first;
    }
    ++it->second.steps;
    it->second.min_distance = std::min(it->second.min_distance, d);
  }

  /// Episodes not continued in this step are over.
  void closeEpisodes() {
    for (auto it = open_.begin(); it != open_.end();) {
      if (std::find(touched_.begin(), touched_.end(), it->first) == touched_.end()) {
        flight_.metrics.episodes.push_back(it->second);
        it = open_.erase(it);
      } else {
        ++it;
      }
    }
    touched_.clear();
  }

  const Scenario& scenario_;
  SampleSink* sink_ = nullptr;  ///< null: samples are kept in flight_
  std::vector<UavMetrics> uavs_;
  std::vector<double> plan_times_us_;
  std::map<Key, SafetyEpisode> open_;
  std::vector<Key> touched_;
  std::vector<std::vector<Vec2>> paths_;  ///< sweep(): every body at the step's sample times
  std::vector<std::vector<Vec3>> paths3_;  ///< the same with their altitudes (3-D)
  /// Per member and obstacle whose encounter could not hold d_obs: the closest approach since it
  /// started, surface to surface (kInfinity until swept).
  std::vector<std::vector<double>> closest_;

 public:
  /// The closest approach in each infeasible encounter (kInfinity: none, or not swept).
  const std::vector<std::vector<double>>& infeasibleClosest() const { return closest_; }

 private:
  Flight flight_;
};

// ---------------------------------------------------------------------------------------------
// Simulator
// ---------------------------------------------------------------------------------------------
Simulator::Simulator(const Scenario& scenario, LocalPlanner& planner, std::uint64_t seed)
    : scenario_(scenario),
      planner_(planner),
      seed_(seed),
      energy_(vehiclePreset(scenario.swarm.vehicle)),
      world_(scenario) {
  const auto positions = scenario.initialPositions();
  const auto altitudes = scenario.initialAltitudes();
  const std::size_t n = positions.size();
  const double dt = scenario.time_step;
  for (std::size_t i = 0; i < n; ++i) {
    UavState m;
    m.id = int(i);
    m.position = positions[i];
    m.altitude = altitudes[i];
    // 3-D: the altitude the guidance holds it at, relative to the destination's.
    altitude_targets_.push_back(scenario.swarm.destination_altitude +
                                (altitudes[i] - scenario.swarm.altitude));
    m.heading = scenario.swarm.heading;
    m.speed = scenario.swarm.speed;
    members_.push_back(m);
    // The flight starts in steady straight flight: the previous arc led straight to the start.
    const Vec2 back(std::cos(m.heading), std::sin(m.heading));
    previous_arcs_.push_back({m.position - back * m.speed * dt, m.heading, 0.0, m.speed * dt});
  }
  for (std::size_t j = 0; j < scenario.obstacles.size(); ++j) {
    const auto& o = scenario.obstacles[j];
    ObstacleState state{int(j), o.position, o.velocity(), o.radius};
    if (scenario.threeD()) {
      state.altitude = o.altitude;
      state.climb_rate = o.climb_rate;
      state.height = o.shape == ObstacleSpec::Shape::Cylinder ? o.height : 0.0;
    }
    obstacles_.push_back(state);
  }
  detected_.assign(obstacles_.size(), false);
  perceived_ = obstacles_;
  if (!scenario.perfectSensing())
    perception_ = std::make_unique<Perception>(scenario, n, obstacles_.size(), seed);
  active_.assign(obstacles_.size(), false);
  encounters_.assign(n, std::vector<signed char>(obstacles_.size(), -1));
  joint_ = encounters_;
  ever_detected_.assign(obstacles_.size(), false);
  predicted_best_.assign(n, std::vector<double>(obstacles_.size(), std::nan("")));
  modes_.assign(n, Mode::Nominal);

  const Vec2 centre = centroidOf(members_);
  context_.time_step = dt;
  context_.cruise_speed = scenario.swarm.speed;
  context_.destination = scenario.swarm.destination;
  for (const auto& p : positions) context_.formation_offsets.push_back(p - centre);
  context_.detection_range = scenario.sensing.detection_range;
  context_.avoid_distance = scenario.sensing.avoid_distance;
  context_.d_obs = scenario.safety.d_obs;
  context_.d_v2v = scenario.safety.d_v2v;
  context_.three_d = scenario.threeD();
  context_.d_obs_vertical = scenario.safety.d_obs_vertical;
  context_.altitude_floor = scenario.altitude.floor;
  context_.altitude_ceiling = std::min(scenario.altitude.ceiling, 1e300);
  context_.uav_radius = scenario.swarm.uav_radius;
  context_.max_turn_rate = scenario.guidance.max_turn_rate_deg * M_PI / 180.0;
  context_.max_speed = scenario.swarm.speed * (1.0 + scenario.guidance.max_speed_ratio);
  context_.vehicle = energy_.vehicle();
  context_.world = &world_;
  planner_.reset(context_, seed_);

  recorder_ = std::make_unique<Recorder>(scenario, n);
  sense();
  buildView();
  updateThreats();
  record();
}

Simulator::~Simulator() = default;

void Simulator::sense() {
  const double rd = scenario_.sensing.detection_range;
  if (!perception_) {
    // Perfect, shared sensing (the paper's assumption): an obstacle is in the swarm's view, as it
    // is, while any member is within R_d.
    perceived_ = obstacles_;
    for (std::size_t j = 0; j < obstacles_.size(); ++j) {
      double nearest = kInfinity;
      for (const auto& m : members_)
        nearest = std::min(nearest, distance3(m.position, m.altitude, obstacles_[j].position,
                                              obstacles_[j].altitude));
      detected_[j] = nearest <= rd;
    }
    return;
  }
  // Tracked view: the members measure (ground truth within R_d, with noise and dropout),
  // broadcast, and track; the swarm's view of an obstacle is its most certain member track, and
  // the obstacle is detected while that track is within R_d of some member.
  perception_->update(steps_, members_, obstacles_);
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    detected_[j] = false;
    if (perception_->bestTracker(j) < 0) continue;
    perceived_[j] = perception_->fused(j);
    double nearest = kInfinity;
    for (const auto& m : members_)
      nearest = std::min(nearest, (m.position - perceived_[j].position).norm());
    detected_[j] = nearest <= rd;
  }
}

void Simulator::buildView() {
  view_.obstacles.clear();
  std::vector<int> view_index(obstacles_.size(), -1);
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    if (detected_[j]) {
      view_index[j] = int(view_.obstacles.size());
      view_.obstacles.push_back(perceived_[j]);
    }
  }
  view_.threats.clear();
  for (std::size_t j = 0; j < obstacles_.size(); ++j)
    if (view_index[j] >= 0 && active_[j]) view_.threats.push_back(view_index[j]);
}

void Simulator::updateThreats() {
  // The swarm starts avoiding an obstacle when any member is within D_a of it (D_a plus
  // avoid_lead_time times the obstacle's perceived speed). A member stops
  // avoiding it once the obstacle is behind the member (relative to the swarm's direction of
  // travel) and either receding from it (a member that followed a contour round a standing
  // obstacle would otherwise orbit it, inside D_a, for ever) or outside D_a and closing in too
  // slowly to come within D_a in sensing.release_window; the obstacle stops being a threat when
  // every member has passed it. Receding and closing are judged both at the member's present
  // velocity and at the velocity its guidance would give it once released (at the end of the
  // guidance arc step() would give it, at that arc's speed, up to max_speed_ratio above v_s for a
  // member catching up its slot): a member whose guidance would turn it back toward the obstacle,
  // or speed it up into it, is not released.
  const Vec2 centre = centroidOf(members_);
  const Vec2 to_goal = scenario_.swarm.destination - centre;
  const Vec2 travel = unitOr(to_goal, Vec2(std::cos(scenario_.swarm.heading), std::sin(scenario_.swarm.heading)));
  const double ahead = std::min(scenario_.guidance.lookahead, to_goal.norm());
  const double dt = scenario_.time_step;
  const bool guided_release = scenario_.sensing.release_guided != 0 && !obstacles_.empty();
  std::vector<Vec2> guided(guided_release ? members_.size() : 0);
  for (std::size_t i = 0; i < guided.size(); ++i) {
    // (before the guidance's separation of members)
    const Vec2 slot = centre + context_.formation_offsets[i];
    const Arc arc = nominalArc(members_[i], slot + travel * ahead,
                               (slot - members_[i].position).dot(travel), scenario_);
    const double end = arcEndHeading(arc);
    guided[i] = (dt > 0.0 ? arc.length / dt : members_[i].speed) * Vec2(std::cos(end), std::sin(end));
  }
  std::fill(modes_.begin(), modes_.end(), Mode::Nominal);
  const double d_obs = scenario_.safety.d_obs, d_obs_v = scenario_.safety.d_obs_vertical;
  const double vertical =
      scenario_.threeD() && d_obs > 0.0 && d_obs_v > 0.0 ? d_obs / d_obs_v : 1.0;
  // Everything here is decided from the perceived obstacles (the tracked view under imperfect
  // sensing).
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    // D_a is measured from the obstacle's surface, as d_obs is (a large body is seen as large).
    const double da = scenario_.sensing.avoid_distance +
                      scenario_.sensing.avoid_lead_time * perceived_[j].velocity.norm() +
                      perceived_[j].radius + scenario_.swarm.uav_radius;
    bool triggered = false, anyone_before = false;
    std::vector<bool> passed(members_.size());
    for (std::size_t i = 0; i < members_.size(); ++i) {
      const Vec2 rel = perceived_[j].position - members_[i].position;
      // (3-D: the distance in 3-D with vertical offsets counted as the safeguard counts them,
      // d_obs / d_obs_vertical times; the passing and closing below stay in the plane)
      const double d = distance3(perceived_[j].position, perceived_[j].altitude * vertical,
                                 members_[i].position, members_[i].altitude * vertical);
      triggered = triggered || d < da;
      const Vec2 closing = perceived_[j].velocity -
                           members_[i].speed * Vec2(std::cos(members_[i].heading),
                                                    std::sin(members_[i].heading));
      const Vec2 closing_guided =
          guided_release ? Vec2(perceived_[j].velocity - guided[i]) : closing;
      // d/dt |rel| > 0, at the present velocity and at the guidance's
      const bool receding = rel.dot(closing) > 0.0 && rel.dot(closing_guided) > 0.0;
      // Outside D_a is not enough when the obstacle closes in from behind (a fast crosser or a
      // chaser): the member is released only if, at its closing rate (the larger of the two),
      // the obstacle would take longer than sensing.release_window to come within D_a.
      const double closing_rate =
          receding || d <= 0.0 ? 0.0
                               : std::max(0.0, -std::min(rel.dot(closing), rel.dot(closing_guided)) / d);
      passed[i] = rel.dot(travel) < 0.0 &&
                  (receding || d - da > closing_rate * scenario_.sensing.release_window);
      anyone_before = anyone_before || !passed[i];
    }
    active_[j] = detected_[j] && (triggered || (active_[j] && anyone_before));
    if (!active_[j]) continue;
    // The encounter starts: could each member still hold d_obs from here (feasibility.hpp)? Judged
    // on the true states, once per (member, obstacle): alone, and jointly with the other obstacles.
    for (std::size_t i = 0; i < members_.size(); ++i) {
      if (encounters_[i][j] >= 0) continue;
      const EncounterLimits limits = encounterLimits(j);
      const Encounter e = encounterNow(i, j, false);
      encounters_[i][j] = canHoldSafeguard(e, limits) ? 1 : 0;
      joint_[i][j] = 0;
      if (encounters_[i][j] == 1)
        joint_[i][j] = canHoldSafeguard(encounterNow(i, j, true), limits) ? 1 : 0;
      if (encounters_[i][j] == 0 && reference_energy_)
        predicted_best_[i][j] = bestSafeguardDistance(e, limits) - obstacles_[j].radius -
                                scenario_.swarm.uav_radius;
    }
    for (std::size_t i = 0; i < members_.size(); ++i)
      if (!passed[i]) modes_[i] = Mode::Avoiding;
  }
  // An obstacle the swarm detects for the first time may leave no manoeuvre that holds d_obs from
  // it and from an obstacle a member is already avoiding: each such encounter that still holds
  // jointly, with the member outside d_obs, is judged again from here.
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    if (!detected_[k] || ever_detected_[k]) continue;
    ever_detected_[k] = true;
    for (std::size_t i = 0; i < members_.size(); ++i)
      for (std::size_t j = 0; j < obstacles_.size(); ++j) {
        if (j == k || joint_[i][j] != 1 || !active_[j]) continue;
        const EncounterLimits limits = encounterLimits(j);
        if ((members_[i].position - obstacles_[j].position).norm() < limits.required_distance)
          continue;  // already inside d_obs: as it was judged
        if (!canHoldSafeguard(encounterNow(i, j, true), limits)) joint_[i][j] = 0;
      }
  }
}

EncounterLimits Simulator::encounterLimits(std::size_t j) const {
  EncounterLimits limits;
  limits.required_distance =
      scenario_.safety.d_obs + obstacles_[j].radius + scenario_.swarm.uav_radius;
  limits.max_turn_rate = context_.max_turn_rate;
  limits.time_step = scenario_.time_step;
  return limits;
}

Encounter Simulator::encounterNow(std::size_t i, std::size_t j, bool joint) const {
  Encounter e;
  e.member = members_[i].position;
  e.heading = members_[i].heading;
  e.speed = members_[i].speed;
  e.obstacle = obstacles_[j].position;
  e.obstacle_velocity = obstacles_[j].velocity;
  if (world_.hasStaticObstacles())
    e.buildings = [this](const Vec2& p) {
      return world_.staticClearance(p, scenario_.swarm.uav_radius);
    };
  if (joint)
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
      if (k == j || !detected_[k]) continue;
      const double required = encounterLimits(k).required_distance;
      // One the member is already inside d_obs of is judged by its own encounter.
      if ((members_[i].position - obstacles_[k].position).norm() < required) continue;
      e.others.push_back({obstacles_[k].position, obstacles_[k].velocity, required});
    }
  return e;
}

void Simulator::streamSamplesTo(SampleSink* sink) { recorder_->streamTo(sink); }

void Simulator::record() { recorder_->samples(time_, members_, modes_, obstacles_); }

bool Simulator::step() {
  if (finished_) return false;
  const std::size_t n = members_.size();
  const double dt = scenario_.time_step;

  // Phase 1: everyone plans from the same snapshot (the perception of this instant was taken at
  // the end of the previous step; the view is rebuilt with the threats decided since).
  buildView();
  const Vec2 centre = centroidOf(members_);
  const Vec2 to_goal = scenario_.swarm.destination - centre;
  const Vec2 travel = unitOr(to_goal, Vec2(std::cos(scenario_.swarm.heading),
                                           std::sin(scenario_.swarm.heading)));
  const double ahead = std::min(scenario_.guidance.lookahead, to_goal.norm());
  view_.time = time_;
  view_.step = steps_;
  view_.members = members_;
  view_.previous_arcs = previous_arcs_;
  view_.modes = modes_;
  view_.nominal.resize(n);
  const GuidanceSpec& g = scenario_.guidance;
  // d_v2v is measured between the members' surfaces.
  const double separation = scenario_.safety.d_v2v + 2.0 * scenario_.swarm.uav_radius +
                            g.separation_margin;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 slot = centre + context_.formation_offsets[i];
    const double along = (slot - members_[i].position).dot(travel);
    const Vec2 target = slot + travel * ahead;
    view_.nominal[i] = nominalArc(members_[i], target, along, scenario_);
  }
  // 3-D: the guidance climbs (or descends) each member toward its altitude, within the vehicle's
  // limits; the separation below works in the plane.
  std::vector<double> guided_climb(scenario_.threeD() ? n : 0, 0.0);
  for (std::size_t i = 0; i < guided_climb.size(); ++i)
    guided_climb[i] = limitClimbRate(
        g.altitude_gain * (altitude_targets_[i] - members_[i].altitude), members_[i], scenario_,
        energy_.vehicle());
  // Members returning to their slots may cross each other's way, or a building's: the guidance
  // steers them apart. Each expects the others to fly their plain guidance arc (avoiding members
  // their previous curvature) or the arc already chosen for them this step.
  if (g.separation_gain > 0.0) {
    std::vector<Arc> expected(n);
    std::vector<std::vector<World::SurfaceHalfPlane>> buildings(n);
    const double reach = scenario_.swarm.speed * (1.0 + g.max_speed_ratio) *
                             std::max(g.separation_horizon, dt) + separation;
    for (std::size_t i = 0; i < n; ++i) {
      const UavState& m = members_[i];
      expected[i] = modes_[i] == Mode::Nominal
                        ? view_.nominal[i]
                        : Arc{m.position, m.heading, previous_arcs_[i].curvature, m.speed * dt};
      if (modes_[i] == Mode::Nominal) buildings[i] = world_.nearbySurfaces(m.position, reach);
    }
    // Member by member (each sees the choices made before it), twice.
    GuidancePredictions predictions;
    predictions.setDrift(travel * (scenario_.swarm.speed * dt));
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t i = 0; i < n; ++i)
        if (modes_[i] == Mode::Nominal)
          expected[i] = separatedArc(i, view_.nominal[i], expected, separation, scenario_,
                                     buildings[i], predictions);
    // A member's last choice was made against the choices before it of the members after it: if
    // one of those has since moved into it this step, it chooses again (a few times at most).
    const double contact = 2.0 * scenario_.swarm.uav_radius;
    for (int repair = 0; repair < kRepairs; ++repair) {
      bool any = false;
      for (std::size_t i = 0; i < n; ++i)
        if (modes_[i] == Mode::Nominal && touchesAnother(expected, i, contact)) {
          expected[i] = separatedArc(i, view_.nominal[i], expected, separation, scenario_,
                                     buildings[i], predictions);
          any = true;
        }
      if (!any) break;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (modes_[i] == Mode::Nominal) view_.nominal[i] = expected[i];
  }
  // 3-D: the planners see the guidance's climb on its arcs.
  for (std::size_t i = 0; i < guided_climb.size(); ++i)
    view_.nominal[i] = withClimbRate(view_.nominal[i], guided_climb[i], dt);
  // The planner may take over members the guidance would fly where it judges them unsafe: they
  // avoid for this step. Its time counts as planning time where plan() runs (at a step where no
  // member avoids, the claim's test is not timed).
  const auto t_claim = Clock::now();
  if (!view_.obstacles.empty() &&
      std::find(modes_.begin(), modes_.end(), Mode::Nominal) != modes_.end()) {
    std::vector<bool> claimed(n, false);
    planner_.claim(view_, claimed);
    for (std::size_t i = 0; i < n; ++i)
      if (claimed[i] && modes_[i] == Mode::Nominal) modes_[i] = view_.modes[i] = Mode::Avoiding;
  }
  std::vector<Arc> arcs = view_.nominal;
  const int avoiding = int(std::count(modes_.begin(), modes_.end(), Mode::Avoiding));
  if (avoiding > 0) {
    planner_.plan(view_, arcs);
    const double seconds = std::chrono::duration<double>(Clock::now() - t_claim).count();
    recorder_->planTime(seconds / std::max(1, planner_.plannedMembers(view_)));
  }

  // Phase 2: everyone moves.
  std::vector<double> start_altitudes;
  if (scenario_.threeD())
    for (const UavState& m : members_) start_altitudes.push_back(m.altitude);
  for (std::size_t i = 0; i < n; ++i) {
    UavState& m = members_[i];
    const bool is_avoiding = modes_[i] == Mode::Avoiding;
    bool rejected = false;
    Arc arc = arcs[i];
    if (is_avoiding && !feasible(arc, m, scenario_)) {
      // An impossible arc is refused: the member holds its course for the step.
      rejected = true;
      arc = {m.position, m.heading, 0.0, m.speed * dt};
    }
    const double jump = wrapAngle(arc.heading - m.heading);
    const double speed = arc.length / dt;
    // 3-D: the guidance's climb for a nominal member; the planner's for an avoiding one, as
    // closely as the vehicle's vertical limits and the altitude band let it follow.
    double climb_rate = 0.0;
    if (scenario_.threeD()) {
      climb_rate = is_avoiding ? limitClimbRate(rejected ? m.climb_rate : arc.climb * speed, m,
                                                scenario_, energy_.vehicle())
                               : guided_climb[i];
      arc = withClimbRate(arc, climb_rate, dt);
      if (arc.length == 0.0) climb_rate = 0.0;
    }
    // Speeding up costs its kinetic energy on top of the steady power (braking recovers nothing).
    StepEnergy energy = climb_rate == 0.0
                            ? energy_.step(speed, arc.curvature, arc.length, jump)
                            : energy_.step(speed, arc.curvature, arc.length, jump, climb_rate);
    energy.flight += energy_.speedChange(m.speed, speed);
    recorder_->motion(i, arc, jump, energy, is_avoiding, rejected);
    m.position = arcEnd(arc);
    m.heading = arcEndHeading(arc);
    m.speed = speed;
    if (scenario_.threeD()) {
      m.altitude += climb_rate * dt;
      m.climb_rate = climb_rate;
    }
    previous_arcs_[i] = arc;
  }
  // Safety over the step, from the state at its start: previous_arcs_ are the arcs just flown.
  if (reference_energy_)
    recorder_->sweep(time_, previous_arcs_, start_altitudes, obstacles_, world_, encounters_,
                     joint_);
  for (auto& o : obstacles_) {
    o.position += o.velocity * dt;
    if (scenario_.threeD()) o.altitude += o.climb_rate * dt;
  }
  time_ = double(++steps_) * dt;

  sense();
  buildView();
  updateThreats();
  record();

  const bool at_goal = distanceToGoal() <= scenario_.guidance.goal_tolerance;
  reached_goal_ = at_goal;
  finished_ = at_goal || time_ >= scenario_.max_time - 1e-9;
  return !finished_;
}

Flight Simulator::run(const std::string& planner_name, const std::string& planner_type) {
  const auto t0 = Clock::now();
  while (step()) {
  }
  Flight flight = finish(planner_name, planner_type);
  flight.metrics.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return flight;
}

Flight Simulator::finish(const std::string& planner_name, const std::string& planner_type) {
  finished_ = true;
  Flight flight = recorder_->finish(steps_, time_, reached_goal_);
  flight.metrics.scenario = scenario_.name;
  flight.metrics.planner = planner_name;
  flight.metrics.planner_type = planner_type;
  flight.metrics.seed = seed_;
  if (reference_energy_) {
    // What avoiding cost: the flight energy above the same swarm's flight with nothing to avoid.
    const ReferenceFlight& ref = referenceFlight(scenario_, seed_);
    FlightMetrics& m = flight.metrics;
    m.reference_flight_energy = ref.flight_energy;
    // How much closer than the criterion's best manoeuvre a member came where d_obs could not be
    // held.
    const auto& closest = recorder_->infeasibleClosest();
    for (std::size_t i = 0; i < closest.size() && i < predicted_best_.size(); ++i)
      for (std::size_t j = 0; j < closest[i].size() && j < predicted_best_[i].size(); ++j)
        if (std::isfinite(predicted_best_[i][j]) && std::isfinite(closest[i][j]))
          m.infeasible_shortfall =
              std::max(m.infeasible_shortfall, predicted_best_[i][j] - closest[i][j]);
    m.avoidance_energy = m.flight_energy - ref.flight_energy;
    for (std::size_t i = 0; i < m.uavs.size() && i < ref.uav_flight_energy.size(); ++i) {
      m.uavs[i].reference_flight_energy = ref.uav_flight_energy[i];
      m.uavs[i].avoidance_energy = m.uavs[i].flight_energy - ref.uav_flight_energy[i];
    }
  }
  return flight;
}

double Simulator::distanceToGoal() const {
  if (!scenario_.threeD()) return (centroidOf(members_) - scenario_.swarm.destination).norm();
  double altitude = 0.0;
  for (const UavState& m : members_) altitude += m.altitude;
  altitude /= double(members_.size());
  return distance3(centroidOf(members_), altitude, scenario_.swarm.destination,
                   scenario_.swarm.destination_altitude);
}

double Simulator::turningEnergy() const { return recorder_->turningEnergy(); }
std::pair<double, double> Simulator::memberEnergy(std::size_t i) const {
  return recorder_->memberEnergy(i);
}

}  // namespace e2coop
