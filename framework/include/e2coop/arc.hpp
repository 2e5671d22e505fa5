#pragma once
// Geometry of constant-curvature arcs (paper eq. 16, written in a form that is exact and
// numerically stable for any curvature, including the straight-line limit).

#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

/// Point at arc length s in [0, arc.length].
Vec2 arcPoint(const Arc& arc, double s);
/// The points at arc lengths ds, 2 ds, ..., count ds into out[0..count-1], walked by the chord of
/// one ds (arcPoint's) turning by curvature * ds each time: five trig calls for the whole walk
/// instead of three per point. out[0] is arcPoint(arc, ds) to the bit; the rest are within a few
/// ulps of arcPoint (the rotations' rounding accumulates over the walk).
void arcWalk(const Arc& arc, double ds, int count, Vec2* out);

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
