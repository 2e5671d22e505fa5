#pragma once
// The E2Coop fitness of one candidate arc (paper eqs. 11, 17, 88, 35; E2COOP-SPEC section 3):
//
//   f(C) = lambda1 * f_e(C) + (1 - lambda1) * f_s(C),   C = previous arc joined to the candidate.
//
// Energy term, exact for arcs parametrised by arc length: the total absolute turning of C that the
// candidate decides, |heading jump at the junction| + |kappa| * L, divided by the largest turning
// one step allows (max heading jump + max curvature * L), so f_e is in [0, 1].
//
// Safety term: f_s = -integral over C of |grad Phi_b|, Phi_b the field binarised at the member's
// level z. The gradient of the step is an impulse on the level set; it is made computable as the
// Gaussian-smoothed edge response |grad Phi_b|(q) ~ exp(-s(q)^2 / (2 sigma^2)) (the spec's form
// divided by its peak 2 / (sigma sqrt(2 pi)), so that it is 1 on the contour), where
// s(q) = (Phi(q, t) - z) / |grad Phi(q, t)| is the first-order signed distance from q to the level
// set. The integral over the candidate is the mean over K samples, so f_s is in [-1, 0]; the
// previous arc's part is the same for every candidate and is left out. Samples are taken at the time
// the member reaches them (t = s / v), in the field whose sources move with their obstacles and with
// the virtual leader: the arc that runs along the member's own contour scores best.

#include <vector>

#include "e2coop/field.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

struct FitnessOptions {
  double lambda1 = 0.5;      ///< weight of the energy term; lambda2 = 1 - lambda1
  double edge_width = 1.0;   ///< sigma, m: width of the smoothed edge
  int samples = 12;          ///< K, samples per arc
  double turn_scale = 1.0;   ///< rad: the turning that makes f_e = 1 (largest turn per step)
};

class ArcFitness {
 public:
  /// `level` is z = Phi(p0) + delta Phi; `previous_heading` is the end heading of the previous arc;
  /// `length` is the arc length L and `duration` the step's dt.
  ArcFitness(const EnvironmentField& field, const Vec2& start, double previous_heading,
             double level, double length, double duration, const FitnessOptions& options);

  double energyTerm(double omega, double kappa) const;
  double safetyTerm(double omega, double kappa) const;
  double operator()(double omega, double kappa) const;

  /// The smoothed edge response at q and time t, in [0, 1].
  double edgeResponse(const Vec2& q, double t) const;

 private:
  const EnvironmentField& field_;
  Vec2 start_;
  double previous_heading_, level_, length_, duration_;
  FitnessOptions options_;
  double inv_two_sigma2_;
};

}  // namespace e2coop
