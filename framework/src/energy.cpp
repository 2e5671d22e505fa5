// Energy model of a quadcopter flight and the built-in vehicle presets (E2COOP-SPEC section 6;
// paper eqs. 23, 3, 13, 12, 15-1). This file is "the preset file": every preset number below
// carries its source, and numbers that are estimates say so.
//
// Model (all angles in radians, SI units throughout, g = EnergyModel::kGravity):
//  - drag (eq. 13):    D = 0.5 rho v^2 C_D A   (A = frontal_area; still air, so v_a = v)
//  - pitch:            tan(alpha) = D / (m g)  (thrust tilts forward to balance drag)
//  - bank of a turn:   tan(beta) = v^2 |kappa| / g  (coordinated turn, F_n = m v^2 |kappa|)
//  - thrust (eq. 3):   T = sqrt((m g)^2 + D^2 + (m v^2 |kappa|)^2)
//  - induced velocity: T = 2 rho A_rotor v_i sqrt((v cos(alpha))^2 + (v sin(alpha) + v_i)^2),
//                      momentum theory in forward flight, solved for v_i >= 0 by Newton steps
//  - power (eq. 23):   P = T (v sin(alpha) + v_i) / eta  (eta turns the aerodynamic minimum
//                      into electrical power)
//  - turning energy (eq. 12, E_n): e_v |turning| / v, e_v = m v^2 (v sin(alpha) + v_i) sin(beta);
//                      the 1/v turns the paper's arc-length integral into a time integral (J)
//  - flight energy:    P * duration; a heading jump is flown as a turn at the maximum bank
//                      angle and adds only the power above straight flight over its duration
//
// Climb and descent (horizontal speed v, climb rate w, positive up; w = 0 runs the level code):
//  - airspeed:         (v, w) in the vertical plane of the motion, V = sqrt(v^2 + w^2); drag
//                      D = 0.5 rho V^2 C_D A opposes it
//  - thrust:           in that plane T_l = (D v / V, m g + D w / V) balances weight and drag; the
//                      centripetal force m v^2 |kappa| is horizontal and perpendicular to it, so
//                      T = sqrt(|T_l|^2 + (m v^2 |kappa|)^2)
//  - flows:            through the disk, the airspeed's component along T_l,
//                      u_t = (D V + m g w) / |T_l| (positive: air from above); in the disk plane
//                      u_p = v m g / |T_l|. At w = 0 these are v sin(alpha) and v cos(alpha); the
//                      bank's sideways tilt of the disk is left out, as the level model leaves
//                      it out (it would make w -> 0 differ from the level model in turns)
//  - induced velocity: T = 2 rho A_rotor v_i sqrt(u_p^2 + (u_t + v_i)^2), the largest root (the
//                      branch that hover and level flight are on, continuous as w falls from 0;
//                      where it ends, at a fold in steep fast descent, u_t + v_i < 0 and the
//                      floor below already holds on both sides, so P stays continuous)
//  - power:            P = max(T (u_t + v_i) / eta, kDescentPowerFloor * P_hover)
//  - turning energy:   e_v = m v^2 (u_t + v_i) sin(beta), beta as in level flight; (u_t + v_i) is
//                      P eta / T where the floor holds, so E_n stays > 0
//  - flight energy:    P * length / v; a heading jump is a turn at the maximum bank angle's
//                      curvature at the same climb rate (the step climbs throughout), adding
//                      P(v, kappa_b, w) - P(v, 0, w) over its duration
// Momentum theory fails in the vortex-ring state (descent at about 0.25-2 hover induced velocities
// with little forward speed: the rotor re-ingests its own wake, and measured power stays near hover
// power and fluctuates). The largest root extends the normal working state into it, which gives a
// smooth power that falls below hover power there (about 0.6 P_hover at w = -v_h) and so
// underestimates it; the presets' descent limits stay below v_h (about 5.6 m/s for both). In fast
// descent at speed the ideal power drops to zero and below (the rotor would windmill); the floor
// holds it there.
//
// Only the standard library and energy.hpp are used, so the model can be tested in isolation.

#include "e2coop/energy.hpp"

#include "e2coop/vector_path.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace e2coop {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Lower bound of the power in descent, as a fraction of hover power: 0.2. ESTIMATE. Momentum theory
// leaves out the blades' profile drag and the drive's no-load losses, which do not vanish when the
// ideal power does (the propellers keep turning near hover speed); profile power alone is commonly
// a third or more of hover power for small rotors, so 0.2 is a low bound. It holds only in
// descent: level flight needs 0.64-0.75 P_hover even at its minimum-power speed (presets, tests).
constexpr double kDescentPowerFloor = 0.2;

