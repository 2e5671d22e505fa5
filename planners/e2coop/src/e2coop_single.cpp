#include "e2coop/planners/e2coop_single.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <utility>

#include "e2coop/arc.hpp"

namespace e2coop {
namespace {

constexpr double kTimeStep = 0.2;   ///< s: the swarm's planning period; the robot's speed is L / dt
constexpr double kSwarmStep = 2.0;  ///< m: one step of the swarm at its defaults (10 m/s x 0.2 s)
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }

/// Clearance, validity and nearest obstacle points of one problem (see the header comment).
class Oracle {
 public:
  Oracle(const SingleProblem& problem, const E2CoopSingleParams& params)
      : pb_(problem),
        sp_(params),
        step_(problem.step),
        h_(params.gradient_step * problem.step),
        reach_((params.avoid_steps + params.safety_steps) * problem.step) {}

  bool inBounds(const Vec2& q) const {
    return q.x() >= pb_.lower.x() && q.y() >= pb_.lower.y() && q.x() <= pb_.upper.x() &&
           q.y() <= pb_.upper.y();
  }
  /// Not in an obstacle (the bounds are not obstacles: the field ignores them).
  bool free(const Vec2& q) const {
    if (pb_.valid && !pb_.valid(q)) return false;
    if (pb_.clearance && !(pb_.clearance(q) > 0.0)) return false;
    return true;
  }
  bool valid(const Vec2& q) const { return inBounds(q) && free(q); }

  /// The clearance, or without a clearance function the distance to the nearest invalid point
  /// found by the rays (at most reach = D_a + d_s).
  double clearance(const Vec2& q) const {
    if (pb_.clearance) return pb_.clearance(q);
    Vec2 b = Vec2::Zero();
    if (!free(q)) return 0.0;
    return rayBoundary(q, reach_, b) ? (b - q).norm() : reach_;
  }

  /// The nearest obstacle point b from q; false when none is found (or, without a clearance
  /// function, none within `limit`).
  bool boundary(const Vec2& q, double limit, Vec2& b) const {
    if (!pb_.clearance) return free(q) && rayBoundary(q, limit, b);
    Vec2 x = q;
    for (int it = 0; it < 2; ++it) {
      const double c = pb_.clearance(x);
      if (!std::isfinite(c)) return false;
      const Vec2 g = gradient(x);
      const double g2 = g.squaredNorm();
      if (!(g2 > 1e-18)) return false;  // flat clearance (or a ridge): no direction
      x -= (c / g2) * g;
    }
    if (!x.allFinite()) return false;
    b = x;
    return true;
  }

  /// Central differences with step h.
  Vec2 gradient(const Vec2& x) const {
    const Vec2 ex(h_, 0.0), ey(0.0, h_);
    return {(pb_.clearance(x + ex) - pb_.clearance(x - ex)) / (2.0 * h_),
            (pb_.clearance(x + ey) - pb_.clearance(x - ey)) / (2.0 * h_)};
  }

  double reach() const { return reach_; }

 private:
  /// `rays` rays from q, marched at L / 4 up to `limit`, the first invalid point refined by eight
  /// bisections; the nearest hit.
  bool rayBoundary(const Vec2& q, double limit, Vec2& b) const {
    const int rays = std::max(4, sp_.rays);
    const double dr = 0.25 * step_;
    double best = kInf;
    for (int k = 0; k < rays; ++k) {
      const Vec2 d = unit(2.0 * M_PI * k / rays);
      for (double r = dr; r <= std::min(limit, best) + 1e-12; r += dr) {
        // The bounds are not obstacles: a checker that also refuses states outside them (OMPL's
        // demos do) must not make walls of them.
        if (!inBounds(q + r * d)) break;
        if (free(q + r * d)) continue;
        double lo = r - dr, hi = r;
        for (int i = 0; i < 8; ++i) {
          const double mid = 0.5 * (lo + hi);
          (free(q + mid * d) ? lo : hi) = mid;
        }
        if (hi < best) {
          best = hi;
          b = q + hi * d;
        }
        break;
      }
    }
    return best < kInf;
  }

