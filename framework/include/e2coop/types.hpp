#pragma once
// Plain value types shared by the framework and every planner core. No framework machinery here:
// algorithm cores include this header and Eigen, nothing else of the host.

#include <Eigen/Core>
#include <vector>

namespace e2coop {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// What a member is doing in a step: following the shared guidance, or handing the step to the
/// local planner under test.
enum class Mode { Nominal, Avoiding };

const char* toString(Mode mode);

/// Kinematic state of one swarm member (2-D, the paper's setting).
struct UavState {
  int id = 0;              ///< index in the swarm, 0..N-1; also the tie-break id of the adjustment
  Vec2 position{0, 0};     ///< m
  double heading = 0.0;    ///< rad, counter-clockwise from +x
  double speed = 0.0;      ///< m/s, horizontal
  // 3-D scenarios (0 in 2-D): the altitude and the vertical speed held over the last step.
  double altitude = 0.0;    ///< m
  double climb_rate = 0.0;  ///< m/s, positive up
};

/// A point-like dynamic obstacle as the planners see it (tracked position and velocity).
struct ObstacleState {
  int id = 0;
  Vec2 position{0, 0};  ///< m
  Vec2 velocity{0, 0};  ///< m/s
  double radius = 0.0;  ///< m, body radius used for collision checking only
  /// m: the standard deviation of the position along its least certain axis (the square root of
  /// the largest eigenvalue of the track's position covariance); 0 where the position is exact
  /// (perfect sensing).
  double position_sigma = 0.0;
  // 3-D scenarios (0 in 2-D).
  double altitude = 0.0;    ///< m, the body centre's
  double climb_rate = 0.0;  ///< m/s, positive up
  double height = 0.0;      ///< m: a vertical cylinder of `radius` this tall; 0: a sphere
};

/// A circular arc of fixed length: the unit of motion of one planning step.
/// heading is the tangent direction at the start (the paper's omega), curvature is signed
/// (positive turns left), length is the arc length.
struct Arc {
  Vec2 start{0, 0};
  double heading = 0.0;
  double curvature = 0.0;
  double length = 0.0;
  /// 3-D: the altitude gained per metre of `length` (dz / ds, tan of the climb angle), held over
  /// the arc; 0 in 2-D and for a planner that keeps its altitude.
  double climb = 0.0;
};

}  // namespace e2coop
