#include "e2coop/arc.hpp"

#include <cmath>

namespace e2coop {
namespace {

/// sin(x)/x, with its Taylor series near zero where the quotient loses precision.
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

}  // namespace

// The paper's eq. 16 (and the spec's p(s) = p0 + [(sin(w+ks) - sin w)/k, (cos w - cos(w+ks))/k])
// rewritten with sum-to-product identities: the chord has length s*sinc(k s / 2) and points along
// the mean heading w + k s / 2. Exact for every k and continuous through the straight line k = 0.
Vec2 arcPoint(const Arc& arc, double s) {
  const double half_turn = 0.5 * arc.curvature * s;
  const double chord = s * sinc(half_turn);
  const double mean_heading = arc.heading + half_turn;
  return arc.start + chord * Vec2(std::cos(mean_heading), std::sin(mean_heading));
}

void arcWalk(const Arc& arc, double ds, int count, Vec2* out) {
  if (count <= 0) return;
  const double half_turn = 0.5 * arc.curvature * ds;
  const double chord = ds * sinc(half_turn);
  const double mean_heading = arc.heading + half_turn;
  Vec2 step = chord * Vec2(std::cos(mean_heading), std::sin(mean_heading));
  const double turn = arc.curvature * ds;
  const double c = std::cos(turn), s = std::sin(turn);
  Vec2 q = arc.start;
  for (int k = 0; k < count; ++k) {
    q += step;
    out[k] = q;
    step = Vec2(c * step.x() - s * step.y(), s * step.x() + c * step.y());
  }
}

Vec2 arcEnd(const Arc& arc) { return arcPoint(arc, arc.length); }

double arcEndHeading(const Arc& arc) { return wrapAngle(arcHeading(arc, arc.length)); }

void sampleArc(const Arc& arc, int count, std::vector<Vec2>& out) {
  out.resize(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    out[static_cast<std::size_t>(k)] = arcPoint(arc, arc.length * (k + 1) / count);
  }
}

double wrapAngle(double angle) {
  // Already in (-pi, pi]: std::remainder would return it unchanged (the quotient rounds to 0), and
  // it is the common case by far.
  if (angle > -M_PI && angle <= M_PI) return angle;
  double a = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace e2coop