  const SingleProblem& pb_;
  const E2CoopSingleParams& sp_;
  double step_, h_, reach_;
};

/// Circle through three points; false when they are (nearly) collinear.
bool circumcircle(const Vec2& a, const Vec2& b, const Vec2& c, Vec2& center, double& radius) {
  const Vec2 u = a - b, v = c - b;
  const double d = 2.0 * (u.x() * v.y() - u.y() * v.x());
  if (!(std::abs(d) > 1e-12 * u.norm() * v.norm())) return false;
  const double u2 = u.squaredNorm(), v2 = v.squaredNorm();
  const Vec2 o(b.x() + (v.y() * u2 - u.y() * v2) / d, b.y() + (u.x() * v2 - v.x() * u2) / d);
  if (!o.allFinite()) return false;
  center = o;
  radius = (a - o).norm();
  return true;
}

}  // namespace

const char* toString(SingleStatus status) {
  switch (status) {
    case SingleStatus::Reached: return "reached";
    case SingleStatus::Stopped: return "stopped";
    case SingleStatus::Blocked: return "blocked";
    case SingleStatus::StepLimit: return "step limit";
    case SingleStatus::BadProblem: return "bad problem";
  }
  return "?";
}

const ParamTable<E2CoopSingleParams>& E2CoopSingle::parameters() {
  using P = E2CoopSingleParams;
  static const ParamTable<P> table =
      ParamTable<P>()
          .add("avoid_steps", &P::avoid_steps, 6.0, 0.5, 1000.0,
               "D_a in steps: the robot avoids while its clearance is below this")
          .add("safety_steps", &P::safety_steps, 1.5, 0.01, 100.0,
               "d_s in steps: the forbidden area is the clearance below this")
          .add("leader_advance_steps", &P::leader_advance_steps, 20.0, 0.0, 10000.0,
               "steps: the goal-side source is this far ahead of the robot (not past the goal)")
          .add("gradient_step", &P::gradient_step, 0.05, 1e-6, 10.0,
               "h in steps: central-difference step of the clearance's gradient")
          .add("fit_spacing", &P::fit_spacing, 2.0, 0.01, 100.0,
               "w in steps: spacing of the three boundary points an obstacle disc is fitted to")
          .add("max_radius_steps", &P::max_radius_steps, 50.0, 1.0, 1e6,
               "steps: largest obstacle disc (straight and concave boundaries get this one)")
          .add("probes", &P::probes, 8, 0, 64,
               "probe points on a ring of radius D_a / 2 round the robot (besides the robot)")
          .add("rays", &P::rays, 32, 4, 1024,
               "rays per probe that find obstacles when the problem gives no clearance")
          .add("course_deviation_deg", &P::course_deviation_deg, 180.0, 0.0, 180.0,
               "deg: E2Coop's course limit is raised to this (180: none; the plan's length limit "
               "ends orbits)")
          .add("nominal_turn_deg", &P::nominal_turn_deg, 45.0, 1.0, 180.0,
               "deg: largest heading change of a nominal step toward the goal")
          .add("max_length_factor", &P::max_length_factor, 5.0, 1.0, 1000.0,
               "the plan stops once longer than this times the start-goal distance (the guide "
               "route's length, when longer) plus 10 steps")
          .add("guide", &P::guide, 1, 0, 1,
               "1: a grid route to the goal leads the goal-side source and the steps, with an "
               "adaptive step in tight places; 0: the paper's straight pull toward the goal")
          .add("guide_cell_steps", &P::guide_cell_steps, 0.5, 0.05, 100.0,
               "the guide grid's cell in steps (at most 1000 x 1000 cells: larger on vast bounds)")
          .add("guide_lookahead_steps", &P::guide_lookahead_steps, 3.0, 0.5, 1000.0,
               "steps: nominal and tight-place steps aim this far ahead along the guide route")
          .add("min_step_steps", &P::min_step_steps, 0.0625, 0.001, 1.0,
               "steps: the shortest step in a tight place (the step is halved down to this)")
          .add("stall_steps", &P::stall_steps, 10, 1, 100000,
               "guide: after this many steps without progress along the route the robot follows "
               "the route until its clearance is D_a again");
  return table;
}

