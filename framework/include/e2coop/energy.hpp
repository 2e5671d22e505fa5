#pragma once
// Energy of a flight (E2COOP-SPEC section 6; paper eqs. 23, 3, 13, 12, 15-1).
//
// Two figures per step:
//  - turning energy (the paper's metric E_n): e_v * |turning| / v, with
//    e_v = m v^2 (v sin(alpha) + v_i) sin(beta). The paper integrates over arc length; dividing by
//    the speed integrates over time instead, which makes the figure joules and differs from the paper
//    by the constant factor 1/v at constant speed. A heading jump at a junction counts with
//    sin(beta) = 1.
//  - flight energy: P = T (v sin(alpha) + v_i) / eta integrated over the step's duration, with T the
//    thrust balancing weight, drag and the centripetal force; a heading jump is flown as a turn at the
//    vehicle's maximum bank angle (so kinks are never free). A step that flies faster than the one
//    before adds the kinetic energy gained, divided by eta (speedChange); slowing down recovers
//    nothing (a multirotor brakes by tilting back, not by charging its battery).
//
// In 3-D a step is a horizontal arc flown at horizontal speed v while climbing at a constant
// climb_rate w (m/s, negative: descending): the overloads with a climb_rate argument. The airspeed
// is (v, w), the drag opposes it, and v sin(alpha) becomes the airspeed's component along the
// thrust axis (energy.cpp's "Model" states the formulas). climb_rate 0 is the level model itself,
// to the bit. Climbing costs about m g w / eta more power (between half that near hover, where the
// climb lowers v_i, and a little more at speed, where drag grows); descending saves it, down to a
// floor (energy.cpp's kDescentPowerFloor), since no multirotor flies on nothing. There is no
// vertical speedChange: the kinetic energy of a climb rate, m w^2 / 2, is the potential energy of
// w^2 / (2 g) of height (1.3 m at 5 m/s), and goes back into height when the climb stops.

#include <string>
#include <vector>

namespace e2coop {

struct VehicleParams {
  std::string name;
  double mass = 1.4;              ///< kg, take-off mass including battery and payload
  double rotor_disk_area = 0.2;   ///< m^2, total disk area of all rotors (A_rotor)
  double drag_coefficient = 1.0;  ///< C_D, dimensionless
  double frontal_area = 0.03;     ///< m^2, projected area perpendicular to the velocity (A)
  double efficiency = 0.7;        ///< eta, electrical-to-aerodynamic power efficiency, (0, 1]
  double max_bank_deg = 35.0;     ///< deg, maximum bank angle (used to fly heading jumps)
  /// m/s, maximum climb rate; a bound for the planner (the energy model does not clamp to it)
  double max_climb_rate = 5.0;
  /// m/s, positive, maximum descent rate; a bound for the planner (the model does not clamp to it)
  double max_descent_rate = 3.0;
  /// m/s^2, maximum change of the climb rate per second; a bound for the planner
  double max_vertical_accel = 2.5;
  double air_density = 1.225;     ///< rho, kg/m^3
  std::string source;             ///< where the numbers come from
};

/// Built-in presets: at least "quad_consumer" (about 1.4 kg) and "quad_industrial" (about 6-9 kg).
const std::vector<VehicleParams>& vehiclePresets();
/// Throws std::invalid_argument naming the valid presets when `name` is unknown.
const VehicleParams& vehiclePreset(const std::string& name);

struct StepEnergy {
  double turning = 0.0;  ///< J, the paper's turning energy E_n for the step
  double flight = 0.0;   ///< J, electrical energy for the step
};

class EnergyModel {
 public:
  static constexpr double kGravity = 9.81;

  explicit EnergyModel(VehicleParams vehicle);
  const VehicleParams& vehicle() const { return vehicle_; }

  /// Pitch angle alpha (rad) of steady level flight at `speed`: tan(alpha) = drag / weight.
  double pitch(double speed) const;
  /// Bank angle beta (rad) of a coordinated turn: tan(beta) = v^2 |kappa| / g.
  double bank(double speed, double curvature) const;
  /// Induced velocity v_i (m/s) from momentum theory, solving
  /// T = 2 rho A_rotor v_i sqrt((v cos(alpha))^2 + (v sin(alpha) + v_i)^2) by Newton iterations.
  double inducedVelocity(double thrust, double speed, double alpha) const;
  /// Thrust magnitude (N) balancing weight, drag and centripetal force m v^2 |kappa|.
  double thrust(double speed, double curvature) const;
  /// Electrical power (W) for steady flight at `speed` on curvature `curvature`.
  double power(double speed, double curvature) const;
  /// Electrical power (W) for steady flight at horizontal speed `speed` on horizontal curvature
  /// `curvature` while climbing at `climb_rate` m/s (negative: descending); speed 0 is axial climb or
  /// descent. climb_rate 0 is power(speed, curvature), to the bit. Always finite and > 0. Throws
  /// std::invalid_argument for a non-finite climb_rate or curvature, or a negative or non-finite
  /// speed (climb_rate 0 aside).
  double power(double speed, double curvature, double climb_rate) const;

