#pragma once
// E2Coop as a single-robot planner (pure core: Eigen, the standard library and the framework's
// plain types; no OMPL). The robot flies a sequence of arcs of one step length L from a start pose
// to a goal point in a 2-D box:
//
//  - NOMINAL when the way is clear: a straight step toward the goal (heading change per step at most
//    `nominal_turn_deg`), or straight onto the goal when it is within reach.
//  - AVOIDING while the clearance at the robot is below D_a = `avoid_steps` L and the obstacle is not
//    both behind the robot (relative to the goal) and receding, or whenever the nominal step would be
//    invalid. The arc is then E2Coop's (E2Coop::planMember: the same PSO, fitness ArcFitness, course
//    limit and parameters as in the swarm), in an environment field built from the clearance:
//
//      * Boundary points. For a probe point q (the robot, and `probes` points on a ring of radius
//        D_a / 2 around it) the nearest obstacle point is b = q - c(q) grad c / |grad c|^2, two
//        Newton steps with grad c from central differences of the clearance c with step
//        h = `gradient_step` L. Without a clearance function, b is the nearest invalid point found
//        by `rays` rays from q (march at L / 4, then bisection), up to D_a + d_s away.
//      * Obstacle discs. The circle through the boundary points of q - w t, q, q + w t (t tangent
//        to the level set at q, w = `fit_spacing` L) is the obstacle's osculating disc: exact for a
//        circular obstacle (then the field is E2Coop's own obstacle field around it), a corner
//        gives a point obstacle, and a straight or concave boundary is replaced by the disc of
//        radius `max_radius_steps` L tangent at b. Each disc is a forbidden FieldSource with
//        inner radius R + d_s (d_s = `safety_steps` L), outer radius R + R_o and strength
//        v ((R + d_s) / d_s)^3 (the gradient at the edge of the forbidden area is that of E2Coop's
//        point obstacle with D_s = d_s, whatever R), plus three forbidden markers of no strength
//        and radius d_s at the boundary points (they measure the depth in fractions of d_s rather
//        than of R + d_s). Discs whose boundary point lies on a disc already found are not added
//        twice.
//      * Goal-side source: a swarm-like (not forbidden) source `leader_advance_steps` L ahead of
//        the robot toward the goal (not beyond it), plateau E2Coop's leader_plateau, moving toward
//        the goal at the robot's speed when E2Coop's moving_leader is 1, so that straight flight
//        toward the goal keeps its level and the contours lead on past the obstacle.
//    The robot's level is Phi(p), or inside a forbidden area the level just outside its edge.
//
// The guide (departure from the paper, `guide` = 1; 0 is the paper's straight pull toward the goal).
// A reactive field planner pulled straight at the goal is stopped by walls and misses narrow
// passages. With the guide, the plan first searches a route on a grid of cell `guide_cell_steps` L
// over the bounds (A*, 8-neighbours, a cell free when its centre and the midpoints to its
// neighbours are free; with a clearance function a cell nearer than d_s to an obstacle costs up to
// three times its length, so the route keeps off walls where there is room), shortened where the
// straight line between its points is free. Then the goal-side source sits `leader_advance_steps`
// L ahead along the route instead of toward the goal, nominal steps aim `guide_lookahead_steps` L
// ahead along it, and where the clearance is below d_s (the field's forbidden area covers a
// passage narrower than 2 d_s) the robot steps along the route, its step halved down to
// `min_step_steps` L until the step is valid (the adaptive step). So does a robot that made no
// progress along the route for `stall_steps` steps (an orbit in front of a wall whose opening the
// field closes), until its clearance is D_a again. Without a route (none on the
// grid) the plan pulls straight at the goal, as with guide 0.
//
// E2Coop's length parameters (edge_width, max_curvature, obstacle_range, leader_plateau) are in
// metres of the swarm, where one step is 2 m (10 m/s for 0.2 s); here they are scaled by L / 2 m, so
// the same values describe the same geometry measured in steps; E2Coop's course limit is raised to
// `course_deviation_deg`. Every step is checked (end point in the bounds, the chord valid at L / 8
// spacing); an invalid arc is replaced by the valid candidate of a fan (heading within
// max_heading_jump_deg, curvature -max, 0, +max) whose end has the largest clearance, else by the
// clearest straight step in 24 directions (turning on the spot), and when there is none the plan
// stops (Blocked).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "e2coop/field.hpp"
#include "e2coop/params.hpp"
#include "e2coop/planners/e2coop.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

