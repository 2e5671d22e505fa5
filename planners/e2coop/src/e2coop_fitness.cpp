#include "e2coop/planners/e2coop_fitness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "e2coop/arc.hpp"
#include "e2coop/box.hpp"
#include "e2coop/closest_approach.hpp"
#include "e2coop/vector_math.hpp"

namespace e2coop {
namespace {

/// Squared closest distance of two points moving linearly from a0, b0 to a1, b1 over one interval.
double closestOnSegment2(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  return closestOffset(a0, a1, b0, b1).squaredNorm();
}

/// The longest path, in steps, the clearance term compares (a straight-on body's).
constexpr int kMaxSteps = 64;

}  // namespace

ArcFitness::ArcFitness(const EnvironmentField& field, const Vec2& start, double previous_heading,
                       double level, double length, double duration, const FitnessOptions& options,
                       const Clearances* clearances)
    : field_(field),
      start_(start),
      previous_heading_(previous_heading),
      level_(level),
      length_(length),
      duration_(duration),
      options_(options),
      clearances_(clearances),
      inv_two_sigma2_(1.0 / (2.0 * options.edge_width * options.edge_width)) {
  if (options.vehicle != nullptr && options.cruise_speed > 0.0 && duration > 0.0) {
    const EnergyModel& model = *options.vehicle;
    const double vs = options.cruise_speed;
    cruise_power_ = model.power(vs, 0.0);
    energy_unit_ = model.step(vs, 0.0, vs * duration, std::max(options.turn_reference, 1e-6)).flight -
                   cruise_power_ * duration;
    if (!(energy_unit_ > 0.0)) energy_unit_ = 0.0;
  }
  // The longest straight-on path any body compares with.
  if (clearances_ != nullptr)
    for (const auto& body : clearances_->bodies)
      if (body.path != nullptr && body.straight_on)
        straight_count_ = std::max(straight_count_, std::min(int(body.path->size()), kMaxSteps));
  if (clearances_ != nullptr) {
    const int horizon = std::min(std::max(1, options_.horizon), kMaxSteps);
    boxes_.assign(clearances_->bodies.size(), BodyBox{});
    for (std::size_t j = 0; j < clearances_->bodies.size(); ++j) {
      const Clearances::Body& body = clearances_->bodies[j];
      if (body.path == nullptr) continue;
      BodyBox& box = boxes_[j];
      const Vec2& drift = clearances_->drift;
      const int n = std::min(int(body.path->size()), body.straight_on ? kMaxSteps : horizon);
      box.path = Box::of(body.start, *body.path, n);
      box.path_drifting = Box::drifting(body.start, *body.path, n, drift);
      auto extent = [](const Box& b) { return (b.hi - b.lo).sum(); };
      double in_place = extent(box.path), drifting = extent(box.path_drifting);
      if (body.turning_path != nullptr) {
        const int m = std::min(int(body.turning_path->size()), horizon);
        box.turning = Box::of(body.start, *body.turning_path, m);
        box.turning_drifting = Box::drifting(body.start, *body.turning_path, m, drift);
        in_place += extent(box.turning);
        drifting += extent(box.turning_drifting);
      }
      box.drifts = drifting < in_place;
      // A body adds to the term only when the candidate comes within its separation; a lingering
      // one may add at any distance (clearanceTerm).
      box.skippable = !(body.linger_speed > 0.0 && body.linger_weight > 0.0);
    }
  }
  if (clearances_ != nullptr && options_.speed_bound > 0.0 && duration_ > 0.0) {
    const int horizon = std::min(std::max(1, options_.horizon), kMaxSteps);
    beyond_.assign(clearances_->bodies.size(), 0);
    for (std::size_t j = 0; j < clearances_->bodies.size(); ++j) {
      const Clearances::Body& body = clearances_->bodies[j];
      if (body.path == nullptr) continue;
      const int n = std::min(int(body.path->size()), body.straight_on ? kMaxSteps : horizon);
      // A lingering body is never skipped: its lingering cost counts whenever the closest approach
      // is within separation + linger_band, and that closest approach starts at the separation
      // (clearanceTerm), so it counts at any distance.
      if (body.linger_speed > 0.0 && body.linger_weight > 0.0) continue;
      bool beyond = beyondReach(*body.path, body.start, n, body.separation);
      if (beyond && body.turning_path != nullptr)
        beyond = beyondReach(*body.turning_path, body.start,
                             std::min(int(body.turning_path->size()), horizon), body.separation);
      beyond_[j] = beyond ? 1 : 0;
    }
  }
}

bool ArcFitness::beyondReach(const std::vector<Vec2>& path, const Vec2& from, int n,
                             double reach) const {
  // Over step h (0-based) the candidate is within speed_bound * duration * (h + 1) of its start
  // (however it turns, and with speed_trend up to max_speed per step), and the body on the segment
  // from its point before to path[h]: beyond reach if that segment stays farther than the sum.
  const double v = std::max(options_.speed_bound, options_.speed_trend ? options_.max_speed : 0.0);
  const double clear = reach * (1.0 + 1e-9) + 1e-9;  // a hair beyond: rounding never flips it
  Vec2 b = from;
  for (int h = 0; h < n; ++h) {
    const Vec2& b_next = path[std::size_t(h)];
    // The start point held still against the body's segment: its distance to the segment.
    const double gap = std::sqrt(closestOnSegment2(start_, start_, b, b_next));
    if (gap - v * duration_ * (h + 1) < clear) return false;
    b = b_next;
  }
  return true;
}

const EnergyModel::SpeedPowers& ArcFitness::powersAt(double speed, double curvature,
                                                     bool& solved, double& arc_power) const {
  solved = false;
  for (std::size_t k = 0; k < speed_memo_used_; ++k)
    if (speed_memo_[k].speed == speed) return speed_memo_[k];
  // A new speed: its two powers and the arc's solved side by side.
  EnergyModel::SpeedPowers& slot = speed_memo_[speed_memo_next_];
  slot = options_.vehicle->speedPowers(speed, curvature, arc_power);
  solved = true;
  speed_memo_next_ = (speed_memo_next_ + 1) % kSpeedMemo;
  speed_memo_used_ = std::min(speed_memo_used_ + 1, kSpeedMemo);
  return slot;
}

double ArcFitness::energyTerm(double omega, double kappa, double speed) const {
  const double length = speed * duration_;
  const double jump = std::abs(wrapAngle(omega - previous_heading_));
  if (!(energy_unit_ > 0.0)) return proxyTurning(jump, kappa, length, speed);
  // Straight flight's power at the candidate's speed, shared by the turning and the speed cost.
  const EnergyModel& model = *options_.vehicle;
  double turning;
  double straight_power;
  if (options_.power_energy && speed > 0.0) {
    bool solved = false;
    double arc_power = 0.0;
    const EnergyModel::SpeedPowers& at = powersAt(speed, kappa, solved, arc_power);
    straight_power = at.straight;
    const double flight = solved ? model.stepFlight(speed, kappa, length, jump, at, arc_power)
                                 : model.stepFlight(speed, kappa, length, jump, at);
    turning = (flight - straight_power * duration_) / energy_unit_;
  } else {
    straight_power = model.power(speed, 0.0);
    const double r = speed / options_.cruise_speed;
    turning = proxyTurning(jump, kappa, length, speed) * (r * r);
  }
  return turning + speedCost(speed, straight_power);
}

double ArcFitness::proxyTurning(double jump, double kappa, double length, double speed) const {
  double arc_weight = 1.0;
  if (options_.bank_weighted) {
    constexpr double kGravity = 9.81;
    const double tan_beta = speed * speed * std::abs(kappa) / kGravity;
    arc_weight = tan_beta / std::sqrt(1.0 + tan_beta * tan_beta);  // sin(atan(x))
  }
  return (jump + arc_weight * std::abs(kappa) * length) / std::max(options_.turn_reference, 1e-12);
}

double ArcFitness::speedCost(double speed) const {
  if (!(energy_unit_ > 0.0)) return 0.0;
  return speedCost(speed, options_.vehicle->power(speed, 0.0));
}

double ArcFitness::speedCost(double speed, double straight_power) const {
  const EnergyModel& model = *options_.vehicle;
  const double vs = options_.cruise_speed;
  const double v0 = options_.entry_speed;
  const double steady = duration_ * (straight_power - speed * cruise_power_ / vs);
  // The kinetic energy still to regain before cruising again, and what speeding up pays now.
  auto owed = [&](double v) { return v < vs ? model.speedChange(v, vs) : 0.0; };
  const double kinetic = model.speedChange(v0, speed) + owed(speed) - owed(v0);
  return (steady + kinetic) / energy_unit_;
}

double ArcFitness::edgeResponse(const Vec2& q, double t) const {
  Vec2 g(0, 0);
  double depth = 0.0;
  // With a fixed edge gradient (the field-unit edge) the field's gradient is not needed.
  const bool fixed = options_.edge_gradient > 0.0;
  const double value = fixed ? field_.valueAndDepth(q, t, &depth)
                             : field_.valueAndGradient(q, g, t, &depth);
  return edgeOf(value, depth,
                fixed ? options_.edge_gradient * options_.edge_gradient : g.squaredNorm());
}

double ArcFitness::edgeOf(double value, double depth, double g2) const {
  const double diff = value - level_;
  // The binary field is 1 throughout a forbidden area (its plateau is the field's maximum): no edge
  // inside, whatever the other sources' gradients say (paper: "there is no edge within D_obs").
  // Scored below any point outside, and the deeper the worse, so that a member that can no longer
  // stay out still takes the way that leaves soonest rather than the straightest.
  if (depth > 0.0) return -depth;
  if (diff == 0.0) return 1.0;  // on the level set, also where the field is flat
  if (g2 <= 0.0) return 0.0;  // flat field off the level: no edge here
  const double s2 = diff * diff / g2;
  // The exp the safety term's batches use (vector_math.hpp), so that one sample gives the same
  // response alone as in a batch.
  return expOne(-s2 * inv_two_sigma2_);
}

double ArcFitness::safetyTerm(double omega, double kappa, double speed) const {
  const double length = speed * duration_;
  // Walks the arc by exact chord increments: the step between consecutive samples is a chord of
  // length ds * sinc(kappa ds / 2) that turns by kappa ds each time (two trig calls per arc).
  const int horizon = std::max(1, options_.horizon);
  const int k_max = std::max(1, options_.samples) * horizon;
  const double ds = length * horizon / k_max;
  const double dt = duration_ * horizon / k_max;
  const double half = 0.5 * kappa * ds;
  const double chord = std::abs(half) < 1e-4 ? ds * (1.0 - half * half / 6.0)
                                             : ds * std::sin(half) / half;
  Vec2 step = chord * Vec2(std::cos(omega + half), std::sin(omega + half));
  const double c = std::cos(kappa * ds), s = std::sin(kappa * ds);
  Vec2 q = start_;
  double sum = 0.0;
  if (!(options_.edge_gradient > 0.0)) {
    // The edge in metres needs the field's gradient at each sample: one sample at a time.
    for (int k = 1; k <= k_max; ++k) {
      q += step;
      sum += edgeResponse(q, k * dt);
      step = Vec2(c * step.x() - s * step.y(), s * step.x() + c * step.y());
    }
    return -sum / k_max;
  }
  // The field-unit edge: the samples' points first, then the field at all of them as one batch
  // (EnvironmentField::valuesAndDepths, the same values to the bit as one at a time), then their
  // edge responses summed in the samples' order (the same sum as above).
  constexpr int kBatch = 32;
  double xs[kBatch], ys[kBatch], ts[kBatch], values[kBatch], depths[kBatch], responses[kBatch];
  const double g2 = options_.edge_gradient * options_.edge_gradient;
  for (int first = 1; first <= k_max; first += kBatch) {
    const int n = std::min(kBatch, k_max - first + 1);
    for (int i = 0; i < n; ++i) {
      q += step;
      xs[i] = q.x();
      ys[i] = q.y();
      ts[i] = (first + i) * dt;
      step = Vec2(c * step.x() - s * step.y(), s * step.x() + c * step.y());
    }
    field_.valuesAndDepths(n, xs, ys, ts, values, depths);
    // edgeOf's arithmetic for the whole batch: the exponents, one batched exp, then the cases.
    for (int i = 0; i < n; ++i) {
      const double diff = values[i] - level_;
      responses[i] = -(diff * diff / g2) * inv_two_sigma2_;
    }
    expBatch(n, responses, responses);
    for (int i = 0; i < n; ++i) {
      const double diff = values[i] - level_;
      sum += depths[i] > 0.0 ? -depths[i] : diff == 0.0 ? 1.0 : responses[i];
    }
  }
  return -sum / k_max;
}

double ArcFitness::clearanceTerm(double omega, double kappa, double speed) const {
  if (clearances_ == nullptr) return 0.0;
  const double length = speed * duration_;
  const int horizon = std::min(std::max(1, options_.horizon), kMaxSteps);
  // The candidate over the horizon on its curvature, and over up to kMaxSteps as a manoeuvre:
  // turning on at its curvature until its heading is escape_turn from the heading it started
  // from (0: not beyond the first step), then straight on (computed when a body asks for it).
  const Arc arc{start_, omega, kappa, length * horizon};
  Vec2 curved[kMaxSteps], straight[kMaxSteps], trended[kMaxSteps];
  bool curved_done = false, straight_done = false, trended_done = false;
  // Each path's box of place (with the start), made with it when bodies may be skipped by boxes;
  // its box in the drifting frame (Clearances::drift) when a body that keeps a smaller box there
  // than in place (BodyBox::drifts: one flying with the swarm) first asks, over the steps that
  // body compares.
  struct Boxes {
    Box place;
    Box drifting;
    int drifting_steps = -1;  ///< the steps `drifting` was made over (-1: not yet)
  };
  Boxes curved_box, straight_box, trended_box;
  const bool boxes = options_.skip_apart_bodies;
  auto boxesOf = [&](const Vec2* path, int n) {
    Boxes b;
    b.place = Box::of(start_, path, n);
    return b;
  };
  auto driftingOf = [&](Boxes& mine, const Vec2* path, int n) -> const Box& {
    if (mine.drifting_steps != n) {
      mine.drifting = Box::drifting(start_, path, n, clearances_->drift);
      mine.drifting_steps = n;
    }
    return mine.drifting;
  };
  auto curvedPath = [&]() -> const Vec2* {  // made when a body or a wall first asks for it
    if (!curved_done) {
      arcWalk(arc, length, horizon, curved);
      if (boxes) curved_box = boxesOf(curved, horizon);
    }
    curved_done = true;
    return curved;
  };
  // With `trend`, the candidate keeps changing its speed as it did in its first step (slowing down
  // or speeding up at that rate) until the band's limit (options' speed_trend). Only the first
  // `count` points are built (the longest path a body asks for).
  auto manoeuvre = [&](bool trend, Vec2* out, int count) {
    Arc step_arc{start_, omega, kappa, length};
    out[0] = arcEnd(step_arc);
    double heading = omega + kappa * length;
    const double limit = options_.escape_turn;
    const double rate = trend ? speed - options_.entry_speed : 0.0;
    double v = speed, len = length;
    bool flat = false;  // once a step is straight, every later one is (same heading, same test)
    Vec2 direction(0, 0);
    // The point before, kept in registers: the straight stretch is a chain of additions.
    Vec2 last = out[0];
    int h = 1;
    for (; h < count; ++h) {
      if (trend) {
        v = std::clamp(v + rate, options_.min_speed, options_.max_speed);
        len = v * duration_;
      }
      double k = 0.0;
      if (!flat) {
        const double turned = wrapAngle(heading - previous_heading_);
        if (limit > 0.0 && std::abs(turned) < limit && kappa != 0.0 &&
            (turned == 0.0 || (turned > 0.0) == (kappa > 0.0))) {
          // Turn on, but not past the limit.
          const double room = limit - std::abs(turned);
          k = std::copysign(std::min(std::abs(kappa), room / std::max(len, 1e-9)), kappa);
        }
        if (k == 0.0) {
          flat = true;
          direction = Vec2(std::cos(heading), std::sin(heading));
        }
      }
      if (flat) {
        last = last + len * direction;
        out[h] = last;
        if (!trend) {
          ++h;
          break;  // the same step from here on
        }
      } else {
        step_arc = {last, heading, k, len};
        last = arcEnd(step_arc);
        out[h] = last;
        heading += k * len;
      }
    }
    const Vec2 step = len * direction;  // only used when the loop above left a straight stretch
    for (; h < count; ++h) {
      last = last + step;
      out[h] = last;
    }
  };
  const bool can_trend = options_.speed_trend && duration_ > 0.0 &&
                         options_.max_speed >= options_.min_speed;
  auto straightPath = [&](bool trend) -> const Vec2* {
    if (trend && can_trend) {
      if (!trended_done) {
        manoeuvre(true, trended, straight_count_);
        if (boxes) trended_box = boxesOf(trended, straight_count_);
      }
      trended_done = true;
      return trended;
    }
    if (!straight_done) {
      manoeuvre(false, straight, straight_count_);
      if (boxes) straight_box = boxesOf(straight, straight_count_);
    }
    straight_done = true;
    return straight;
  };
  auto boxOf = [&](const Vec2* own) -> Boxes& {
    return own == curved ? curved_box : own == straight ? straight_box : trended_box;
  };
  double sum = 0.0;
  // The squared closest distance over each step between the candidate's path and a body's, kept
  // for the next body when it moves along the same path against the same candidate path (an
  // obstacle's contact and D_obs bodies).
  double d2s[kMaxSteps];
  const std::vector<Vec2>* cached_path = nullptr;
  const Vec2* cached_own = nullptr;
  Vec2 cached_start(0, 0);
  int cached_n = -1;
  double cached_counts = 0.0;
  const bool cull = !beyond_.empty() && speed <= options_.speed_bound;
  for (std::size_t j = 0; j < clearances_->bodies.size(); ++j) {
    const Clearances::Body& body = clearances_->bodies[j];
    if (body.path == nullptr || (cull && beyond_[j] != 0)) continue;
    const std::vector<Vec2>& path = *body.path;
    const int n = std::min(int(path.size()), body.straight_on ? kMaxSteps : horizon);
    const Vec2* own = body.straight_on ? straightPath(body.speed_trend) : curvedPath();
    // A body whose boxes, of place or of the moment, are farther than its separation from the
    // candidate's adds exactly nothing.
    if (boxes && boxes_[j].skippable) {
      const double clear = body.separation * (1.0 + 1e-9) + 1e-9;  // rounding never flips it
      const BodyBox& b = boxes_[j];
      auto apart = [&](const Vec2* mine, int steps, const Box& place, const Box& drifting) {
        Boxes& at = boxOf(mine);
        return at.place.apartFrom(place, clear) ||
               (b.drifts && driftingOf(at, mine, steps).apartFrom(drifting, clear));
      };
      bool skip = apart(own, n, b.path, b.path_drifting);
      if (skip && body.turning_path != nullptr)
        skip = apart(curvedPath(), horizon, b.turning, b.turning_drifting);
      if (skip) {
        ++skipped_apart_;
        continue;
      }
    }
    // The distance below which a step's approach can count: the separation (the closest approach
    // starts there, also for a lingering body's band test below).
    const bool lingers = body.linger_speed > 0.0 && n >= 2 && duration_ > 0.0;
    const double counts = body.separation;
    if (body.path != cached_path || own != cached_own || n != cached_n ||
        body.start != cached_start || cached_counts < counts) {
      // A step whose offsets at both ends lie beyond `far` on the same side in x or in y stays
      // beyond it throughout (the offset moves on the segment between them): its approach cannot
      // count, and is kept as infinite (a hair beyond, so that rounding never flips it).
      const double far = counts * (1.0 + 1e-9) + 1e-9;
      Vec2 r0 = start_ - body.start;
      for (int h = 0; h < n; ++h) {
        const Vec2 r1 = own[h] - path[std::size_t(h)];
        if (boxes && apartOnOneSide(r0, r1, far)) {
          d2s[h] = std::numeric_limits<double>::infinity();
          ++steps_skipped_;
        } else {
          d2s[h] = closestOffset(r0, r1 - r0).squaredNorm();
        }
        r0 = r1;
      }
      cached_path = body.path;
      cached_own = own;
      cached_n = n;
      cached_start = body.start;
      cached_counts = counts;
    }
    const double s2 = body.separation * body.separation;
    double closest2 = s2;
    auto shortfall = [&](double d2) {
      return std::min(body.cap, body.ramp > 0.0 ? (body.separation - std::sqrt(d2)) / body.ramp
                                                : 1.0 - std::sqrt(d2) / body.separation);
    };
    if (body.urgency > 0.0) {
      // The worst step, each weighted by how soon it comes (min(1, urgency / t)).
      double worst = 0.0;
      for (int h = 0; h < n; ++h) {
        const double d2 = d2s[h];
        if (d2 < s2) {
          const double x = shortfall(d2);
          worst = std::max(worst, x * x * std::min(1.0, body.urgency / (duration_ * (h + 1))));
        }
      }
      sum += body.weight * worst;
      continue;
    }
    for (int h = 0; h < n; ++h) closest2 = std::min(closest2, d2s[h]);
    if (lingers) {
      const double reach = body.separation + body.linger_band;
      if (closest2 < reach * reach) {
        const Vec2 relative = ((own[n - 1] - own[n - 2]) - (path[std::size_t(n - 1)] -
                                                            path[std::size_t(n - 2)])) / duration_;
        const double x = 1.0 - relative.norm() / body.linger_speed;
        if (x > 0.0) sum += body.linger_weight * x * x;
      }
    }
    if (body.turning_path != nullptr) {
      const std::vector<Vec2>& turning = *body.turning_path;
      const int m = std::min(int(turning.size()), horizon);
      curvedPath();
      Vec2 a2 = start_, b2 = body.start;
      for (int h = 0; h < m; ++h) {
        closest2 = std::min(closest2, closestOnSegment2(a2, curved[h], b2, turning[std::size_t(h)]));
        a2 = curved[h];
        b2 = turning[std::size_t(h)];
      }
    }
    if (closest2 >= s2) continue;
    const double x = shortfall(closest2);
    sum += body.weight * x * x;
  }
  if (options_.static_margin > 0.0 && !clearances_->walls.empty()) {
    curvedPath();
    const double inv_margin = 1.0 / options_.static_margin;
    for (const auto& wall : clearances_->walls) {
      for (int h = 0; h < horizon; ++h) {
        const double x = 1.0 - (curved[h] - wall.point).dot(wall.normal) * inv_margin;
        if (x > 0.0) sum += std::min(x, 2.0) * std::min(x, 2.0);
      }
    }
  }
  return sum;
}

double ArcFitness::operator()(double omega, double kappa, double speed) const {
  double f = options_.lambda1 * energyTerm(omega, kappa, speed) +
             (1.0 - options_.lambda1) * safetyTerm(omega, kappa, speed);
  if (clearances_ != nullptr && options_.clearance_weight > 0.0)
    f += options_.clearance_weight * clearanceTerm(omega, kappa, speed);
  return f;
}

}  // namespace e2coop