/// Total disk area (m^2) of `rotors` rotors of diameter `diameter_m`: n * pi * r^2.
double diskArea(int rotors, double diameter_m) {
  const double r = 0.5 * diameter_m;
  return static_cast<double>(rotors) * kPi * r * r;
}

double degToRad(double deg) {
  return deg * kPi / 180.0;
}

std::vector<VehicleParams> makePresets() {
  std::vector<VehicleParams> presets;

  // --- Consumer quadcopter, DJI Phantom 4 Pro class ---------------------------------------------
  {
    VehicleParams p;
    p.name = "quad_consumer";
    // 1.388 kg take-off weight (battery and propellers included): DJI Phantom 4 Pro spec sheet.
    p.mass = 1.388;
    // 4 rotors, 9.4 in (0.239 m) propellers (DJI 9450S, spec sheet): 4 * pi * 0.1194^2 = 0.179 m^2.
    p.rotor_disk_area = diskArea(4, 9.4 * 0.0254);
    // C_D = 1.0: ESTIMATE. Bluff multirotor bodies are reported around 1.0-1.5 in the literature
    // (e.g. Stolaroff et al., Nature Communications 9:409, 2018, use C_D of order 1 for the body);
    // the paper (eq. 13) only says C_D is determined empirically.
    p.drag_coefficient = 1.0;
    // 0.03 m^2: ESTIMATE of the projected frontal area of a Phantom-class body (shell about
    // 0.25 m wide by 0.12 m high, plus arms, gimbal and landing gear; 350 mm diagonal).
    p.frontal_area = 0.03;
    // eta = 0.7: ESTIMATE, the middle of the 0.6-0.8 overall propulsion efficiency commonly assumed
    // for small electric multirotors (motor, ESC and propeller losses over ideal momentum theory).
    // Cross-check: this gives about 108 W at hover, while the spec sheet's 89.2 Wh battery and
    // ~30 min endurance imply roughly 150-180 W drawn, so eta = 0.7 is optimistic (an eta near
    // 0.45-0.5 would match the endurance); it only scales the flight energy, not its ranking.
    p.efficiency = 0.7;
    // 35 deg: DJI Phantom 4 Pro spec sheet, max tilt angle in A-mode (P-mode 25, S-mode 42 deg).
    p.max_bank_deg = 35.0;
    // 5 m/s: DJI Phantom 4 Pro spec sheet, max ascent speed in P-mode, the normal mode (S-mode 6).
    p.max_climb_rate = 5.0;
    // 3 m/s: DJI Phantom 4 Pro spec sheet, max descent speed in P-mode (S-mode 4).
    p.max_descent_rate = 3.0;
    // 2.5 m/s^2: ESTIMATE. DJI gives no vertical acceleration; 2.5 m/s^2 is ArduCopter's default
    // PILOT_ACCEL_Z (250 cm/s^2), a common flight-controller limit for smooth altitude changes (the
    // thrust margin of a camera quad would allow more); it reaches 5 m/s in 2 s.
    p.max_vertical_accel = 2.5;
    // 1.225 kg/m^3: ICAO standard atmosphere at sea level, 15 degC.
    p.air_density = 1.225;
    p.source =
        "mass 1.388 kg, 4 x 9.4 in rotors, 35 deg max tilt, 5 m/s ascent, 3 m/s descent (P-mode): "
        "DJI Phantom 4 Pro spec sheet; C_D 1.0, frontal area 0.03 m^2, efficiency 0.7: estimates "
        "from typical multirotor literature values (e.g. Stolaroff et al. 2018); vertical "
        "acceleration 2.5 m/s^2: estimate (ArduCopter's default); air density: ISA sea level";
    presets.push_back(std::move(p));
  }

  // --- Industrial quadcopter, DJI Matrice 300 RTK class -----------------------------------------
  {
    VehicleParams p;
    p.name = "quad_industrial";
    // 7.1 kg: DJI Matrice 300 RTK spec sheet take-off weight 6.3 kg (with two TB60 batteries) plus
    // a Zenmuse H20T-class payload (about 0.83 kg, Zenmuse H20 series spec sheet); below the spec
    // sheet's 9 kg maximum take-off weight.
    p.mass = 7.1;
    // 4 rotors, 21 in (0.533 m) propellers (DJI 2110 propellers, spec sheet):
    // 4 * pi * 0.2667^2 = 0.894 m^2.
    p.rotor_disk_area = diskArea(4, 21.0 * 0.0254);
    // C_D = 1.0: ESTIMATE, same literature range as above (1.0-1.5 for bluff multirotor bodies).
    p.drag_coefficient = 1.0;
    // 0.1 m^2: ESTIMATE of the projected frontal area (body about 0.35 m x 0.2 m, plus arms,
    // landing gear, payload and the 430 mm spec-sheet height of the unfolded airframe).
    p.frontal_area = 0.1;
    // eta = 0.7: ESTIMATE, as for the consumer preset. Cross-check: about 560 W at hover here,
    // against roughly 600 W implied by the spec sheet (2 x 274 Wh TB60, ~55 min without payload
    // at 6.3 kg), so again slightly optimistic.
    p.efficiency = 0.7;
    // 30 deg: DJI Matrice 300 RTK spec sheet, max tilt angle in P-mode (25 deg with vision on).
    p.max_bank_deg = 30.0;
    // 5 m/s: DJI Matrice 300 RTK spec sheet, max ascent speed in P-mode, the normal mode (S: 6).
    p.max_climb_rate = 5.0;
    // 3 m/s: DJI Matrice 300 RTK spec sheet, max vertical descent speed in P-mode (S-mode 5).
    p.max_descent_rate = 3.0;
    // 2 m/s^2: ESTIMATE, below the consumer preset's 2.5: DJI gives no figure, and a 7 kg vehicle
    // on 21 in propellers changes its rotor speed (hence thrust) more slowly; 5 m/s in 2.5 s.
    p.max_vertical_accel = 2.0;
    // 1.225 kg/m^3: ICAO standard atmosphere at sea level, 15 degC.
    p.air_density = 1.225;
    p.source =
        "mass 6.3 kg take-off (9 kg max) + ~0.83 kg payload, 4 x 21 in rotors, 30 deg max tilt, "
        "5 m/s ascent, 3 m/s vertical descent (P-mode): DJI Matrice 300 RTK spec sheet; C_D 1.0, "
        "frontal area 0.1 m^2, efficiency 0.7: estimates from typical multirotor literature values "
        "(e.g. Stolaroff et al. 2018); vertical acceleration 2 m/s^2: estimate; air density: ISA "
        "sea level";
    presets.push_back(std::move(p));
  }

  return presets;
}

