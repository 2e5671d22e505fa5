#pragma once
// An energy-aware OMPL optimisation objective for planar (SE2 or Dubins) motion, in the units of
// the framework's turning-energy metric (E2COOP-SPEC section 6, framework/src/energy.cpp), so that
// OMPL's optimising planners compete on energy and not only on length.
//
// Cost of the motion between two states s1 -> s2, flown at the cruise speed v:
//
//   c(s1, s2) = E_turn(s1, s2) + w * len(s1, s2)
//
//  - Dubins space (turning radius rho, curvature k = 1/rho): the motion is the shortest Dubins
//    curve, three segments of lengths l_1..l_3. Each curved segment turns by l/rho and costs the
//    turning energy EnergyModel::step(v, k, l, 0).turning = e_v(k) |k| l / v, with
//    e_v(k) = m v^2 (v sin(alpha) + v_i(k)) sin(beta(k)); straight segments cost no turning.
//    len = the Dubins curve's length.
//  - SE2 space (straight-line interpolation): the vehicle flies the chord; the heading changes from
//    theta1 to the chord's direction phi at the start and from phi to theta2 at the end are heading
//    jumps, charged as the metric charges a jump (sin(beta) = 1):
//    E_turn = EnergyModel::step(v, 0, 0, |phi - theta1| + |theta2 - phi|).turning. len = chord.
//    Summed over a path this is the polyline's turning energy when the waypoint headings lie
//    between the adjacent chords, and more otherwise (a heading is never turned for free).
//  - w: `length_weight` in J/m. Negative means "automatic": the electrical energy per metre of
//    straight flight at v, EnergyModel::power(v, 0) / v, which makes c the turning energy plus the
//    straight-flight energy of the path (a physically meaningful exchange rate between metres and
//    radians). Zero makes it pure turning energy (then no heuristic guides the search).
//
// stateCost is the identity (no cost for being somewhere); costs add up along a path.
// Heuristics (admissible, the length term only): motionCostHeuristic = w * |xy2 - xy1| (no planar
// path is shorter than the straight line; turning costs >= 0); costToGo = w * (xy distance to the
// goal region) for a PlanarGoal or a GoalState (whose region lies within `threshold` of it in xy,
// since both spaces' distances bound the xy distance from above), 0 for any other goal.

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/util/RandomNumbers.h>

#include "e2coop/energy.hpp"

#include <ompl/base/spaces/DubinsStateSpace.h>

namespace e2coop {

/// OMPL 1.5.2's DubinsStateSpace with a guard against its own assertions. Debian builds OMPL with
/// assertions on, and DubinsStateSpace::dubins() asserts (aborting the process) when an angle it
/// reduces with mod2pi() lies within 5e-7 rad below a multiple of 2 pi: mod2pi() snaps it to 0,
/// and the check that follows scales that error by the segment length (states such as
/// (55.36, 56.20, -2.4691) -> (-28.84, -2.30, -1.2357) at radius 10 fail). Planners that compare
/// many pairs (FMT, BFMT) hit it within a flight; the others, rarely. This space recomputes the
/// reduction first and, when an angle falls in that band, nudges the start heading by 1e-4 rad
/// (by 2e-6 to 1.6e-5 rad, for this curve only). distance(), both interpolate() overloads (so DubinsMotionValidator too)
/// and dubinsPath() go through the guard.
class SafeDubinsStateSpace : public ompl::base::DubinsStateSpace {
 public:
  explicit SafeDubinsStateSpace(double turning_radius) : DubinsStateSpace(turning_radius) {}
  double turningRadius() const { return rho_; }

  /// The shortest Dubins path from `s1` to `s2` (from `s1` nudged when needed, see above); the
  /// second form writes the start the curve begins at to `start`.
  DubinsPath dubinsPath(const ompl::base::State* s1, const ompl::base::State* s2) const;
  DubinsPath dubinsPath(const ompl::base::State* s1, const ompl::base::State* s2,
                        ompl::base::State* start) const;

  double distance(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   bool& first_time, DubinsPath& path, ompl::base::State* state) const override;

 private:
  /// Whether OMPL's dubins(from, to) could assert.
  bool risky(const ompl::base::State* from, const ompl::base::State* to) const;
};

/// A goal region of SE2/Dubins states: positions within `tolerance` of `centre` (any heading).
/// Goals are sampled uniformly in the disc, with headings within `heading_spread` of
/// `preferred_heading` (so planners that grow a tree from the goal get sensible goal poses).
/// The sampler has its own seeded RNG. At most `max_samples` goals are sampled per problem: some
/// planners (BITstar, ABITstar, BFMT) add every goal state a goal offers during setup, so an
/// unbounded count would never end.
class PlanarGoal : public ompl::base::GoalSampleableRegion {
 public:
  PlanarGoal(const ompl::base::SpaceInformationPtr& si, double cx, double cy, double tolerance,
             double preferred_heading, double heading_spread, std::uint_fast32_t seed,
             unsigned int max_samples = 16);

  /// Euclidean distance of the state's position to `centre` (isSatisfied: <= tolerance).
  double distanceGoal(const ompl::base::State* state) const override;
  void sampleGoal(ompl::base::State* state) const override;
  unsigned int maxSampleCount() const override { return max_samples_; }

  double centreX() const { return cx_; }
  double centreY() const { return cy_; }

 private:
  double cx_, cy_, preferred_heading_, heading_spread_;
  unsigned int max_samples_;
  mutable ompl::RNG rng_;
};

class EnergyObjective : public ompl::base::OptimizationObjective {
 public:
  /// `si` must hold an SE2StateSpace or a DubinsStateSpace (preferably SafeDubinsStateSpace, whose
  /// guard the objective then uses too). The Dubins turning radius is not exposed by OMPL; it is
  /// recovered exactly from the space's distances (they scale with it).
  /// `speed` > 0 (m/s) is the cruise speed the energy is evaluated at; `length_weight` in J/m,
  /// negative for the automatic value. Throws std::invalid_argument for another space or invalid
  /// numbers.
  EnergyObjective(const ompl::base::SpaceInformationPtr& si, const VehicleParams& vehicle,
                  double speed, double length_weight);

  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  ompl::base::Cost motionCost(const ompl::base::State* s1,
                              const ompl::base::State* s2) const override;
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1,
                                       const ompl::base::State* s2) const override;

  /// The two parts of motionCost: the turning energy (J) and the length (m).
  struct Breakdown {
    double turning_energy = 0.0;
    double length = 0.0;
  };
  Breakdown breakdown(const ompl::base::State* s1, const ompl::base::State* s2) const;

  /// J/m, the resolved length weight (the automatic value when constructed with a negative one).
  double lengthWeight() const { return weight_; }
  double speed() const { return speed_; }
  bool dubins() const { return dubins_ != nullptr; }
  /// m, the Dubins space's turning radius (0 for SE2).
  double turningRadius() const { return rho_; }
  /// J per radian of heading turned on an arc of the Dubins curvature (0 for SE2).
  double arcEnergyPerRadian() const { return arc_per_rad_; }
  /// J per radian of heading jump (sin(beta) = 1).
  double jumpEnergyPerRadian() const { return jump_per_rad_; }

 private:
  const ompl::base::DubinsStateSpace* dubins_ = nullptr;
  const SafeDubinsStateSpace* safe_ = nullptr;
  double speed_, weight_, rho_ = 0.0, arc_per_rad_ = 0.0, jump_per_rad_ = 0.0;
};

}  // namespace e2coop
