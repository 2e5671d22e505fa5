#include "e2coop/planners/energy_objective.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace e2coop {
namespace ob = ompl::base;

namespace {

double wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a;
}

double planarDistance(const ob::State* a, const ob::State* b) {
  const auto* sa = a->as<ob::SE2StateSpace::StateType>();
  const auto* sb = b->as<ob::SE2StateSpace::StateType>();
  return std::hypot(sb->getX() - sa->getX(), sb->getY() - sa->getY());
}

/// OMPL 1.5.2's mod2pi() maps x in (-0.5e-6, -2.2e-15) (mod 2 pi) to 0, an error of |x| that its
/// asserts check after scaling by up to the segment length (normalised, <= d + 2) against 2e-6.
/// True when that error could exceed half the tolerance.
bool snaps(double x, double scale) {
  const double two_pi = 2.0 * M_PI;
  const double gap = two_pi - (x - two_pi * std::floor(x / two_pi));
  return gap < 0.6e-6 && gap * scale > 1e-6;
}

double mod2pi(double x) {
  const double two_pi = 2.0 * M_PI;
  double xm = x - two_pi * std::floor(x / two_pi);
  if (two_pi - xm < 0.5e-6) xm = 0.0;
  return xm;
}

}  // namespace

// ----- SafeDubinsStateSpace -----------------------------------------------------------------------

bool SafeDubinsStateSpace::risky(const ob::State* from, const ob::State* to) const {
  // The angles DubinsStateSpace::dubins() reduces, per its source (OMPL 1.5.2, Shkel-Lumelsky).
  const auto* a = from->as<StateType>();
  const auto* b = to->as<StateType>();
  const double dx = b->getX() - a->getX(), dy = b->getY() - a->getY();
  const double d = std::sqrt(dx * dx + dy * dy) / rho_, th = std::atan2(dy, dx);
  const double k = d + 4.0;  // bound of the factor the error is scaled by
  if (snaps(a->getYaw() - th, k) || snaps(b->getYaw() - th, k)) return true;
  const double alpha = mod2pi(a->getYaw() - th), beta = mod2pi(b->getYaw() - th);
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta),
               sb = std::sin(beta);
  const double two_pi = 2.0 * M_PI;
  {  // LSL
    const double theta = std::atan2(cb - ca, d + sa - sb);
    if (snaps(-alpha + theta, k) || snaps(beta - theta, k)) return true;
  }
  {  // RSR
    const double theta = std::atan2(ca - cb, d - sa + sb);
    if (snaps(alpha - theta, k) || snaps(-beta + theta, k)) return true;
  }
  {  // RSL
    const double tmp = d * d - 2. + 2. * (ca * cb + sa * sb - d * (sa + sb));
    if (tmp >= 0.0) {
      const double p = std::sqrt(tmp);
      const double theta = std::atan2(ca + cb, d - sa - sb) - std::atan2(2., p);
      if (snaps(alpha - theta, k) || snaps(beta - theta, k)) return true;
    }
  }
  {  // LSR
    const double tmp = -2. + d * d + 2. * (ca * cb + sa * sb + d * (sa + sb));
    if (tmp >= 0.0) {
      const double p = std::sqrt(tmp);
      const double theta = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2., p);
      if (snaps(-alpha + theta, k) || snaps(-beta + theta, k)) return true;
    }
  }
  {  // RLR
    const double tmp = .125 * (6. - d * d + 2. * (ca * cb + sa * sb + d * (sa - sb)));
    if (std::fabs(tmp) < 1.) {
      const double p = two_pi - std::acos(tmp);
      const double theta = std::atan2(ca - cb, d - sa + sb);
      const double t = mod2pi(alpha - theta + .5 * p);
      if (snaps(alpha - theta + .5 * p, k) || snaps(alpha - beta - t + p, k)) return true;
    }
  }
  {  // LRL
    const double tmp = .125 * (6. - d * d + 2. * (ca * cb + sa * sb - d * (sa - sb)));
    if (std::fabs(tmp) < 1.) {
      const double p = two_pi - std::acos(tmp);
      const double theta = std::atan2(-ca + cb, d + sa - sb);
      const double t = mod2pi(-alpha + theta + .5 * p);
      if (snaps(-alpha + theta + .5 * p, k) || snaps(beta - alpha - t + p, k)) return true;
    }
  }
  return false;
}