/// Throws std::invalid_argument naming `field` unless `ok`.
void require(bool ok, const std::string& vehicle, const char* field, const char* expected) {
  if (!ok) {
    throw std::invalid_argument("vehicle '" + vehicle + "': " + field + " must be " + expected);
  }
}

}  // namespace

const std::vector<VehicleParams>& vehiclePresets() {
  static const std::vector<VehicleParams> presets = makePresets();
  return presets;
}

const VehicleParams& vehiclePreset(const std::string& name) {
  const auto& presets = vehiclePresets();
  for (const auto& p : presets) {
    if (p.name == name) return p;
  }
  std::string valid;
  for (const auto& p : presets) {
    if (!valid.empty()) valid += ", ";
    valid += p.name;
  }
  throw std::invalid_argument("unknown vehicle preset '" + name + "'; valid presets: " + valid);
}

EnergyModel::EnergyModel(VehicleParams vehicle) : vehicle_(std::move(vehicle)) {
  const VehicleParams& v = vehicle_;
  // Each check is phrased as "value is in range", which is false for NaN, so NaN is rejected too.
  require(v.mass > 0.0 && std::isfinite(v.mass), v.name, "mass", "> 0 (kg)");
  require(v.rotor_disk_area > 0.0 && std::isfinite(v.rotor_disk_area), v.name, "rotor_disk_area",
          "> 0 (m^2)");
  require(v.drag_coefficient >= 0.0 && std::isfinite(v.drag_coefficient), v.name,
          "drag_coefficient", ">= 0");
  require(v.frontal_area > 0.0 && std::isfinite(v.frontal_area), v.name, "frontal_area",
          "> 0 (m^2)");
  require(v.efficiency > 0.0 && v.efficiency <= 1.0, v.name, "efficiency", "in (0, 1]");
  require(v.max_bank_deg > 0.0 && v.max_bank_deg < 90.0, v.name, "max_bank_deg",
          "in (0, 90) degrees");
  require(v.air_density > 0.0 && std::isfinite(v.air_density), v.name, "air_density",
          "> 0 (kg/m^3)");
  require(v.max_climb_rate > 0.0 && std::isfinite(v.max_climb_rate), v.name, "max_climb_rate",
          "> 0 (m/s)");
  require(v.max_descent_rate > 0.0 && std::isfinite(v.max_descent_rate), v.name, "max_descent_rate",
          "> 0 (m/s, a positive number)");
  require(v.max_vertical_accel > 0.0 && std::isfinite(v.max_vertical_accel), v.name,
          "max_vertical_accel", "> 0 (m/s^2)");
}