struct E2CoopSingleParams {
  double avoid_steps;           ///< D_a in steps
  double safety_steps;          ///< d_s in steps
  double leader_advance_steps;  ///< goal-side source ahead of the robot, in steps
  double gradient_step;         ///< h, central-difference step of the clearance, in steps
  double fit_spacing;           ///< w, spacing of the disc fit's probe points, in steps
  double max_radius_steps;      ///< largest obstacle disc radius, in steps
  int probes;                   ///< probe points on the ring around the robot
  int rays;                     ///< rays per probe when there is no clearance function
  double course_deviation_deg;  ///< E2Coop's max_course_deviation_deg is raised to this
  double nominal_turn_deg;      ///< largest heading change of a nominal step
  double max_length_factor;     ///< stop after this many times the start-goal distance (+ 10 steps)
  int guide;                    ///< 1: follow a grid route to the goal (see above); 0: the paper's straight pull
  double guide_cell_steps;      ///< the guide grid's cell, in steps
  double guide_lookahead_steps; ///< nominal and tight steps aim this far ahead along the route
  double min_step_steps;        ///< the shortest step of a tight place, in steps
  int stall_steps;              ///< steps without progress along the route before following it
};

/// The planning problem, in the problem's own units.
struct SingleProblem {
  /// Distance-like clearance, > 0 in free space, <= 0 in obstacles. Optional.
  std::function<double(const Vec2&)> clearance;
  /// Validity of a position. Optional; at least one of the two must be given.
  std::function<bool(const Vec2&)> valid;
  /// Validity of the straight motion from a (valid) to b. Optional: when given, a step is valid
  /// when its end is in the bounds and this holds (the OMPL face passes its checkMotion, so that
  /// every step is a motion OMPL accepts); else when its chord is free at L / 8 spacing.
  std::function<bool(const Vec2&, const Vec2&)> motion;
  /// Called with each new point of the plan (progress reports). Optional.
  std::function<void(const Vec2&)> on_step;
  Vec2 start{0, 0};
  double start_heading = 0.0;  ///< rad
  Vec2 goal{1, 1};
  double goal_tolerance = 0.0;  ///< the plan ends when the robot is this close to the goal (>= 0)
  double step = 0.02;           ///< L, > 0
  Vec2 lower{0, 0}, upper{1, 1};  ///< bounds of the positions
};

enum class SingleStatus {
  Reached,    ///< within goal_tolerance of the goal
  Stopped,    ///< the stop callback returned true
  Blocked,    ///< no valid step from the last point
  StepLimit,  ///< the path got longer than max_length_factor allows
  BadProblem  ///< invalid input (see message)
};
const char* toString(SingleStatus status);

struct SingleResult {
  SingleStatus status = SingleStatus::BadProblem;
  std::string message;
  std::vector<Vec2> points;     ///< start first, then the end of every arc
  std::vector<double> headings;  ///< tangent heading at each point
  std::vector<Arc> arcs;         ///< arcs[k] joins points[k] to points[k + 1]
  std::vector<Mode> modes;       ///< mode of each arc
  double length = 0.0;           ///< sum of arc lengths
  int avoiding_steps = 0;
  int replaced_arcs = 0;         ///< planned arcs that were invalid and replaced from the fan
  int tight_steps = 0;           ///< steps along the guide route in tight places
  bool guided = false;           ///< the plan followed a guide route
};

/// One obstacle disc recovered from the clearance (see the header comment).
struct ClearanceDisc {
  Vec2 center{0, 0};
  double radius = 0.0;
  Vec2 boundary{0, 0};  ///< the boundary point it was fitted at
};

class E2CoopSingle {
 public:
  using Params = E2CoopSingleParams;
  static const ParamTable<Params>& parameters();

  E2CoopSingle();
  /// E2Coop's parameters (the swarm's table; their length parameters are scaled by L / 2 m) and the
  /// single-robot mode's own.
  void configure(const E2CoopParams& e2coop, const Params& single);
  const Params& params() const { return params_; }

  /// Plans from problem.start to problem.goal. `stop` is polled once per step.
  SingleResult plan(const SingleProblem& problem, std::uint64_t seed,
                    const std::function<bool()>& stop = {}) const;

  /// The environment field at robot position p, heading toward `goal` (exposed for tests).
  EnvironmentField field(const SingleProblem& problem, const Vec2& p,
                         std::vector<ClearanceDisc>* discs = nullptr) const {
    return field(problem, p, problem.goal, discs);
  }
  /// The same, the goal-side source heading toward `aim` (a point of the guide route).
  EnvironmentField field(const SingleProblem& problem, const Vec2& p, const Vec2& aim,
                         std::vector<ClearanceDisc>* discs = nullptr) const;
  /// The guide route from problem.start to problem.goal (start and goal included); empty when the
  /// grid has none. Exposed for tests.
  std::vector<Vec2> guideRoute(const SingleProblem& problem) const;

 private:
  E2CoopParams e2coop_;
  Params params_;
};

}  // namespace e2coop