E2CoopSingle::E2CoopSingle()
    : e2coop_(E2Coop::parameters().defaults()), params_(parameters().defaults()) {}

void E2CoopSingle::configure(const E2CoopParams& e2coop, const Params& single) {
  e2coop_ = e2coop;
  params_ = single;
}

std::vector<Vec2> E2CoopSingle::guideRoute(const SingleProblem& problem) const {
  const Oracle oracle(problem, params_);
  const Vec2 size = problem.upper - problem.lower;
  if (!(size.x() > 0.0) || !(size.y() > 0.0) || !size.allFinite()) return {};
  const double cell = std::max(params_.guide_cell_steps * problem.step,
                               std::max(size.x(), size.y()) / 1000.0);
  const int nx = std::max(1, int(std::ceil(size.x() / cell)));
  const int ny = std::max(1, int(std::ceil(size.y() / cell)));
  auto index = [nx](int i, int j) { return std::size_t(j) * std::size_t(nx) + std::size_t(i); };
  auto centre = [&](int i, int j) {
    return Vec2(std::min(problem.lower.x() + (i + 0.5) * cell, problem.upper.x()),
                std::min(problem.lower.y() + (j + 0.5) * cell, problem.upper.y()));
  };
  auto cellOf = [&](const Vec2& q, int& i, int& j) {
    i = std::clamp(int(std::floor((q.x() - problem.lower.x()) / cell)), 0, nx - 1);
    j = std::clamp(int(std::floor((q.y() - problem.lower.y()) / cell)), 0, ny - 1);
  };
  int si, sj, gi, gj;
  cellOf(problem.start, si, sj);
  cellOf(problem.goal, gi, gj);
  const std::size_t count = std::size_t(nx) * std::size_t(ny);
  // A cell's free state and cost factor (1 in the open, up to 3 nearer than d_s to an obstacle).
  const double d_s = params_.safety_steps * problem.step;
  std::vector<float> factor(count, 0.0f);  // 0: not free
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec2 q = centre(i, j);
      double f = 0.0;
      if (oracle.free(q)) {
        f = 1.0;
        if (problem.clearance) {
          const double c = problem.clearance(q);
          if (c < d_s) f = 1.0 + 2.0 * (1.0 - std::max(c, 0.0) / d_s);
        }
      }
      factor[index(i, j)] = float(f);
    }
  factor[index(si, sj)] = std::max(factor[index(si, sj)], 1.0f);
  factor[index(gi, gj)] = std::max(factor[index(gi, gj)], 1.0f);

  std::vector<double> cost(count, kInf);
  std::vector<std::int64_t> parent(count, -1);
  using Entry = std::pair<double, std::size_t>;  // f = g + h, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const Vec2 goal_centre = centre(gi, gj);
  cost[index(si, sj)] = 0.0;
  open.push({(centre(si, sj) - goal_centre).norm(), index(si, sj)});
  const std::size_t target = index(gi, gj);
  bool found = false;
  while (!open.empty()) {
    const auto [f, at] = open.top();
    open.pop();
    if (at == target) {
      found = true;
      break;
    }
    const int i = int(at % std::size_t(nx)), j = int(at / std::size_t(nx));
    const Vec2 a = centre(i, j);
    if (f - (a - goal_centre).norm() > cost[at] + 1e-12 * cell) continue;  // a stale entry
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= nx || jj >= ny) continue;
        const std::size_t to = index(ii, jj);
        if (factor[to] == 0.0f) continue;
        const Vec2 b = centre(ii, jj);
        if (!oracle.free(0.5 * (a + b))) continue;
        const double g = cost[at] + (b - a).norm() * 0.5 * (double(factor[at]) + double(factor[to]));
        if (g < cost[to]) {
          cost[to] = g;
          parent[to] = std::int64_t(at);
          open.push({g + (b - goal_centre).norm(), to});
        }
      }
  }
  if (!found) return {};
  std::vector<Vec2> cells;
  for (std::int64_t at = std::int64_t(target); at >= 0; at = parent[std::size_t(at)])
    cells.push_back(centre(int(std::size_t(at) % std::size_t(nx)), int(std::size_t(at) / std::size_t(nx))));
  std::reverse(cells.begin(), cells.end());
  // The start and the goal themselves instead of their cells' centres.
  cells.front() = problem.start;
  if (cells.size() == 1) cells.push_back(problem.goal);
  else cells.back() = problem.goal;
  // Shortened: from each kept point, the farthest later point the straight line reaches free (at
  // a quarter cell spacing), where no cell on the way costs more than the open.
  auto lineFree = [&](const Vec2& a, const Vec2& b) {
    const int n = std::max(2, int(std::ceil(4.0 * (b - a).norm() / cell)));
    for (int k = 1; k < n; ++k) {
      const Vec2 q = a + (b - a) * (double(k) / n);
      if (!oracle.free(q)) return false;
      int i, j;
      cellOf(q, i, j);
      if (factor[index(i, j)] > 1.0f) return false;
    }
    return true;
  };
  std::vector<Vec2> route{cells.front()};
  std::size_t from = 0;
  while (from + 1 < cells.size()) {
    std::size_t next = from + 1;
    for (std::size_t k = cells.size() - 1; k > from + 1; --k)
      if (lineFree(cells[from], cells[k])) {
        next = k;
        break;
      }
    route.push_back(cells[next]);
    from = next;
  }
  return route;
}