namespace {
/// Drag force (N) at `speed` in still air, eq. 13.
double dragForce(const VehicleParams& p, double speed) {
  return 0.5 * p.air_density * speed * speed * p.drag_coefficient * p.frontal_area;
}
}  // namespace

double EnergyModel::pitch(double speed) const {
  // The thrust tilts forward until its horizontal part balances drag: tan(alpha) = D / (m g).
  return std::atan2(dragForce(vehicle_, speed), vehicle_.mass * kGravity);
}

double EnergyModel::bank(double speed, double curvature) const {
  // Coordinated level turn: horizontal thrust m v^2 |kappa| against vertical m g.
  return std::atan(speed * speed * std::fabs(curvature) / kGravity);
}

double EnergyModel::thrust(double speed, double curvature) const {
  const double weight = vehicle_.mass * kGravity;
  const double drag = dragForce(vehicle_, speed);
  const double centripetal = vehicle_.mass * speed * speed * std::fabs(curvature);
  return std::sqrt(weight * weight + drag * drag + centripetal * centripetal);
}

double EnergyModel::inducedVelocity(double thrust_n, double speed, double alpha) const {
  // The flow components parallel to and through the rotor disk.
  return inducedVelocityOfFlow(thrust_n, speed * std::cos(alpha), speed * std::sin(alpha));
}

double EnergyModel::inducedVelocityOfFlow(double thrust_n, double vc, double vs) const {
  if (!(thrust_n > 0.0)) return 0.0;  // no thrust, no induced flow
  const double k = 2.0 * vehicle_.air_density * vehicle_.rotor_disk_area;

  // f(x) = k x sqrt(vc^2 + (vs + x)^2) - T. For vs >= 0, f is increasing and convex on x >= 0, and
  // the hover value sqrt(T / k) satisfies f >= 0, so Newton's method from there descends
  // monotonically onto the root without overshooting. The positivity safeguard and the iteration
  // bound only matter for unusual inputs (e.g. a negative alpha passed by a caller).
  double x = std::sqrt(thrust_n / k);
  constexpr int kMaxIterations = 50;
  for (int i = 0; i < kMaxIterations; ++i) {
    const double u = vs + x;
    const double root = std::sqrt(vc * vc + u * u);
    const double f = k * x * root - thrust_n;
    const double df = k * (root + (root > 0.0 ? x * u / root : 0.0));
    if (!(df > 0.0)) break;
    double next = x - f / df;
    if (!(next > 0.0)) next = 0.5 * x;  // stay strictly positive (v_i > 0 whenever T > 0)
    const double change = std::fabs(next - x);
    x = next;
    if (change <= 1e-14 * x) break;  // converged to near machine precision
  }
  return x;
}

namespace {

/// Four Newton solves of inducedVelocityOfFlow side by side: each lane does what the scalar loop
/// does (the same operations in the same order, the same safeguards and stopping tests), a lane
/// that has stopped keeps its value, and the loop ends when every lane has stopped. Branch-free
/// inside; inlined into one function per vector path. GCC 12 does not vectorise the loop (its trip
/// count is the slowest lane's): it interleaves the lanes' scalar code, which hides the sqrt and
/// division latencies of the three solves a new speed needs.
constexpr int kThrustLanes = 4;

inline __attribute__((always_inline)) void newtonLanes(double k, const double* thrusts, double vc,
                                                       double vs, double* out) {
  // Lane masks as 64-bit integers (all ones: still stepping), the width of the doubles beside them
  // (the set-up loop vectorises with them; bools did not).
  double x[kThrustLanes];
  std::int64_t active[kThrustLanes];
  for (int l = 0; l < kThrustLanes; ++l) {
    active[l] = thrusts[l] > 0.0 ? -1 : 0;  // no thrust, no induced flow
    x[l] = std::sqrt(thrusts[l] / k);
    x[l] = active[l] != 0 ? x[l] : 0.0;
  }
  constexpr int kMaxIterations = 50;
  for (int i = 0; i < kMaxIterations; ++i) {
    std::int64_t any = 0;
    for (int l = 0; l < kThrustLanes; ++l) {
      const double u = vs + x[l];
      const double root = std::sqrt(vc * vc + u * u);
      const double f = k * x[l] * root - thrusts[l];
      const double slope = x[l] * u / root;  // used only where root > 0
      const double df = k * (root + (root > 0.0 ? slope : 0.0));
      const std::int64_t steps = active[l] & (df > 0.0 ? -1 : 0);
      double next = x[l] - f / df;
      next = next > 0.0 ? next : 0.5 * x[l];
      const double change = std::fabs(next - x[l]);
      x[l] = steps != 0 ? next : x[l];
      active[l] = steps & (change <= 1e-14 * next ? 0 : -1);
      any |= active[l];
    }
    if (any == 0) break;
  }
  for (int l = 0; l < kThrustLanes; ++l) out[l] = x[l];
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) void newtonLanesAvx2(double k, const double* thrusts, double vc,
                                                     double vs, double* out) {
  newtonLanes(k, thrusts, vc, vs, out);
}
#endif

}  // namespace