  /// Energy of one planning step: an arc of `length` m at `curvature` flown at `speed`, entered with
  /// a heading jump of `heading_jump` rad at its start.
  StepEnergy step(double speed, double curvature, double length, double heading_jump) const;
  /// The same step climbing at `climb_rate` m/s throughout: `length` is the horizontal arc length,
  /// so the step lasts length / speed and climbs climb_rate * length / speed m. climb_rate 0 is
  /// step(speed, curvature, length, heading_jump), to the bit. A climb needs speed > 0: vertical
  /// flight in place has no duration here (std::invalid_argument; power(0, 0, climb_rate) times
  /// the time is its energy).
  StepEnergy step(double speed, double curvature, double length, double heading_jump,
                  double climb_rate) const;
  /// step(...).flight alone (the turning energy's two thrust solves skipped), given
  /// straight_power = power(speed, 0), which the caller already has; the same value to the bit.
  double stepFlight(double speed, double curvature, double length, double heading_jump,
                    double straight_power) const;
  /// step(..., climb_rate).flight alone, given straight_power = power(speed, 0, climb_rate); the
  /// same value to the bit (climb_rate 0: the stepFlight above).
  double stepFlight(double speed, double curvature, double length, double heading_jump,
                    double straight_power, double climb_rate) const;

  /// What stepFlight needs at one speed whatever the curvature and the jump: straight flight's
  /// power and the power of the jump's turn at the maximum bank angle (speed > 0).
  struct SpeedPowers {
    double speed = 0.0;
    double straight = 0.0;  ///< W: power(speed, 0)
    double kappa_b = 0.0;   ///< 1/m: the jump's curvature, g tan(max_bank) / speed^2
    double jump = 0.0;      ///< W: power(speed, kappa_b)
    /// What power(speed, curvature) computes from the speed alone: weight^2 + drag^2 (N^2) and
    /// the flow's components parallel to and through the rotor disk, v cos(alpha) and
    /// v sin(alpha) (m/s).
    double weight_drag2 = 0.0;
    double parallel_flow = 0.0;
    double through_flow = 0.0;
  };
  SpeedPowers speedPowers(double speed) const;
  /// speedPowers(speed) and, in `arc_power`, power(speed, curvature): the three thrust solves side
  /// by side as lanes (compiled for the vector path in use, vector_path.hpp), each the same to the
  /// bit as solved alone.
  SpeedPowers speedPowers(double speed, double curvature, double& arc_power) const;
  /// stepFlight with the powers at its speed given (from speedPowers(speed)); the same value to the
  /// bit, one thrust solve instead of three for a caller that flies many arcs at one speed.
  double stepFlight(double speed, double curvature, double length, double heading_jump,
                    const SpeedPowers& at_speed) const;
  /// The same with the arc's power given too (power(speed, curvature), e.g. from the three-lane
  /// speedPowers): no thrust solve at all; the same value to the bit.
  double stepFlight(double speed, double curvature, double length, double heading_jump,
                    const SpeedPowers& at_speed, double arc_power) const;
  /// Electrical energy (J) of speeding up from `from` to `to` m/s: m (to^2 - from^2) / (2 eta) when
  /// `to` > `from`, else 0.
  double speedChange(double from, double to) const;

 private:
  /// The speed-only parts of power(speed, curvature): speed, weight_drag2, parallel_flow and
  /// through_flow (the powers left 0).
  SpeedPowers speedParts(double speed) const;
  /// power(speed, curvature) from the speed-only parts in `at_speed`; power(speed, curvature) is
  /// this with speedParts(speed).
  double power(double curvature, const SpeedPowers& at_speed) const;
  /// inducedVelocity with the flow components given (v cos(alpha), v sin(alpha)).
  double inducedVelocityOfFlow(double thrust_n, double parallel, double through) const;
  /// inducedVelocityOfFlow for up to four thrusts at one flow, as lanes: each lane takes the same
  /// Newton steps as alone and stops where it would (the lanes left over are idle).
  void inducedVelocitiesOfFlow(int count, const double* thrusts, double parallel, double through,
                               double* velocities) const;

  VehicleParams vehicle_;
};

}  // namespace e2coop