namespace {

/// A route as a polyline with arc length, and the robot's progress along it.
class RouteFollower {
 public:
  explicit RouteFollower(std::vector<Vec2> route) : points_(std::move(route)) {
    along_.push_back(0.0);
    for (std::size_t k = 1; k < points_.size(); ++k)
      along_.push_back(along_.back() + (points_[k] - points_[k - 1]).norm());
  }
  bool empty() const { return points_.size() < 2; }
  double length() const { return along_.empty() ? 0.0 : along_.back(); }
  /// The progress moves to the point of the route nearest p, searched from `back` behind the
  /// current progress on, when that point is within `tolerance` of p and `visible` from it; else
  /// it stays (a robot away from the route, round an obstacle or across a wall from it, makes no
  /// progress along it).
  template <class Visible>
  void update(const Vec2& p, double back, double tolerance, const Visible& visible) {
    double best = kInf, best_s = progress_;
    const double from = std::max(0.0, progress_ - back);
    for (std::size_t k = 1; k < points_.size(); ++k) {
      if (along_[k] < from) continue;
      const Vec2 a = points_[k - 1], d = points_[k] - a;
      const double len = d.norm();
      double t = len > 0.0 ? std::clamp((p - a).dot(d) / (len * len), 0.0, 1.0) : 0.0;
      if (along_[k - 1] + t * len < from) t = len > 0.0 ? (from - along_[k - 1]) / len : 0.0;
      const double dist = (a + t * d - p).norm();
      if (dist < best) {
        best = dist;
        best_s = along_[k - 1] + t * len;
      }
    }
    if (best <= tolerance && visible(p, at(best_s))) progress_ = best_s;
  }
  /// The route's point at arc length s (clamped to the route).
  Vec2 at(double s) const {
    s = std::clamp(s, 0.0, length());
    for (std::size_t k = 1; k < points_.size(); ++k)
      if (along_[k] >= s) {
        const double len = along_[k] - along_[k - 1];
        const double t = len > 0.0 ? (s - along_[k - 1]) / len : 1.0;
        return points_[k - 1] + t * (points_[k] - points_[k - 1]);
      }
    return points_.back();
  }
  /// The route's point `ahead` past the progress (its end at most).
  Vec2 ahead(double ahead) const { return at(progress_ + ahead); }
  /// Where a robot at p aims, at most `ahead` along the route: the progress point itself when p is
  /// farther than `ahead` from it (back to the route first), else the farthest of the points
  /// `ahead`, `ahead` / 2, ... / 8 past the progress that is `visible` from p (the progress point
  /// when none is).
  template <class Visible>
  Vec2 aim(const Vec2& p, double ahead, const Visible& visible) const {
    const Vec2 here = at(progress_);
    if ((p - here).norm() > ahead) return here;
    for (double a = ahead; a >= ahead / 8.0; a *= 0.5) {
      const Vec2 q = at(progress_ + a);
      if (visible(p, q)) return q;
    }
    return here;
  }
  /// The way left: along the route from the progress, plus the way back to it.
  double toGo(const Vec2& p) const { return length() - progress_ + (p - at(progress_)).norm(); }