void EnergyModel::inducedVelocitiesOfFlow(int count, const double* thrusts, double vc, double vs,
                                          double* velocities) const {
  if (count < 0 || count > kThrustLanes)
    throw std::invalid_argument("EnergyModel::inducedVelocitiesOfFlow: count must be in [0, 4]");
  double lanes[kThrustLanes] = {0.0, 0.0, 0.0, 0.0};  // idle lanes: no thrust
  for (int l = 0; l < count; ++l) lanes[l] = thrusts[l];
  double out[kThrustLanes];
  const double k = 2.0 * vehicle_.air_density * vehicle_.rotor_disk_area;
#if defined(__x86_64__) && defined(__GNUC__)
  if (vectorPath() == VectorPath::Avx2)
    newtonLanesAvx2(k, lanes, vc, vs, out);
  else
#endif
    newtonLanes(k, lanes, vc, vs, out);
  for (int l = 0; l < count; ++l) velocities[l] = out[l];
}

EnergyModel::SpeedPowers EnergyModel::speedPowers(double speed, double curvature,
                                                  double& arc_power) const {
  // speedPowers(speed) and power(curvature, it), their three thrusts solved as lanes.
  SpeedPowers p = speedParts(speed);
  p.kappa_b = kGravity * std::tan(degToRad(vehicle_.max_bank_deg)) / (speed * speed);
  const double m = vehicle_.mass;
  double thrusts[3];
  const double curvatures[3] = {0.0, p.kappa_b, curvature};
  for (int l = 0; l < 3; ++l) {
    const double centripetal = m * p.speed * p.speed * std::fabs(curvatures[l]);
    thrusts[l] = std::sqrt(p.weight_drag2 + centripetal * centripetal);
  }
  double vi[3];
  inducedVelocitiesOfFlow(3, thrusts, p.parallel_flow, p.through_flow, vi);
  double powers[3];
  for (int l = 0; l < 3; ++l)
    powers[l] = thrusts[l] * (p.through_flow + vi[l]) / vehicle_.efficiency;
  p.straight = powers[0];
  p.jump = powers[1];
  arc_power = powers[2];
  return p;
}

double EnergyModel::power(double speed, double curvature) const {
  return power(curvature, speedParts(speed));
}

