#pragma once
// Trajectory adjustment (paper eqs. 20, 20-1; E2COOP-SPEC section 5): members closer than D_v2v
// are sent to different contours by shifting the level at which each binarises the field.
//
//   delta Phi_i = sum over j with |p_i p_j| < D_v2v of delta Phi_ij,
//   |delta Phi_ij| = |(D_v2v - |p_i p_j|) / Phi(p_i)|                       (literal, eq. 20)
//   |delta Phi_ij| = gain * (D_v2v - |p_i p_j|) * |grad Phi(p_i)| * Phibar_ij / Phi(p_i)  (scaled)
//
// The literal formula divides a distance by a field value, so its level shift has no fixed relation
// to the distance it should open up; the scaled form (the default) keeps its structure (sign rules,
// 1/Phi(p_i) weighting, sum over pairs) and turns the missing distance into the level shift that
// moves the member's contour by about that distance (times |grad Phi(p_i)|), with the 1/Phi(p_i)
// weighting made dimensionless by the pair's mean level Phibar_ij = (Phi(p_i) + Phi(p_j)) / 2.
//
// Sign (negative = lower level = the edge expands = move away from the obstacle):
//  - negative for the member farther from the obstacle, positive for the nearer one;
//  - at equal distance (within 1e-6 m) the faster member moves away;
//  - at equal distance and speed (within 1e-9 m/s) the member with the larger id moves away.

#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

struct AdjustmentInput {
  int id = 0;
  Vec2 position{0, 0};
  double speed = 0.0;
  double obstacle_distance = 0.0;  ///< to the nearest obstacle the swarm avoids
  double level = 0.0;              ///< Phi(p_i), > 0
  double gradient_norm = 0.0;      ///< |grad Phi(p_i)|
};

/// True when member a (rather than b) is the one that moves away from the obstacle.
bool movesAway(const AdjustmentInput& a, const AdjustmentInput& b);

/// How close two members' expected paths come (m, centre to centre). Each path is its start and
/// then its positions at the ends of the next steps (`a` and `b` of the same length, else
/// std::invalid_argument). `continuous`: over each step as a whole, the closest approach of two
/// points moving linearly between step ends, as collisions are measured; over the first step, where both start from where they are
/// now, only an approach counts (a pair moving apart from the start is judged at the step's end,
/// since no plan changes how close they are now). Otherwise: at the step ends only.
double pathsClosest(const Vec2& a_start, const std::vector<Vec2>& a, const Vec2& b_start,
                    const std::vector<Vec2>& b, bool continuous);

/// delta Phi_i for every member (0 for a member in no close pair).
std::vector<double> levelAdjustments(const std::vector<AdjustmentInput>& members, double d_v2v,
                                     bool scaled, double gain);

}  // namespace e2coop