ob::DubinsStateSpace::DubinsPath SafeDubinsStateSpace::dubinsPath(const ob::State* s1,
                                                                   const ob::State* s2) const {
  ob::State* start = allocState();
  const DubinsPath path = dubinsPath(s1, s2, start);
  freeState(start);
  return path;
}

ob::DubinsStateSpace::DubinsPath SafeDubinsStateSpace::dubinsPath(const ob::State* s1,
                                                                   const ob::State* s2,
                                                                   ob::State* start) const {
  copyState(start, s1);
  if (!risky(s1, s2)) return dubins(s1, s2);
  // Nudges of a few microradians leave the 0.5e-6 band whichever way they go; of the safe ones the
  // shorter curve is kept (the other side of the band can be a curve with a full loop).
  auto* st = start->as<StateType>();
  const double yaw = s1->as<StateType>()->getYaw();
  DubinsPath best;
  double best_yaw = yaw, best_length = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 8 && !std::isfinite(best_length); ++k) {
    for (double sign : {1.0, -1.0}) {
      st->setYaw(yaw + sign * 2e-6 * k);
      if (risky(start, s2)) continue;
      const DubinsPath path = dubins(start, s2);
      if (path.length() < best_length) {
        best = path;
        best_length = path.length();
        best_yaw = st->getYaw();
      }
    }
  }
  st->setYaw(best_yaw);
  return std::isfinite(best_length) ? best : dubins(start, s2);
}

double SafeDubinsStateSpace::distance(const ob::State* s1, const ob::State* s2) const {
  return rho_ * dubinsPath(s1, s2).length();
}

void SafeDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                       ob::State* state) const {
  bool first_time = true;
  DubinsPath path;
  interpolate(from, to, t, first_time, path, state);
}

void SafeDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                       bool& first_time, DubinsPath& path,
                                       ob::State* state) const {
  if (first_time) {
    if (t >= 1.) {
      if (to != state) copyState(state, to);
      return;
    }
    if (t <= 0.) {
      if (from != state) copyState(state, from);
      return;
    }
    // Followed from `from` itself: a nudge of <= 1.6e-5 rad moves the curve's end by millimetres.
    path = dubinsPath(from, to);
    first_time = false;
  }
  DubinsStateSpace::interpolate(from, path, t, state);
}

// ----- PlanarGoal ---------------------------------------------------------------------------------

PlanarGoal::PlanarGoal(const ob::SpaceInformationPtr& si, double cx, double cy, double tolerance,
                       double preferred_heading, double heading_spread, std::uint_fast32_t seed,
                       unsigned int max_samples)
    : ob::GoalSampleableRegion(si),
      cx_(cx),
      cy_(cy),
      preferred_heading_(preferred_heading),
      heading_spread_(heading_spread),
      max_samples_(max_samples),
      rng_(seed) {
  setThreshold(tolerance);
}

double PlanarGoal::distanceGoal(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return std::hypot(s->getX() - cx_, s->getY() - cy_);
}

void PlanarGoal::sampleGoal(ob::State* state) const {
  // Uniform in the disc of radius `threshold_` (square-root radius), heading within the spread.
  const double r = threshold_ * std::sqrt(rng_.uniform01());
  const double a = rng_.uniformReal(-M_PI, M_PI);
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(cx_ + r * std::cos(a), cy_ + r * std::sin(a));
  s->setYaw(wrap(preferred_heading_ + rng_.uniformReal(-heading_spread_, heading_spread_)));
  si_->enforceBounds(state);
}

// ----- EnergyObjective ----------------------------------------------------------------------------