namespace {

/// The arguments of EnergyModel::step; true for a hovering step (speed 0, length 0: no energy).
bool checkStep(double speed, double curvature, double length, double heading_jump) {
  if (!(speed >= 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("EnergyModel::step: speed must be finite and >= 0 (m/s)");
  }
  if (!(length >= 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("EnergyModel::step: length must be finite and >= 0 (m)");
  }
  if (!std::isfinite(curvature) || !std::isfinite(heading_jump)) {
    throw std::invalid_argument("EnergyModel::step: curvature and heading_jump must be finite");
  }
  if (speed > 0.0) return false;
  // Hovering: a vehicle at rest cannot cover distance; yawing in place takes no centripetal force
  // (and the jump term vanishes as v -> 0), so a zero-length step costs nothing here.
  if (length > 0.0) {
    throw std::invalid_argument("EnergyModel::step: a step of positive length needs speed > 0");
  }
  return true;
}

}  // namespace

double EnergyModel::stepFlight(double speed, double curvature, double length, double heading_jump,
                               double straight_power) const {
  if (checkStep(speed, curvature, length, heading_jump)) return 0.0;
  // Steady power over the arc's duration, plus the kink flown as a turn at the maximum bank angle,
  // kappa_b = g tan(max_bank) / v^2, lasting t_j = |jump| / (kappa_b v). Only the power above
  // straight flight is added, since the planner's arc lengths already account for the time spent
  // moving forward.
  const double abs_jump = std::fabs(heading_jump);
  double flight = power(speed, curvature) * (length / speed);
  if (abs_jump > 0.0) {
    const double kappa_b = kGravity * std::tan(degToRad(vehicle_.max_bank_deg)) / (speed * speed);
    const double t_jump = abs_jump / (kappa_b * speed);
    flight += (power(speed, kappa_b) - straight_power) * t_jump;
  }
  return flight;
}

EnergyModel::SpeedPowers EnergyModel::speedParts(double speed) const {
  SpeedPowers p;
  p.speed = speed;
  // thrust() sums weight^2 + drag^2 first; the flow's components as inducedVelocity() takes them.
  const double weight = vehicle_.mass * kGravity;
  const double drag = dragForce(vehicle_, speed);
  p.weight_drag2 = weight * weight + drag * drag;
  const double alpha = pitch(speed);
  p.parallel_flow = speed * std::cos(alpha);
  p.through_flow = speed * std::sin(alpha);
  return p;
}

EnergyModel::SpeedPowers EnergyModel::speedPowers(double speed) const {
  // The speed-only parts made once for the three powers at this speed.
  SpeedPowers p = speedParts(speed);
  p.straight = power(0.0, p);
  p.kappa_b = kGravity * std::tan(degToRad(vehicle_.max_bank_deg)) / (speed * speed);
  p.jump = power(p.kappa_b, p);
  return p;
}

double EnergyModel::power(double curvature, const SpeedPowers& at) const {
  // Only at's speed-only parts (speedParts) are read.
  const double centripetal = vehicle_.mass * at.speed * at.speed * std::fabs(curvature);
  const double t = std::sqrt(at.weight_drag2 + centripetal * centripetal);
  const double vi = inducedVelocityOfFlow(t, at.parallel_flow, at.through_flow);
  return t * (at.through_flow + vi) / vehicle_.efficiency;
}

double EnergyModel::stepFlight(double speed, double curvature, double length, double heading_jump,
                               const SpeedPowers& at_speed) const {
  if (checkStep(speed, curvature, length, heading_jump)) return 0.0;
  // As stepFlight above, its two speed-only powers and the speed-only parts of the arc's power
  // given.
  return stepFlight(speed, curvature, length, heading_jump, at_speed, power(curvature, at_speed));
}

double EnergyModel::stepFlight(double speed, double curvature, double length, double heading_jump,
                               const SpeedPowers& at_speed, double arc_power) const {
  if (checkStep(speed, curvature, length, heading_jump)) return 0.0;
  const double abs_jump = std::fabs(heading_jump);
  double flight = arc_power * (length / speed);
  if (abs_jump > 0.0) {
    const double t_jump = abs_jump / (at_speed.kappa_b * speed);
    flight += (at_speed.jump - at_speed.straight) * t_jump;
  }
  return flight;
}

StepEnergy EnergyModel::step(double speed, double curvature, double length,
                             double heading_jump) const {
  StepEnergy e;
  if (checkStep(speed, curvature, length, heading_jump)) return e;

  const double m = vehicle_.mass;
  const double alpha = pitch(speed);
  const double through = speed * std::sin(alpha);  // v sin(alpha), flow through the disk
  const double abs_kappa = std::fabs(curvature);
  const double abs_jump = std::fabs(heading_jump);

  // Turning energy E_n: e_v * heading change / v, e_v = m v^2 (v sin(alpha) + v_i) sin(beta).
  // The arc uses v_i at the arc's own thrust and sin(beta) of its bank; the heading jump is the
  // infinite-curvature limit, sin(beta) = 1, with v_i at the straight-flight thrust.
  {
    const double vi_arc = inducedVelocity(thrust(speed, curvature), speed, alpha);
    const double ev_arc = m * speed * speed * (through + vi_arc) * std::sin(bank(speed, curvature));
    const double vi_straight = inducedVelocity(thrust(speed, 0.0), speed, alpha);
    const double ev_jump = m * speed * speed * (through + vi_straight);  // sin(90 deg) = 1
    e.turning = ev_arc * abs_kappa * length / speed + ev_jump * abs_jump / speed;
  }

  e.flight = stepFlight(speed, curvature, length, heading_jump,
                        abs_jump > 0.0 ? power(speed, 0.0) : 0.0);
  return e;
}

namespace {

/// The largest root v_i of T = k v_i sqrt(parallel^2 + (through + v_i)^2), k = 2 rho A_rotor, for
/// any sign of `through` (inducedVelocityOfFlow assumes through >= 0). With g(x) =
/// x sqrt(parallel^2 + (through + x)^2), g(x)^2 is a quartic whose derivative has the factor
/// parallel^2 + (d - x)(d - 2x), d = -through: for d^2 > 8 parallel^2 (steep descent, little
/// forward speed) g has a local maximum and minimum at (3d -+ sqrt(d^2 - 8 parallel^2)) / 4 and is
/// monotone elsewhere; otherwise g increases on x >= 0. So the largest root sits in a bracket
/// [lo, hi] on which g increases: beyond the local minimum if g there is below T / k, else below
/// the local maximum. Newton's method from hi, kept inside the bracket by bisection, converges
/// onto it.
double largestInducedVelocity(double k, double thrust_n, double parallel, double through) {
  if (!(thrust_n > 0.0)) return 0.0;  // no thrust, no induced flow
  const double c = thrust_n / k;
  const double s = std::sqrt(c);  // hover induced velocity at this thrust
  const auto g = [parallel, through](double x) {
    const double u = through + x;
    return x * std::sqrt(parallel * parallel + u * u);
  };
  double lo = 0.0;
  double hi = s;  // through >= 0: g(s) >= s * s = c
  if (through < 0.0) {
    const double d = -through;
    hi = d + s;  // g(d + s) >= (d + s) s >= c
    const double disc = d * d - 8.0 * parallel * parallel;
    if (disc > 0.0) {
      const double r = std::sqrt(disc);
      const double x_max = 0.25 * (3.0 * d - r);
      const double x_min = 0.25 * (3.0 * d + r);
      if (g(x_min) < c)
        lo = x_min;
      else
        hi = x_max;
    }
  }
  double x = hi;
  constexpr int kMaxIterations = 100;
  for (int i = 0; i < kMaxIterations; ++i) {
    const double u = through + x;
    const double root = std::sqrt(parallel * parallel + u * u);
    const double f = k * x * root - thrust_n;
    if (f > 0.0)
      hi = x;
    else if (f < 0.0)
      lo = x;
    else
      break;
    const double df = k * (root + (root > 0.0 ? x * u / root : 0.0));
    double next = x - f / df;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // also df <= 0 or NaN
    const double change = std::fabs(next - x);
    x = next;
    if (change <= 1e-14 * x) break;  // converged to near machine precision
  }
  return x;
}

/// Steady flight at horizontal speed `speed`, curvature `curvature`, climb rate `climb_rate`.
struct ClimbFlight {
  double thrust = 0.0;  ///< N
  double flow = 0.0;    ///< m/s, through + v_i; P eta / T where the floor holds
  double power = 0.0;   ///< W
};

ClimbFlight climbFlight(const VehicleParams& p, double speed, double curvature, double climb_rate) {
  const double weight = p.mass * EnergyModel::kGravity;
  const double k = 2.0 * p.air_density * p.rotor_disk_area;
  const double floor = kDescentPowerFloor * weight * std::sqrt(weight / k) / p.efficiency;
  // Drag D = kd V^2 along -(v, w): the thrust's part in the plane of motion is
  // D (v, w) / V + (0, m g).
  const double kd = 0.5 * p.air_density * p.drag_coefficient * p.frontal_area;
  const double airspeed = std::sqrt(speed * speed + climb_rate * climb_rate);
  const double tx = kd * airspeed * speed;
  const double tz = weight + kd * airspeed * climb_rate;
  const double centripetal = p.mass * speed * speed * std::fabs(curvature);
  const double longitudinal2 = tx * tx + tz * tz;
  ClimbFlight f;
  f.thrust = std::sqrt(longitudinal2 + centripetal * centripetal);
  const double longitudinal = std::sqrt(longitudinal2);
  if (!(longitudinal > 0.0)) {
    // Axial descent at the speed where drag alone carries the weight: no thrust, the floor.
    // (Beyond that descent rate the thrust points below the horizon; the formulas carry on, finite
    // and continuous, though no vehicle flies there: 27-34 m/s down for the presets.)
    f.power = floor;
    f.flow = f.thrust > 0.0 ? floor * p.efficiency / f.thrust : 0.0;
    return f;
  }
  // (v, w) . T_l / |T_l| and the rest of the airspeed, in the disk plane.
  const double through = (kd * airspeed * airspeed * airspeed + weight * climb_rate) / longitudinal;
  const double parallel = speed * weight / longitudinal;
  f.flow = through + largestInducedVelocity(k, f.thrust, parallel, through);
  f.power = f.thrust * f.flow / p.efficiency;
  if (!(f.power >= floor)) {
    f.power = floor;
    f.flow = floor * p.efficiency / f.thrust;
  }
  return f;
}

/// The climb-specific arguments: a finite climb rate, a finite curvature and a finite speed >= 0.
void checkClimb(const char* who, double speed, double curvature, double climb_rate) {
  if (!std::isfinite(climb_rate)) {
    throw std::invalid_argument(std::string(who) + ": climb_rate must be finite (m/s)");
  }
  if (!(speed >= 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument(std::string(who) + ": speed must be finite and >= 0 (m/s)");
  }
  if (!std::isfinite(curvature)) {
    throw std::invalid_argument(std::string(who) + ": curvature must be finite");
  }
}

/// A climbing step's arguments (climb_rate != 0): those of a level step, and speed > 0.
void checkClimbStep(double speed, double curvature, double length, double heading_jump,
                    double climb_rate) {
  checkClimb("EnergyModel::step", speed, curvature, climb_rate);
  if (speed == 0.0) {
    throw std::invalid_argument(
        "EnergyModel::step: a climbing step needs speed > 0 (vertical flight in place has no "
        "duration here; its energy is power(0, 0, climb_rate) times the time)");
  }
  checkStep(speed, curvature, length, heading_jump);
}

/// Flight energy of a climbing step from its arc's and straight flight's powers at the climb rate
/// (speed > 0): as stepFlight's level code, the jump's turn flown at the same climb rate.
double climbStepFlight(const VehicleParams& p, double speed, double length, double heading_jump,
                       double climb_rate, double arc_power, double straight_power) {
  const double abs_jump = std::fabs(heading_jump);
  double flight = arc_power * (length / speed);
  if (abs_jump > 0.0) {
    const double kappa_b =
        EnergyModel::kGravity * std::tan(degToRad(p.max_bank_deg)) / (speed * speed);
    const double t_jump = abs_jump / (kappa_b * speed);
    flight += (climbFlight(p, speed, kappa_b, climb_rate).power - straight_power) * t_jump;
  }
  return flight;
}

}  // namespace

double EnergyModel::power(double speed, double curvature, double climb_rate) const {
  if (climb_rate == 0.0) return power(speed, curvature);  // the level code, to the bit
  checkClimb("EnergyModel::power", speed, curvature, climb_rate);
  return climbFlight(vehicle_, speed, curvature, climb_rate).power;
}

double EnergyModel::stepFlight(double speed, double curvature, double length, double heading_jump,
                               double straight_power, double climb_rate) const {
  if (climb_rate == 0.0) return stepFlight(speed, curvature, length, heading_jump, straight_power);
  checkClimbStep(speed, curvature, length, heading_jump, climb_rate);
  return climbStepFlight(vehicle_, speed, length, heading_jump, climb_rate,
                         climbFlight(vehicle_, speed, curvature, climb_rate).power, straight_power);
}

StepEnergy EnergyModel::step(double speed, double curvature, double length, double heading_jump,
                             double climb_rate) const {
  if (climb_rate == 0.0) return step(speed, curvature, length, heading_jump);
  checkClimbStep(speed, curvature, length, heading_jump, climb_rate);
  const ClimbFlight arc = climbFlight(vehicle_, speed, curvature, climb_rate);
  const ClimbFlight straight = climbFlight(vehicle_, speed, 0.0, climb_rate);
  StepEnergy e;
  // E_n as in level flight with the climbing flight's flow through the disk: the arc at its own
  // thrust and bank (beta of the horizontal turn), the jump with sin(beta) = 1 at straight thrust.
  const double m = vehicle_.mass;
  const double ev_arc = m * speed * speed * arc.flow * std::sin(bank(speed, curvature));
  const double ev_jump = m * speed * speed * straight.flow;
  e.turning =
      ev_arc * std::fabs(curvature) * length / speed + ev_jump * std::fabs(heading_jump) / speed;
  e.flight =
      climbStepFlight(vehicle_, speed, length, heading_jump, climb_rate, arc.power, straight.power);
  return e;
}

double EnergyModel::speedChange(double from, double to) const {
  if (!std::isfinite(from) || !std::isfinite(to) || from < 0.0 || to < 0.0) {
    throw std::invalid_argument("EnergyModel::speedChange: speeds must be finite and >= 0 (m/s)");
  }
  if (to <= from) return 0.0;
  return 0.5 * vehicle_.mass * (to * to - from * from) / vehicle_.efficiency;
}

}  // namespace e2coop
