#pragma once
// The safeguard shield of E2Coop (docs/e2coop.md, "Safeguard shield"): an avoiding member may fly
// an arc only if, after it, some escape manoeuvre still keeps every threat its safeguard distance
// away. The escape manoeuvres are those of the feasibility criterion (framework feasibility.hpp):
// turn at a constant rate w (rates in [-max_turn_rate, +max_turn_rate]) for a time tau (a whole
// number of planning steps, up to a half circle), then fly straight, at constant speed, while the
// threats keep their velocities. Two differences make the test at least as strict as the criterion:
// tau runs in single steps (the criterion: two), and the straight flight after the turn is followed
// to its closest approach however late that is (the criterion stops at a finite horizon). So if the
// criterion found an encounter feasible when it began, flying straight for the first step keeps an
// escape (the criterion's own family), and every step that keeps one keeps one for the next
// (continuing the turn, or flying straight, is again in the family): a member that only ever flies
// arcs that keep an escape never breaks the safeguard in such an encounter, other members aside.
// An escape must also keep off the buildings over Family::wall_horizon (a shorter horizon than the
// threats': past it the member can turn away from a building it heads for). The buildings' nearest
// surfaces near the member are half-planes that clear a point at once when it is on their outer
// side (a convex building lies beyond its tangent plane); a point they do not clear is judged by
// the buildings' true distance (Scene::buildings). That distance does not depend on where the
// member was when it was asked, so the induction above holds with buildings as well, but for the
// horizon's end moving on by a step each step; with half-planes alone (no Scene::buildings) it
// holds less often, since a half-plane changes as the member moves.
//
// Free of framework types beyond the plain geometry (Vec2, Arc): tested directly
// (tests/test_e2coop_safeguard.cpp).

#include <functional>
#include <limits>
#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {
namespace safeguard {

/// A threat: a disc moving at constant velocity that must stay `keep` (centre to centre, m) away.
struct Threat {
  Vec2 position{0, 0};
  Vec2 velocity{0, 0};
  double keep = 0.0;
  /// m: the part of `keep` owed to the uncertainty of the threat's perceived position; the
  /// planner may give it up together with its own margin (E2Coop's shield_sigma_margin).
  double uncertainty = 0.0;
};

/// A building's nearest surface as a half-plane: a point on it and the outward normal; the member's
/// centre must stay `keep` (m) on the outer side ((p - point) . normal >= keep).
struct Wall {
  Vec2 point{0, 0};
  Vec2 normal{1, 0};
  double keep = 0.0;
};

/// What an escape must keep clear of: threats for ever, buildings over Family::wall_horizon.
struct Scene {
  std::vector<Threat> threats;
  /// The nearby buildings' surfaces: a point on the outer side of all of them (by their keep) is
  /// clear of the buildings.
  std::vector<Wall> walls;
  /// The distance (m) from a point to the nearest building's surface (empty: the walls alone
  /// decide); consulted where the walls do not clear a point, which must then keep building_keep.
  std::function<double(const Vec2&)> buildings;
  double building_keep = 0.0;
  bool empty() const { return threats.empty(); }
  /// The same threats without the buildings.
  Scene threatsOnly() const {
    Scene s;
    s.threats = threats;
    return s;
  }
};

/// A member's motion state: where it is, its heading (rad) and speed (m/s).
struct State {
  Vec2 position{0, 0};
  double heading = 0.0;
  double speed = 0.0;
};

struct Family {
  double max_turn_rate = 0.5;  ///< rad/s, the largest escape turn rate
  double time_step = 0.2;      ///< s, tau's resolution
  int rates = 13;              ///< odd: turn rates evenly spread over [-max, +max], 0 included
  /// 1/m: the tightest curve; at speed v the largest rate is min(max_turn_rate, max_curvature v)
  double max_curvature = std::numeric_limits<double>::infinity();
  double wall_horizon = 6.0;  ///< s: how long an escape must keep off the buildings
};

/// The family's largest turn rate at `speed` (rad/s).
double maxRate(const Family& family, double speed);

/// The least margin (distance minus keep, m) that escape manoeuvre (rate, tau) keeps from `state`:
/// over every threat and all t >= 0, the threats moved on by the same time, and over the buildings
/// for t <= wall_horizon (a point the walls clear counts with their margin, a lower bound of its
/// true one: the buildings' part is exact in sign only). Infinite with no threats.
double escapeMargin(const State& state, const Scene& scene, double rate, double tau,
                    const Family& family);

/// The largest least margin over the family's manoeuvres from `state`. With a finite `enough` it
/// stops at the first manoeuvre keeping a margin of at least `enough` and returns that margin, or
/// some value below `enough` when none does: bestEscape(...) >= 0 with enough = 0 says whether an
/// escape exists. Infinite with no threats. Once a manoeuvre keeps at least `cap`, that margin
/// (for a caller that takes the least of the result and `cap`).
double bestEscape(const State& state, const Scene& scene, const Family& family, double enough,
                  double cap = std::numeric_limits<double>::infinity());

/// The state after flying `arc` (its end point and end heading, at speed arc.length / dt), the
/// scene moved on by dt, and the least margin kept from threats and walls while flying it.
struct AfterArc {
  State state;
  Scene scene;
  double margin = 0.0;  ///< least (distance - keep) during the arc
};
AfterArc flyArc(const Arc& arc, const Scene& scene, double dt);

/// Whether flying `arc` keeps every threat and wall `keep` away while flying it and leaves an
/// escape (the walls' horizon counted from the arc's end).
bool keepsEscape(const Arc& arc, const Scene& scene, const Family& family);

}  // namespace safeguard
}  // namespace e2coop
