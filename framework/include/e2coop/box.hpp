#pragma once
// An axis-aligned bounding box in the plane: what the shortcuts of the guidance and of E2Coop's
// clearance term use to skip bodies that cannot come within a distance of each other.

#include <limits>

#include "e2coop/types.hpp"

namespace e2coop {

struct Box {
  /// Empty: grows to the first point added.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = Vec2::Constant(-std::numeric_limits<double>::infinity());

  void add(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  /// The box of `from` and points[0..n) (a polyline through them lies in it).
  template <class Points>
  static Box of(const Vec2& from, const Points& points, int n) {
    Box b;
    b.add(from);
    for (int k = 0; k < n; ++k) b.add(points[static_cast<std::size_t>(k)]);
    return b;
  }
  /// The box of `from` and each points[k] - (k + 1) `drift`, k < n: where a path that starts at
  /// `from` (points[k] at the end of step k + 1) is, seen from a frame that moves by `drift` per
  /// step. Two such boxes of two paths over the same steps bound the offset between the paths at
  /// every moment (two points moving linearly between the samples have an offset moving linearly,
  /// and the frame's motion cancels in it): when they are apart by a distance along x or y, the
  /// paths never come that close at the same moment. Of two bodies flying one behind the other,
  /// Box::of's boxes of place, stretched along their travel, overlap; their drifting boxes, with
  /// drift their motion, stay small and apart.
  template <class Points>
  static Box drifting(const Vec2& from, const Points& points, int n, const Vec2& drift) {
    Box b;
    b.add(from);
    Vec2 moved = Vec2::Zero();
    for (int k = 0; k < n; ++k) {
      moved += drift;
      b.add(points[static_cast<std::size_t>(k)] - moved);
    }
    return b;
  }
  /// True when the two boxes are farther apart than `clear` along x or y: nothing in one comes
  /// within `clear` of anything in the other.
  bool apartFrom(const Box& other, double clear) const {
    return (other.lo - hi).cwiseMax(lo - other.hi).maxCoeff() > clear;
  }
};

}  // namespace e2coop