 private:
  std::vector<Vec2> points_;
  std::vector<double> along_;
  double progress_ = 0.0;
};

}  // namespace

EnvironmentField E2CoopSingle::field(const SingleProblem& problem, const Vec2& p, const Vec2& aim,
                                     std::vector<ClearanceDisc>* discs_out) const {
  const Oracle oracle(problem, params_);
  const double step = problem.step;
  const double scale = step / kSwarmStep;
  const double speed = step / kTimeStep;
  const double d_s = params_.safety_steps * step;
  const double d_a = params_.avoid_steps * step;
  const double r_max = params_.max_radius_steps * step;
  const double w = params_.fit_spacing * step;
  const double range = std::max(e2coop_.obstacle_range * scale, d_s);

  EnvironmentField field;
  // Goal-side, swarm-like source.
  const Vec2 to_goal = aim - p;
  const double dist = to_goal.norm();
  const Vec2 u = dist > 1e-12 * step ? Vec2(to_goal / dist) : Vec2(Vec2::Zero());
  const double advance = std::min(params_.leader_advance_steps * step, dist);
  const double plateau = std::max(e2coop_.leader_plateau * scale, 1e-9 * step);
  FieldSource leader;
  leader.center = p + u * advance;
  leader.velocity = e2coop_.moving_leader != 0 ? Vec2(u * speed) : Vec2(Vec2::Zero());
  leader.strength = speed;
  leader.inner = plateau;
  leader.outer = std::max(e2coop_.swarm_range_factor * advance, plateau);
  field.addSource(leader);

  // Obstacle discs from the probes.
  std::vector<ClearanceDisc> discs;
  std::vector<Vec2> probes{p};
  for (int k = 0; k < params_.probes; ++k)
    probes.push_back(p + 0.5 * d_a * unit(2.0 * M_PI * k / params_.probes));
  for (const Vec2& q : probes) {
    if (!oracle.free(q)) continue;
    Vec2 b = Vec2::Zero();
    if (!oracle.boundary(q, oracle.reach(), b)) continue;
    const Vec2 qb = q - b;
    const double c = qb.norm();
    if (c >= d_a + d_s || (b - p).norm() >= d_a + d_s) continue;  // too far to matter
    bool known = false;
    for (const auto& d : discs)
      known = known || std::abs((b - d.center).norm() - d.radius) < 0.25 * step;
    if (known) continue;
    ClearanceDisc disc;
    disc.boundary = b;
    Vec2 n = Vec2::Zero();
    if (c > 1e-9 * step) {
      n = qb / c;
    } else if (problem.clearance) {
      n = oracle.gradient(q).normalized();
    } else {
      continue;
    }
    const Vec2 t = perp(n);
    Vec2 bm = Vec2::Zero(), bp = Vec2::Zero();
    const bool sides = oracle.boundary(q - w * t, oracle.reach() + w, bm) &&
                       oracle.boundary(q + w * t, oracle.reach() + w, bp);
    Vec2 o = Vec2::Zero();
    double r = 0.0;
    if (sides && ((bm - b).norm() < 0.01 * w || (bp - b).norm() < 0.01 * w)) {
      o = b;  // a corner: every probe finds the same point
    } else if (sides && circumcircle(bm, b, bp, o, r) && (o - b).dot(n) < 0.0 && r <= r_max) {
      // convex boundary: the osculating disc
    } else {
      o = b - n * r_max;  // straight or concave boundary: the largest disc, tangent at b
      r = r_max;
    }
    disc.center = o;
    disc.radius = r;
    discs.push_back(disc);
    FieldSource s;
    s.center = o;
    s.inner = r + d_s;
    s.outer = r + range;
    // The gradient at the edge of the forbidden area is that of E2Coop's point obstacle with
    // D_s = d_s, whatever R: obstacles of every size shape the contours alike near their edges.
    const double ratio = s.inner / d_s;
    s.strength = speed * ratio * ratio * ratio;
    s.forbidden = true;
    field.addSource(s);
    // The disc's own depth is measured in fractions of R + d_s; markers of no strength at the
    // boundary points measure it in fractions of d_s, as for a point obstacle.
    for (const Vec2& m : {bm, b, bp}) {
      if (!sides && m != b) continue;
      FieldSource marker;
      marker.center = m;
      marker.strength = 0.0;
      marker.inner = d_s;
      marker.outer = d_s;
      marker.forbidden = true;
      field.addSource(marker);
    }
  }
  if (discs_out) *discs_out = discs;
  return field;
}