EnergyObjective::EnergyObjective(const ob::SpaceInformationPtr& si, const VehicleParams& vehicle,
                                 double speed, double length_weight)
    : ob::OptimizationObjective(si), speed_(speed) {
  description_ = "Turning energy + length weight * length";
  const ob::StateSpacePtr& space = si->getStateSpace();
  dubins_ = dynamic_cast<const ob::DubinsStateSpace*>(space.get());
  safe_ = dynamic_cast<const SafeDubinsStateSpace*>(space.get());
  if (dubins_ == nullptr && dynamic_cast<const ob::SE2StateSpace*>(space.get()) == nullptr) {
    throw std::invalid_argument("EnergyObjective: the state space must be SE2 or Dubins, not '" +
                                space->getName() + "'");
  }
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("EnergyObjective: speed must be finite and > 0 (m/s)");
  }
  if (!std::isfinite(length_weight)) {
    throw std::invalid_argument("EnergyObjective: length_weight must be finite (J/m)");
  }
  const EnergyModel model(vehicle);
  weight_ = length_weight >= 0.0 ? length_weight : model.power(speed, 0.0) / speed;
  jump_per_rad_ = model.step(speed, 0.0, 0.0, 1.0).turning;
  if (dubins_ != nullptr) {
    // Dubins distances scale with the turning radius: d(a, b; rho) = rho * d(a / rho, b / rho; 1).
    // Turning round on the spot, (0, 0, 0) -> (0, 0, pi), is scale-free, so its length over the
    // same length for rho = 1 is rho.
    auto unit = std::make_shared<ob::DubinsStateSpace>(1.0);
    ob::ScopedState<ob::SE2StateSpace> a(space), b(space), ua(unit), ub(unit);
    a->setXY(0, 0);
    a->setYaw(0);
    b->setXY(0, 0);
    b->setYaw(M_PI);
    ua->setXY(0, 0);
    ua->setYaw(0);
    ub->setXY(0, 0);
    ub->setYaw(M_PI);
    rho_ = dubins_->distance(a.get(), b.get()) / unit->distance(ua.get(), ub.get());
    // A segment of length l on curvature 1/rho turns by l/rho: energy per radian is the energy of
    // an arc of length rho.
    arc_per_rad_ = model.step(speed, 1.0 / rho_, rho_, 0.0).turning;
  }
  setCostToGoHeuristic([this](const ob::State* s, const ob::Goal* goal) {
    double d = 0.0;
    if (const auto* pg = dynamic_cast<const PlanarGoal*>(goal)) {
      d = pg->distanceGoal(s) - pg->getThreshold();
    } else if (const auto* gs = dynamic_cast<const ob::GoalState*>(goal)) {
      d = planarDistance(s, gs->getState()) - gs->getThreshold();
    }
    return ob::Cost(weight_ * std::max(0.0, d));
  });
}

ob::Cost EnergyObjective::stateCost(const ob::State*) const { return identityCost(); }

EnergyObjective::Breakdown EnergyObjective::breakdown(const ob::State* s1,
                                                      const ob::State* s2) const {
  Breakdown b;
  const auto* a = s1->as<ob::SE2StateSpace::StateType>();
  const auto* c = s2->as<ob::SE2StateSpace::StateType>();
  if (!std::isfinite(a->getX() + a->getY() + a->getYaw() + c->getX() + c->getY() + c->getYaw())) {
    // Not a motion (some planners query with unset states); OMPL's Dubins code asserts on these.
    b.turning_energy = b.length = std::numeric_limits<double>::infinity();
    return b;
  }
  if (dubins_ != nullptr) {
    const auto path = safe_ != nullptr ? safe_->dubinsPath(s1, s2) : dubins_->dubins(s1, s2);
    double turned = 0.0;  // rad: curved segments' lengths are in units of rho
    for (int k = 0; k < 3; ++k) {
      if (path.type_[k] != ob::DubinsStateSpace::DUBINS_STRAIGHT) turned += path.length_[k];
    }
    b.length = rho_ * path.length();
    b.turning_energy = arc_per_rad_ * turned;
    return b;
  }
  const double dx = c->getX() - a->getX(), dy = c->getY() - a->getY();
  b.length = std::hypot(dx, dy);
  double turned;
  if (b.length > 1e-9) {
    const double chord = std::atan2(dy, dx);
    turned = std::fabs(wrap(chord - a->getYaw())) + std::fabs(wrap(c->getYaw() - chord));
  } else {
    turned = std::fabs(wrap(c->getYaw() - a->getYaw()));
  }
  b.turning_energy = jump_per_rad_ * turned;
  return b;
}

ob::Cost EnergyObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  const Breakdown b = breakdown(s1, s2);
  return ob::Cost(b.turning_energy + weight_ * b.length);
}

ob::Cost EnergyObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
  return ob::Cost(weight_ * planarDistance(s1, s2));
}

}  // namespace e2coop
