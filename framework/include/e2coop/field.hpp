#pragma once
// The environment field (paper eqs. 1, 9, 28, obstacle field, 7; E2COOP-SPEC section 2), in closed
// form: value and analytic gradient, no grid. Planners evaluate it thousands of times per step.

#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

/// One radially symmetric source: Phi(q) = strength / max(|q - c|, inner)^2 within |q - c| <= outer,
/// 0 beyond. A source moves at constant velocity, so the field can be evaluated at a time t after
/// the snapshot (c(t) = c + v t): a contour of the moving field is then followed by a member that
/// matches its sources' motion, and straight flight with the swarm keeps the swarm field's level. The swarm field (inner = plateau radius, the paper's formula is singular at the
/// virtual leader) and every obstacle field (inner = D_s, the forbidden area) have this form.
struct FieldSource {
  Vec2 center{0, 0};      ///< m, position at t = 0 (the snapshot)
  Vec2 velocity{0, 0};    ///< m/s: the source moves with its obstacle or with the virtual leader
  double strength = 0.0;  ///< m/s (a speed, as in the paper)
  double inner = 1.0;     ///< m, > 0: the field is flat inside this radius
  double outer = 50.0;    ///< m, >= inner: influence range
  /// The flat inner disc is a forbidden area (obstacles: radius D_s); the swarm's is not.
  bool forbidden = false;
  /// Subtract strength / outer^2 inside `outer`, so the field falls to 0 at `outer` instead of
  /// stepping there. A step is an edge of every binarised field whose level lies within it: a member
  /// crossing `outer` would follow that circle as if it were a contour of the obstacle.
  bool continuous = false;
};

/// How the field is built from a swarm snapshot.
struct FieldParams {
  /// D_obs, m (> 0): the distance to keep from an obstacle's body surface. An obstacle's
  /// forbidden radius (its source's inner radius, centre to centre) is forbiddenRadius(its radius).
  double d_obs = 16.0;
  double uav_radius = 0.0;          ///< m: the members' body radius, part of the forbidden radius
  double obstacle_range = 50.0;     ///< R_o, m: influence range of an obstacle's field
  double leader_plateau = 1.0;      ///< m: the swarm field is clamped below this distance to p*...
  /// ...or below this fraction of max_i |pbar p_i|, whichever is larger. The paper's formula is
  /// singular at p*, and with S_adv = max_i |pbar p_i| the front member flies right there: a small
  /// plateau's steep rim would lock it to the leader's straight path (any sideways step looks far
  /// off its contour), so it could not avoid an obstacle on that path.
  double leader_plateau_ratio = 0.5;
  double swarm_range_factor = 1.5;  ///< R_s = factor * max_i |p_i p*| (>= 1, the paper's bound)
  double min_leader_advance = 5.0;  ///< m: S_adv is at least this (a lone UAV is not its own leader)
  /// S_adv = factor * max_i |pbar p_i|. The paper suggests 1, which puts the leader, and its
  /// singular peak, on a member that happens to fly at the front; 2 keeps it ahead of everyone.
  double leader_advance_factor = 2.0;
  bool moving_leader = true;        ///< the swarm source moves with the swarm (v_s toward d)
  bool moving_obstacles = false;    ///< obstacle sources move with their obstacles' velocity
  bool continuous = false;          ///< every source falls continuously to 0 at its range

  /// D_s of an obstacle of body radius `obstacle_radius`: d_obs + obstacle_radius + uav_radius,
  /// so that a member's body on the forbidden edge is d_obs from the obstacle's body.
  double forbiddenRadius(double obstacle_radius) const {
    return d_obs + obstacle_radius + uav_radius;
  }
};

class EnvironmentField {
 public:
  EnvironmentField() = default;

  /// Builds Phi = Phi_s + sum_j Phi_j from the members (virtual leader p* = pbar + u_pd * S_adv,
  /// S_adv = max_i |pbar p_i|, v_s = mean speed) and the obstacles (strength max(|v_j|, v_s),
  /// forbidden radius params.forbiddenRadius(r_j)).
  static EnvironmentField fromSwarm(const std::vector<UavState>& members, const Vec2& destination,
                                    const std::vector<ObstacleState>& obstacles,
                                    const FieldParams& params);

  void addSource(const FieldSource& source);

  /// Phi and grad Phi at q, at time t (s) after the snapshot (t = 0: the snapshot itself).
  double value(const Vec2& q, double t = 0.0) const;
  Vec2 gradient(const Vec2& q, double t = 0.0) const;
  /// Value and gradient in one pass (the planners' hot path). When `forbidden_depth` is given it
  /// is set to how deep q lies in a forbidden area at time t, as a fraction of its radius: 0
  /// outside every forbidden area, up to 1 at an obstacle's centre (the deepest one counts).
  double valueAndGradient(const Vec2& q, Vec2& gradient, double t = 0.0,
                          double* forbidden_depth = nullptr) const;
  /// valueAndGradient's value and forbidden depth without the gradient (the same value to the bit).
  double valueAndDepth(const Vec2& q, double t, double* forbidden_depth) const;
  /// valueAndDepth at n points at once: values[i] and depths[i] at (xs[i], ys[i]) and time ts[i],
  /// each the same to the bit as valueAndDepth gives it. Laid out for SIMD over the points (the
  /// sources' loop outside, the points' inside, branch-free) and run on the vector path in use
  /// (vector_path.hpp).
  void valuesAndDepths(int n, const double* xs, const double* ys, const double* ts, double* values,
                       double* depths) const;

  const std::vector<FieldSource>& sources() const { return sources_; }
  /// Virtual leader p* (meaningful after fromSwarm).
  const Vec2& leader() const { return leader_; }
  /// Number of sources that belong to obstacles (they follow the swarm source).
  std::size_t obstacleCount() const { return sources_.empty() ? 0 : sources_.size() - 1; }

 private:
  std::vector<FieldSource> sources_;
  /// Per source, what every sample uses, made once when the source is added (the same values as
  /// made at each sample), as plain numbers so that the vector kernels see no Eigen types.
  struct Lane {
    double cx = 0.0, cy = 0.0, vx = 0.0, vy = 0.0;  ///< centre (m) and velocity (m/s)
    double outer2 = 0.0, inner2 = 0.0;              ///< m^2
    double offset = 0.0;   ///< strength / outer^2 for a continuous source (taken off), else 0
    double plateau = 0.0;  ///< strength / inner^2, the value within the inner radius
    double strength = 0.0, inner = 0.0;
    bool forbidden = false;
  };
  std::vector<Lane> lanes_;
  void add(const FieldSource& source);
  Vec2 leader_{0, 0};
};

}  // namespace e2coop