SingleResult E2CoopSingle::plan(const SingleProblem& problem, std::uint64_t seed,
                                const std::function<bool()>& stop) const {
  SingleResult result;
  const double step = problem.step;
  auto bad = [&](const std::string& why) {
    result.status = SingleStatus::BadProblem;
    result.message = why;
    return result;
  };
  if (!(step > 0.0) || !std::isfinite(step)) return bad("the step length must be positive");
  if (!(problem.goal_tolerance >= 0.0)) return bad("the goal tolerance must be >= 0");
  if (!problem.clearance && !problem.valid) return bad("neither clearance nor validity given");
  if (!problem.start.allFinite() || !problem.goal.allFinite()) return bad("non-finite start or goal");
  const Oracle oracle(problem, params_);
  if (!oracle.valid(problem.start)) return bad("the start is invalid or outside the bounds");

  const double scale = step / kSwarmStep;
  const double speed = step / kTimeStep;
  const double d_a = params_.avoid_steps * step;
  const double jump = e2coop_.max_heading_jump_deg * M_PI / 180.0;
  const double nominal_turn = params_.nominal_turn_deg * M_PI / 180.0;
  E2CoopParams scaled = e2coop_;
  scaled.edge_width *= scale;
  scaled.max_curvature /= scale;
  scaled.obstacle_range *= scale;
  scaled.leader_plateau *= scale;
  scaled.max_course_deviation_deg =
      std::max(scaled.max_course_deviation_deg, params_.course_deviation_deg);
  E2Coop core;
  core.configure(scaled);
  PlanningContext context;
  context.time_step = kTimeStep;
  context.cruise_speed = speed;
  context.destination = problem.goal;
  context.d_obs = params_.safety_steps * step;
  context.avoid_distance = d_a;
  core.reset(context, seed);
  Rng rng(Rng::derive(seed, 0));

  // A step is valid when its end is in the bounds and its chord is free at L / 8 spacing.
  auto stepValid = [&](const Vec2& a, const Vec2& b) {
    if (!b.allFinite() || !oracle.inBounds(b)) return false;
    if (problem.motion) return problem.motion(a, b);
    const int n = std::max(2, int(std::ceil(8.0 * (b - a).norm() / step)));
    for (int k = 1; k <= n; ++k)
      if (!oracle.free(a + (b - a) * (double(k) / n))) return false;
    return true;
  };

  // The straight line from a to b is free at L / 8 spacing (the bounds aside).
  auto chordFree = [&](const Vec2& a, const Vec2& b) {
    const int n = std::max(2, int(std::ceil(8.0 * (b - a).norm() / step)));
    for (int k = 1; k <= n; ++k)
      if (!oracle.free(a + (b - a) * (double(k) / n))) return false;
    return true;
  };

  Vec2 p = problem.start;
  double heading = problem.start_heading;
  Arc previous{p, heading, 0.0, 0.0};
  result.points.push_back(p);
  result.headings.push_back(heading);
  RouteFollower route(params_.guide != 0 ? guideRoute(problem) : std::vector<Vec2>{});
  result.guided = !route.empty();
  const double max_length =
      params_.max_length_factor * std::max((problem.goal - problem.start).norm(), route.length()) +
      10.0 * step;
  const double d_s = params_.safety_steps * step;
  const double lookahead = params_.guide_lookahead_steps * step;
  const double advance = params_.leader_advance_steps * step;
  const double min_step = params_.min_step_steps * step;
  double previous_clearance = kInf;
  // Stall detection (guide only): the best progress along the route, the steps since it last grew
  // by half a step, and whether the robot follows the route until it is clear of obstacles.
  double best_to_go = kInf, best_dist = kInf;
  int stalled_for = 0;
  bool following = false;
  for (;;) {
    const Vec2 to_goal = problem.goal - p;
    const double dist = to_goal.norm();
    if (!route.empty()) {
      route.update(p, 2.0 * step, d_a, chordFree);
      // Progress is toward the goal or along the route (the field may take the other side of an
      // obstacle than the route does).
      const double to_go = route.toGo(p);
      const bool closer = dist < best_dist - 0.5 * step, along = to_go < best_to_go - 0.5 * step;
      best_dist = std::min(best_dist, dist);
      best_to_go = std::min(best_to_go, to_go);
      if (closer || along) {
        stalled_for = 0;
      } else if (++stalled_for >= params_.stall_steps) {
        following = true;
      }
    }
    // Where the steps aim: the goal, or with the guide a point of the route ahead.
    // Where a tight or following step aims: a point of the route ahead.
    const Vec2 carrot = route.empty() ? problem.goal : route.aim(p, lookahead, chordFree);
    const Vec2 to_carrot = carrot - p;
    if (dist <= problem.goal_tolerance) {
      result.status = SingleStatus::Reached;
      break;
    }
    if (stop && stop()) {
      result.status = SingleStatus::Stopped;
      result.message = "stopped before the goal";
      break;
    }
    if (result.length > max_length) {
      result.status = SingleStatus::StepLimit;
      result.message = "the path got longer than max_length_factor allows";
      break;
    }
    const double clearance = oracle.clearance(p);
    if (following && clearance >= d_a) {  // clear again: E2Coop's own arcs
      following = false;
      stalled_for = 0;
      best_to_go = route.toGo(p);
      best_dist = dist;
    }
    // The paper's pull toward the goal; the route's while following it.
    const Vec2 pull = following ? to_carrot : to_goal;
    const double course = pull.squaredNorm() > 0.0 ? std::atan2(pull.y(), pull.x())
                                                   : std::atan2(to_goal.y(), to_goal.x());
    const double route_course = to_carrot.squaredNorm() > 0.0
                                    ? std::atan2(to_carrot.y(), to_carrot.x())
                                    : course;
    // A tight place (guide only: the field's forbidden area is here, or the robot stalled and is
    // not yet clear of obstacles): step along the route, the step halved until it is valid.
    auto tightStep = [&](Arc& out) {
      if (route.empty() || !(clearance < d_s || following)) return false;
      const double reach = to_carrot.norm();
      if (!(reach > 0.0)) return false;
      for (double len = std::min(step, reach); len >= min_step * (1.0 - 1e-12); len *= 0.5) {
        const Arc cand{p, route_course, 0.0, len};
        if (stepValid(p, arcEnd(cand))) {
          out = cand;
          return true;
        }
      }
      return false;
    };
    Arc arc;
    Mode mode = Mode::Nominal;
    const bool last = dist <= step && stepValid(p, problem.goal);
    if (last) {
      arc = {p, course, 0.0, dist};  // onto the goal
    } else {
      const double omega =
          heading + std::clamp(wrapAngle(course - heading), -nominal_turn, nominal_turn);
      const Arc nominal{p, wrapAngle(omega), 0.0, step};
      bool avoid = !stepValid(p, arcEnd(nominal));
      if (!avoid && clearance < d_a) {
        Vec2 b = Vec2::Zero();
        const bool behind = !oracle.boundary(p, oracle.reach(), b) || (b - p).dot(pull) <= 0.0;
        avoid = !(behind && clearance > previous_clearance);
      }
      if (!avoid) {
        arc = nominal;
      } else if (tightStep(arc)) {
        mode = Mode::Avoiding;
        ++result.avoiding_steps;
        ++result.tight_steps;
      } else {
        mode = Mode::Avoiding;
        ++result.avoiding_steps;
        const EnvironmentField f =
            following ? field(problem, p, route.ahead(advance)) : field(problem, p);
        // The robot's level, or inside a forbidden area the level just outside its edge.
        double level = f.value(p);
        for (const auto& s : f.sources()) {
          if (!s.forbidden || s.strength == 0.0) continue;  // markers have no level
          const Vec2 rel = p - s.center;
          const double d = rel.norm();
          if (d >= s.inner) continue;
          const Vec2 out = d > 1e-12 * step ? Vec2(rel / d) : unit(heading + M_PI);
          level = std::min(level, f.value(s.center + out * s.inner * 1.001));
        }
        UavState member;
        member.position = p;
        member.heading = heading;
        member.speed = speed;
        arc = core.planMember(f, member, previous, level, rng);
        if (!stepValid(p, arcEnd(arc))) {
          // The fan: the valid candidate whose end is clearest, then nearest the planned heading.
          ++result.replaced_arcs;
          bool found = false;
          double best_clearance = -kInf, best_turn = kInf;
          Arc best;
          for (int i = -4; i <= 4; ++i) {
            for (int j = -1; j <= 1; ++j) {
              const Arc cand{p, wrapAngle(heading + jump * i / 4.0), j * scaled.max_curvature,
                             step};
              const Vec2 end = arcEnd(cand);
              if (!stepValid(p, end)) continue;
              const double c = oracle.clearance(end);
              const double turn = std::abs(wrapAngle(cand.heading - arc.heading));
              if (c > best_clearance || (c == best_clearance && turn < best_turn)) {
                best_clearance = c;
                best_turn = turn;
                best = cand;
                found = true;
              }
            }
          }
          // None within the jump: turn on the spot (straight steps all round, a point robot).
          for (int i = 0; i < 24 && !found; ++i) {
            const Arc cand{p, wrapAngle(heading + M_PI * i / 12.0), 0.0, step};
            if (stepValid(p, arcEnd(cand))) {
              const double c = oracle.clearance(arcEnd(cand));
              if (c > best_clearance) {
                best_clearance = c;
                best = cand;
              }
            }
          }
          found = found || best_clearance > -kInf;
          if (!found) {
            result.status = SingleStatus::Blocked;
            result.message = "no valid step from the last point";
            break;
          }
          arc = best;
        }
      }
    }
    result.arcs.push_back(arc);
    result.modes.push_back(mode);
    result.length += arc.length;
    p = last ? problem.goal : arcEnd(arc);  // the last step lands on the goal exactly
    heading = arcEndHeading(arc);
    previous = arc;
    previous_clearance = clearance;
    result.points.push_back(p);
    if (problem.on_step) problem.on_step(p);
    result.headings.push_back(heading);
  }
  return result;
}

}  // namespace e2coop
