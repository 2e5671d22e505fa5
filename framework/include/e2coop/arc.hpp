#pragma once
// Geometry of constant-curvature arcs (paper eq. 16, written in a form that is exact and
// numerically stable for any curvature, including the straight-line limit).

#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

/// Point at arc length s in [0, arc.length].
Vec2 arcPoint(const Arc& arc, double s);

/// Tangent heading at arc length s (heading + curvature * s), not wrapped.
inline double arcHeading(const Arc& arc, double s) { return arc.heading + arc.curvature * s; }

/// End point and end heading (wrapped to (-pi, pi]).
Vec2 arcEnd(const Arc& arc);
double arcEndHeading(const Arc& arc);

/// `count` points uniformly spaced in arc length, from s = length/count to s = length
/// (the start point is excluded: it is the previous step's end).
void sampleArc(const Arc& arc, int count, std::vector<Vec2>& out);

/// Wraps an angle to (-pi, pi].
double wrapAngle(double angle);

}  // namespace e2coop
