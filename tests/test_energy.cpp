// Tests of the energy model (E2COOP-SPEC section 6). The reference numbers are worked out by hand
// in the comments for a made-up vehicle (not a preset), so the tests do not depend on preset
// tuning.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "e2coop/energy.hpp"
#include "e2coop/vector_path.hpp"

namespace {

using e2coop::EnergyModel;
using e2coop::StepEnergy;
using e2coop::VehicleParams;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = EnergyModel::kGravity;  // 9.81 m/s^2

// Made-up vehicle with round numbers:
//   m = 2 kg, A_rotor = 0.5 m^2, C_D = 1, A = 0.04 m^2, eta = 0.8, max bank 30 deg, rho = 1.2.
VehicleParams testVehicle() {
  VehicleParams p;
  p.name = "test_vehicle";
  p.mass = 2.0;
  p.rotor_disk_area = 0.5;
  p.drag_coefficient = 1.0;
  p.frontal_area = 0.04;
  p.efficiency = 0.8;
  p.max_bank_deg = 30.0;
  p.air_density = 1.2;
  p.source = "made up for the tests";
  return p;
}

// Relative residual of the momentum equation T = 2 rho A v_i sqrt((v cos a)^2 + (v sin a + v_i)^2).
double momentumResidual(const VehicleParams& p, double thrust, double speed, double alpha,
                        double vi) {
  const double vc = speed * std::cos(alpha);
  const double vs = speed * std::sin(alpha);
  const double rhs =
      2.0 * p.air_density * p.rotor_disk_area * vi * std::sqrt(vc * vc + (vs + vi) * (vs + vi));
  return std::fabs(rhs - thrust) / thrust;
}

// ---- hover -------------------------------------------------------------------------------------

TEST(EnergyModelTest, HoverThrustInducedVelocityAndPower) {
  const EnergyModel model(testVehicle());
  // No speed: no drag, no pitch.
  EXPECT_NEAR(model.pitch(0.0), 0.0, 1e-15);
  // T = m g = 2 * 9.81 = 19.62 N.
  EXPECT_NEAR(model.thrust(0.0, 0.0), 19.62, 1e-12);
  // v_i = sqrt(T / (2 rho A_rotor)) = sqrt(19.62 / (2 * 1.2 * 0.5)) = sqrt(16.35) = 4.0435133 m/s.
  EXPECT_NEAR(model.inducedVelocity(19.62, 0.0, 0.0), 4.0435133, 1e-6);
  // P = T v_i / eta = 19.62 * 4.0435133 / 0.8 = 99.167164 W.
  EXPECT_NEAR(model.power(0.0, 0.0), 99.167164, 1e-5);
  // At hover a curvature changes nothing: the centripetal force m v^2 kappa is zero.
  EXPECT_NEAR(model.power(0.0, 0.3), 99.167164, 1e-5);
}

// ---- level flight at 10 m/s --------------------------------------------------------------------

TEST(EnergyModelTest, LevelFlightAt10ms) {
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  const double v = 10.0;
  // D = 0.5 rho v^2 C_D A = 0.5 * 1.2 * 100 * 1 * 0.04 = 2.4 N.
  // alpha = atan(D / (m g)) = atan(2.4 / 19.62) = 0.12171946 rad.
  const double alpha = model.pitch(v);
  EXPECT_NEAR(alpha, 0.12171946, 1e-8);
  // T = sqrt((m g)^2 + D^2) = sqrt(384.9444 + 5.76) = sqrt(390.7044) = 19.766244 N.
  const double thrust = model.thrust(v, 0.0);
  EXPECT_NEAR(thrust, 19.766244, 1e-6);
  // v_i solves the momentum equation; forward flight lowers it well below the hover 4.04 m/s.
  // Solving by bisection by hand gives v_i = 1.5966788 m/s.
  const double vi = model.inducedVelocity(thrust, v, alpha);
  EXPECT_LT(momentumResidual(p, thrust, v, alpha, vi), 1e-12);
  EXPECT_NEAR(vi, 1.5966788, 1e-6);
  // P = T (v sin(alpha) + v_i) / eta, v sin(alpha) = 10 * 2.4 / 19.766244 = 1.2141913 m/s:
  // P = 19.766244 * (1.2141913 + 1.5966788) / 0.8 = 69.450427 W.
  EXPECT_NEAR(model.power(v, 0.0), thrust * (v * std::sin(alpha) + vi) / 0.8, 1e-9);
  EXPECT_NEAR(model.power(v, 0.0), 69.450427, 1e-5);
}

// ---- turning -----------------------------------------------------------------------------------

TEST(EnergyModelTest, TurningBankThrustAndPower) {
  const EnergyModel model(testVehicle());
  const double v = 10.0;
  // beta = atan(v^2 |kappa| / g) = atan(100 * 0.05 / 9.81) = atan(0.50968400) = 0.47136476 rad.
  EXPECT_NEAR(model.bank(v, 0.05), 0.47136476, 1e-8);
  EXPECT_NEAR(model.bank(v, -0.05), 0.47136476, 1e-8);
  EXPECT_NEAR(model.bank(v, 0.0), 0.0, 1e-15);
  // T = sqrt((m g)^2 + D^2 + (m v^2 kappa)^2) = sqrt(390.7044 + (2 * 100 * 0.05)^2)
  //   = sqrt(490.7044) = 22.151849 N.
  EXPECT_NEAR(model.thrust(v, 0.05), 22.151849, 1e-6);

  // Thrust and power grow strictly with |kappa| and do not depend on its sign.
  double previous_thrust = model.thrust(v, 0.0);
  double previous_power = model.power(v, 0.0);
  for (int i = 1; i <= 20; ++i) {
    const double kappa = 0.01 * i;
    const double t = model.thrust(v, kappa);
    const double pw = model.power(v, kappa);
    EXPECT_GT(t, previous_thrust) << "kappa " << kappa;
    EXPECT_GT(pw, previous_power) << "kappa " << kappa;
    EXPECT_DOUBLE_EQ(model.thrust(v, -kappa), t);
    EXPECT_DOUBLE_EQ(model.power(v, -kappa), pw);
    previous_thrust = t;
    previous_power = pw;
  }
}

// ---- turning energy of known arcs --------------------------------------------------------------

TEST(EnergyModelTest, TurningEnergyOfStraightArcIsZero) {
  const EnergyModel model(testVehicle());
  const StepEnergy e = model.step(10.0, 0.0, 50.0, 0.0);
  EXPECT_DOUBLE_EQ(e.turning, 0.0);
}

TEST(EnergyModelTest, TurningEnergyOfQuarterCircle) {
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  const double v = 10.0;
  const double kappa = 0.05;
  const double phi = kPi / 2.0;       // quarter turn
  const double length = phi / kappa;  // 31.415927 m of arc
  // e_v = m v^2 (v sin(alpha) + v_i) sin(beta), with v_i at the arc's thrust 22.151849 N.
  // sin(beta) = 0.509684 / sqrt(1 + 0.509684^2) = 0.45410264; v sin(alpha) = 1.2141913.
  const double vi_arc = model.inducedVelocity(model.thrust(v, kappa), v, model.pitch(v));
  EXPECT_NEAR(vi_arc, 1.7804797, 1e-6);  // momentum equation solved by hand (bisection)
  const double ev = 2.0 * 100.0 * (1.2141913 + vi_arc) * 0.45410264;
  EXPECT_NEAR(ev, 271.97760, 1e-3);  // = 200 * 2.9946710 * 0.45410264
  // E_n = e_v |phi| / v = 271.97760 * 1.5707963 / 10 = 42.722141 J.
  const StepEnergy e = model.step(v, kappa, length, 0.0);
  EXPECT_NEAR(e.turning, ev * phi / v, 1e-5);
  EXPECT_NEAR(e.turning, 42.722141, 1e-4);
  // A right turn of the same shape costs the same.
  EXPECT_NEAR(model.step(v, -kappa, length, 0.0).turning, e.turning, 1e-12);
}

TEST(EnergyModelTest, TurningEnergyOfHeadingJumpUsesUnitSinBeta) {
  const EnergyModel model(testVehicle());
  const double v = 10.0;
  const double jump = kPi / 4.0;
  // e_v(beta = 90 deg) = m v^2 (v sin(alpha) + v_i) with v_i at the straight thrust (1.5966788):
  // e_v = 200 * (1.2141913 + 1.5966788) = 562.17400; E_n = e_v |jump| / v
  //     = 562.17400 * 0.78539816 / 10 = 44.153042 J.
  const StepEnergy e = model.step(v, 0.0, 0.0, jump);
  EXPECT_NEAR(e.turning, 44.153042, 1e-4);
  EXPECT_NEAR(model.step(v, 0.0, 0.0, -jump).turning, e.turning, 1e-12);
  // A jump on top of an arc adds to the arc's own turning energy.
  const double arc_only = model.step(v, 0.05, 20.0, 0.0).turning;
  EXPECT_NEAR(model.step(v, 0.05, 20.0, jump).turning, arc_only + 44.153042, 1e-4);
}

TEST(EnergyModelTest, DoublingArcAngleDoublesTurningEnergy) {
  const EnergyModel model(testVehicle());
  const double v = 8.0;
  const double kappa = 0.1;
  const double once = model.step(v, kappa, 0.5 / kappa, 0.0).turning;   // 0.5 rad of turn
  const double twice = model.step(v, kappa, 1.0 / kappa, 0.0).turning;  // 1.0 rad of turn
  EXPECT_GT(once, 0.0);
  EXPECT_NEAR(twice, 2.0 * once, 1e-9 * twice);
}

// ---- flight energy -----------------------------------------------------------------------------

TEST(EnergyModelTest, FlightEnergyOfStraightStep) {
  const EnergyModel model(testVehicle());
  // E = P L / v = 69.450427 * 50 / 10 = 347.25214 J.
  const StepEnergy e = model.step(10.0, 0.0, 50.0, 0.0);
  EXPECT_NEAR(e.flight, model.power(10.0, 0.0) * 50.0 / 10.0, 1e-9);
  EXPECT_NEAR(e.flight, 347.25214, 1e-4);
}

TEST(EnergyModelTest, KinkMakesFlightEnergyStrictlyLarger) {
  const EnergyModel model(testVehicle());
  const double v = 10.0;
  const double jump = kPi / 4.0;
  const double smooth = model.step(v, 0.0, 50.0, 0.0).flight;
  const double kinked = model.step(v, 0.0, 50.0, jump).flight;
  EXPECT_GT(kinked, smooth);
  // The kink is a turn at the 30 deg maximum bank: kappa_b = g tan(30 deg) / v^2
  //   = 9.81 * 0.57735027 / 100 = 0.056638061 1/m, lasting t_j = |jump| / (kappa_b v)
  //   = 0.78539816 / 0.56638061 = 1.3866968 s. The excess power there is
  //   P(v, kappa_b) - P(v, 0) = 86.652652 - 69.450427 = 17.202225 W, so the excess energy is
  //   17.202225 * 1.3866968 = 23.854269 J.
  EXPECT_NEAR(kinked - smooth, 23.854269, 1e-4);
  EXPECT_GT(model.step(v, 0.0, 50.0, -jump).flight, smooth);
}

TEST(EnergyModelTest, HoveringZeroLengthStepIsFree) {
  const EnergyModel model(testVehicle());
  const StepEnergy e = model.step(0.0, 0.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(e.turning, 0.0);
  EXPECT_DOUBLE_EQ(e.flight, 0.0);
  // Covering distance at zero speed is not a steady flight.
  EXPECT_THROW(model.step(0.0, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(model.step(-1.0, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(model.step(5.0, 0.0, -1.0, 0.0), std::invalid_argument);
}

// ---- presets and validation --------------------------------------------------------------------

TEST(EnergyPresetTest, BothPresetsExistWithPlausibleMasses) {
  const VehicleParams& consumer = e2coop::vehiclePreset("quad_consumer");
  EXPECT_GE(consumer.mass, 1.2);
  EXPECT_LE(consumer.mass, 1.6);
  EXPECT_FALSE(consumer.source.empty());
  const VehicleParams& industrial = e2coop::vehiclePreset("quad_industrial");
  EXPECT_GE(industrial.mass, 6.0);
  EXPECT_LE(industrial.mass, 9.0);
  EXPECT_FALSE(industrial.source.empty());
  EXPECT_GE(e2coop::vehiclePresets().size(), 2u);
  // Every preset passes the model's validation and gives a finite positive power.
  for (const VehicleParams& p : e2coop::vehiclePresets()) {
    const EnergyModel model(p);
    EXPECT_GT(model.power(0.0, 0.0), 0.0) << p.name;
    EXPECT_TRUE(std::isfinite(model.power(10.0, 0.0))) << p.name;
  }
}

TEST(EnergyPresetTest, UnknownPresetThrowsListingValidNames) {
  try {
    e2coop::vehiclePreset("hexa_imaginary");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("hexa_imaginary"), std::string::npos) << message;
    EXPECT_NE(message.find("quad_consumer"), std::string::npos) << message;
    EXPECT_NE(message.find("quad_industrial"), std::string::npos) << message;
  }
}

/// The model refuses `p`, naming `field`.
void expectRejected(const VehicleParams& p, const std::string& field) {
  try {
    const EnergyModel model(p);
    ADD_FAILURE() << "expected std::invalid_argument for " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(EnergyModelTest, ConstructorRejectsInvalidParametersNamingTheField) {
  VehicleParams p = testVehicle();
  p.mass = 0.0;
  expectRejected(p, "mass");
  p = testVehicle();
  p.rotor_disk_area = -1.0;
  expectRejected(p, "rotor_disk_area");
  p = testVehicle();
  p.frontal_area = 0.0;
  expectRejected(p, "frontal_area");
  p = testVehicle();
  p.efficiency = 1.5;
  expectRejected(p, "efficiency");
  p.efficiency = 0.0;
  expectRejected(p, "efficiency");
  p = testVehicle();
  p.max_bank_deg = 90.0;
  expectRejected(p, "max_bank_deg");
  p.max_bank_deg = 0.0;
  expectRejected(p, "max_bank_deg");
  p = testVehicle();
  p.air_density = 0.0;
  expectRejected(p, "air_density");
  p = testVehicle();
  p.mass = std::nan("");
  expectRejected(p, "mass");
}

// ---- induced velocity convergence --------------------------------------------------------------

TEST(EnergyModelTest, InducedVelocityConvergesOverSpeedAndThrustGrid) {
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  const double weight = p.mass * kG;
  for (int s = 0; s <= 40; ++s) {
    const double speed = 0.5 * s;  // 0 .. 20 m/s
    const double alpha = model.pitch(speed);
    for (int t = 1; t <= 30; ++t) {
      const double thrust = 0.1 * t * weight;  // 0.1 .. 3 times the weight
      const double vi = model.inducedVelocity(thrust, speed, alpha);
      ASSERT_GT(vi, 0.0) << "speed " << speed << " thrust " << thrust;
      EXPECT_LT(momentumResidual(p, thrust, speed, alpha, vi), 1e-9)
          << "speed " << speed << " thrust " << thrust;
    }
  }
  // Zero thrust induces no flow.
  EXPECT_DOUBLE_EQ(model.inducedVelocity(0.0, 5.0, 0.1), 0.0);
}

TEST(EnergyModelTest, SpeedingUpCostsItsKineticEnergyBrakingRecoversNothing) {
  const e2coop::EnergyModel model(e2coop::vehiclePreset("quad_industrial"));
  const e2coop::VehicleParams& v = model.vehicle();
  EXPECT_NEAR(model.speedChange(8.0, 10.0), 0.5 * v.mass * (100.0 - 64.0) / v.efficiency, 1e-9);
  EXPECT_EQ(model.speedChange(10.0, 8.0), 0.0);
  EXPECT_EQ(model.speedChange(10.0, 10.0), 0.0);
  EXPECT_THROW(model.speedChange(-1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(model.speedChange(1.0, std::nan("")), std::invalid_argument);
}


TEST(EnergyModelTest, StepFlightIsTheStepsFlightEnergyToTheBit) {
  const EnergyModel model(testVehicle());
  for (double v : {0.5, 3.0, 7.5, 10.0, 14.0})
    for (double kappa : {0.0, 0.01, -0.05, 0.3})
      for (double jump : {0.0, 0.1, -0.7, 2.5}) {
        const double length = v * 0.2;
        const double flight = model.step(v, kappa, length, jump).flight;
        EXPECT_EQ(model.stepFlight(v, kappa, length, jump, model.power(v, 0.0)), flight)
            << v << " " << kappa << " " << jump;
        // The powers at the speed made once (a memo's) give the same value.
        const EnergyModel::SpeedPowers at = model.speedPowers(v);
        EXPECT_EQ(model.stepFlight(v, kappa, length, jump, at), flight)
            << v << " " << kappa << " " << jump;
        EXPECT_EQ(at.straight, model.power(v, 0.0)) << v;
        EXPECT_EQ(at.jump, model.power(v, at.kappa_b)) << v;
      }
  // And at speeds and curvatures off any grid, as the PSO draws them.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> speed(0.1, 20.0), curvature(-0.5, 0.5), jump(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double v = speed(rng), kappa = curvature(rng), j = jump(rng);
    EXPECT_EQ(model.stepFlight(v, kappa, v * 0.2, j, model.speedPowers(v)),
              model.step(v, kappa, v * 0.2, j).flight)
        << v << " " << kappa << " " << j;
  }
  EXPECT_EQ(model.stepFlight(0.0, 0.0, 0.0, 0.3, 0.0), 0.0);  // hovering
  EXPECT_THROW(model.stepFlight(-1.0, 0.0, 1.0, 0.0, 0.0), std::invalid_argument);
}

TEST(EnergyModelTest, TheThreeLaneThrustSolveIsTheScalarsToTheBitOnEveryPath) {
  const e2coop::VectorPath saved = e2coop::vectorPath();
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> speed(0.05, 25.0), curvature(-2.0, 2.0);
  for (const e2coop::VehicleParams& vehicle : e2coop::vehiclePresets()) {
    const EnergyModel model(vehicle);
    for (e2coop::VectorPath path : e2coop::availableVectorPaths()) {
      e2coop::setVectorPath(path);
      for (int k = 0; k < 3000; ++k) {
        // Off-grid draws as the PSO makes them, and the corners: straight, tight, very slow.
        const double v = k < 3 ? std::vector<double>{0.05, 10.0, 25.0}[std::size_t(k)] : speed(rng);
        const double kappa = k % 7 == 0 ? 0.0 : k % 11 == 0 ? 50.0 : curvature(rng);
        double arc_power = -1.0;
        const EnergyModel::SpeedPowers lanes = model.speedPowers(v, kappa, arc_power);
        const EnergyModel::SpeedPowers alone = model.speedPowers(v);
        ASSERT_EQ(lanes.straight, alone.straight) << vehicle.name << " " << v;
        ASSERT_EQ(lanes.jump, alone.jump) << vehicle.name << " " << v;
        ASSERT_EQ(lanes.kappa_b, alone.kappa_b) << vehicle.name << " " << v;
        ASSERT_EQ(arc_power, model.power(v, kappa))
            << e2coop::vectorPathName(path) << " " << vehicle.name << " " << v << " " << kappa;
        ASSERT_EQ(model.stepFlight(v, kappa, v * 0.2, 0.3, lanes, arc_power),
                  model.step(v, kappa, v * 0.2, 0.3).flight);
      }
    }
  }
  e2coop::setVectorPath(saved);
}

// ---- climb and descent -------------------------------------------------------------------------

// Independent solution of the climbing flight (energy.cpp's "Model"), built from vectors: x along
// the horizontal motion, y towards the turn's centre, z up. The thrust balances weight, drag
// (opposing the airspeed (v, 0, w)) and the centripetal force; the flow through the disk is the
// airspeed's component along the thrust's part in the x-z plane (the level model's alpha), the
// parallel flow the rest of the airspeed. v_i is the largest root of the momentum equation, found
// by scanning down from above the root and bisecting. Returns the power before any floor.
double climbPowerByVectors(const VehicleParams& p, double v, double kappa, double w) {
  const double air[3] = {v, 0.0, w};
  const double V = std::sqrt(air[0] * air[0] + air[2] * air[2]);
  const double drag = 0.5 * p.air_density * V * V * p.drag_coefficient * p.frontal_area;
  double t[3];
  for (int i = 0; i < 3; ++i) t[i] = (V > 0.0 ? drag * air[i] / V : 0.0);  // minus the drag
  t[1] += p.mass * v * v * std::fabs(kappa);                               // centripetal
  t[2] += p.mass * kG;                                                     // minus the weight
  const double thrust = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  const double tl = std::sqrt(t[0] * t[0] + t[2] * t[2]);
  const double n[3] = {t[0] / tl, 0.0, t[2] / tl};
  const double through = air[0] * n[0] + air[2] * n[2];
  const double px = air[0] - through * n[0], pz = air[2] - through * n[2];
  const double parallel = std::sqrt(px * px + pz * pz);
  const double k = 2.0 * p.air_density * p.rotor_disk_area;
  const auto f = [&](double x) {
    return k * x * std::sqrt(parallel * parallel + (through + x) * (through + x)) - thrust;
  };
  double hi = std::fabs(through) + std::sqrt(thrust / k) + 1.0;  // f(hi) > 0
  const double step = 1e-3;
  double lo = hi - step;
  while (lo > 0.0 && f(lo) > 0.0) {
    hi = lo;
    lo -= step;
  }
  if (lo < 0.0) lo = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  const double vi = 0.5 * (lo + hi);
  return thrust * (through + vi) / p.efficiency;
}

TEST(EnergyClimbTest, LevelFlightIsTheLevelModelToTheBit) {
  const EnergyModel model(testVehicle());
  for (double v : {0.0, 0.5, 3.0, 7.5, 10.0, 14.0, 25.0})
    for (double kappa : {0.0, 0.01, -0.05, 0.3, 50.0}) {
      EXPECT_EQ(model.power(v, kappa, 0.0), model.power(v, kappa)) << v << " " << kappa;
      EXPECT_EQ(model.power(v, kappa, -0.0), model.power(v, kappa)) << v << " " << kappa;
      for (double jump : {0.0, 0.1, -0.7, 2.5}) {
        const double length = v * 0.2;
        const StepEnergy level = model.step(v, kappa, length, jump);
        const StepEnergy climb0 = model.step(v, kappa, length, jump, 0.0);
        EXPECT_EQ(climb0.flight, level.flight) << v << " " << kappa << " " << jump;
        EXPECT_EQ(climb0.turning, level.turning) << v << " " << kappa << " " << jump;
        const double straight = model.power(v, 0.0);
        EXPECT_EQ(model.stepFlight(v, kappa, length, jump, straight, 0.0),
                  model.stepFlight(v, kappa, length, jump, straight))
            << v << " " << kappa << " " << jump;
      }
    }
}

TEST(EnergyClimbTest, ClimbRateToZeroIsContinuousWithLevelFlightInTurnsToo) {
  // The 3-D formulas (not the level branch) at a tiny climb rate land on the level model; with the
  // bank's sideways disk tilt in the flow they would miss it by far (the flow through the disk
  // would shrink by T_l / T: to a third at 10 m/s on kappa 0.3).
  const EnergyModel model(testVehicle());
  for (double v : {0.0, 1.0, 5.0, 10.0, 20.0})
    for (double kappa : {0.0, 0.05, 0.3})
      for (double w : {1e-9, -1e-9}) {
        const double level = model.power(v, kappa);
        EXPECT_NEAR(model.power(v, kappa, w), level, 1e-7 * level) << v << " " << kappa << " " << w;
        const StepEnergy a = model.step(std::max(v, 0.5), kappa, 10.0, 0.4, w);
        const StepEnergy b = model.step(std::max(v, 0.5), kappa, 10.0, 0.4);
        EXPECT_NEAR(a.flight, b.flight, 1e-7 * b.flight) << v << " " << kappa << " " << w;
        EXPECT_NEAR(a.turning, b.turning, 1e-7 * b.turning) << v << " " << kappa << " " << w;
      }
}

TEST(EnergyClimbTest, AxialClimbMatchesTheClosedForm) {
  for (const VehicleParams& p : {testVehicle(), e2coop::vehiclePreset("quad_consumer"),
                                 e2coop::vehiclePreset("quad_industrial")}) {
    const EnergyModel model(p);
    for (double fraction : {0.05, 0.2, 0.5, 1.0}) {
      const double vc = fraction * p.max_climb_rate;
      // T = m g + D(v_c), drag opposing the climb; v_i = -v_c/2 + sqrt((v_c/2)^2 + T / (2 rho A)).
      const double drag = 0.5 * p.air_density * vc * vc * p.drag_coefficient * p.frontal_area;
      const double thrust = p.mass * kG + drag;
      const double vi = -0.5 * vc + std::sqrt(0.25 * vc * vc +
                                              thrust / (2.0 * p.air_density * p.rotor_disk_area));
      const double expected = thrust * (vc + vi) / p.efficiency;
      EXPECT_NEAR(model.power(0.0, 0.0, vc), expected, 1e-9 * expected) << p.name << " " << vc;
      EXPECT_NEAR(model.power(0.0, 0.7, vc), expected, 1e-9 * expected) << p.name << " " << vc;
    }
  }
  // By hand for the test vehicle at 2 m/s: D = 0.5 * 1.2 * 4 * 0.04 = 0.096 N, T = 19.716 N,
  // v_i = -1 + sqrt(1 + 19.716 / 1.2) = -1 + sqrt(17.43) = 3.1749251 m/s,
  // P = 19.716 * 5.1749251 / 0.8 = 127.53603 W (above the 99.167164 W of hover).
  EXPECT_NEAR(EnergyModel(testVehicle()).power(0.0, 0.0, 2.0), 127.53603, 1e-4);
}

TEST(EnergyClimbTest, AxialDescentIsTheBranchContinuousWithHover) {
  // Descending at v_d: T = m g - D(v_d), through flow -v_d; the root on hover's branch is
  // v_i = v_d/2 + sqrt((v_d/2)^2 + T / (2 rho A)) (the normal working state carried on into the
  // vortex-ring state, where momentum theory is known to underestimate the power).
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  for (double vd : {0.3, 1.0, 2.0, 3.0, 4.5}) {
    const double drag = 0.5 * p.air_density * vd * vd * p.drag_coefficient * p.frontal_area;
    const double thrust = p.mass * kG - drag;
    const double vi =
        0.5 * vd + std::sqrt(0.25 * vd * vd + thrust / (2.0 * p.air_density * p.rotor_disk_area));
    const double expected = thrust * (vi - vd) / p.efficiency;
    EXPECT_NEAR(model.power(0.0, 0.0, -vd), expected, 1e-9 * expected) << vd;
  }
}

TEST(EnergyClimbTest, ForwardClimbAndDescentMatchAnIndependentSolution) {
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  struct Case {
    double v, kappa, w;
  };
  for (const Case c :
       {Case{10.0, 0.0, 3.0}, Case{10.0, 0.0, 1.0}, Case{5.0, 0.0, 2.0}, Case{1.0, 0.0, 0.5},
        Case{10.0, 0.05, 1.0}, Case{7.0, 0.2, -0.8}, Case{10.0, 0.0, -1.5}, Case{5.0, 0.0, -2.0},
        Case{3.0, 0.0, -2.0}, Case{1.0, 0.0, -1.0}, Case{0.5, 0.0, -3.0}, Case{15.0, 0.0, -1.0}}) {
    const double expected = climbPowerByVectors(p, c.v, c.kappa, c.w);
    ASSERT_GT(expected, 0.3 * model.power(0.0, 0.0)) << "a case above the descent floor";
    EXPECT_NEAR(model.power(c.v, c.kappa, c.w), expected, 1e-9 * expected)
        << c.v << " " << c.kappa << " " << c.w;
    EXPECT_NEAR(model.power(c.v, -c.kappa, c.w), expected, 1e-9 * expected)
        << c.v << " " << c.kappa << " " << c.w;
  }
  // The vector construction is the level model at w = 0 (and so checks the test's own geometry).
  for (double v : {0.0, 5.0, 10.0})
    EXPECT_NEAR(climbPowerByVectors(p, v, 0.0, 0.0), model.power(v, 0.0),
                1e-9 * model.power(v, 0.0));
}

TEST(EnergyClimbTest, ClimbingCostsWhatTheModelSays) {
  // Climbing dz at 10 m/s costs m g dz / eta of potential energy, scaled by how v_i and the drag
  // respond to the climb: between 0.5 (the hover limit, where a climb at w lowers v_i by about w/2,
  // so only half of m g w is added) and 1.2 (at speed v_i hardly changes, and the vertical drag
  // and the extra thrust add a few percent) times m g dz / eta.
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  const double v = 10.0;
  for (double w : {0.5, 1.0, 3.0, p.max_climb_rate})
    for (double dz : {5.0, 20.0}) {
      const double duration = dz / w;
      const double length = v * duration;
      const double climbing = model.step(v, 0.0, length, 0.0, w).flight;
      const double level = model.step(v, 0.0, length, 0.0).flight;
      const double potential = p.mass * kG * dz / p.efficiency;
      EXPECT_GT(climbing - level, 0.5 * potential) << w << " " << dz;
      EXPECT_LT(climbing - level, 1.2 * potential) << w << " " << dz;
      const double by_power = (model.power(v, 0.0, w) - model.power(v, 0.0, 0.0)) * duration;
      EXPECT_NEAR(climbing - level, by_power, 1e-9 * by_power) << w << " " << dz;
    }
  // Near hover the lower bound is nearly reached: at 0.5 m/s climbing from 0.2 m/s forward speed.
  const double slow =
      (model.power(0.2, 0.0, 0.5) - model.power(0.2, 0.0)) / (p.mass * kG * 0.5 / p.efficiency);
  EXPECT_GT(slow, 0.5);
  EXPECT_LT(slow, 0.6);
}

TEST(EnergyClimbTest, DescentPowerIsFinitePositiveAndFallsWithTheDescentRate) {
  std::vector<VehicleParams> vehicles = e2coop::vehiclePresets();
  vehicles.push_back(testVehicle());
  for (const VehicleParams& p : vehicles) {
    const EnergyModel model(p);
    const double hover = model.power(0.0, 0.0);
    for (double v : {0.0, 1.0, 5.0, 10.0}) {
      for (double fraction : {0.1, 0.5, 1.0, 1.5, 3.0, 6.0}) {
        const double w = -fraction * p.max_descent_rate;
        for (double kappa : {0.0, 0.1}) {
          const double pw = model.power(v, kappa, w);
          EXPECT_TRUE(std::isfinite(pw)) << p.name << " " << v << " " << w;
          EXPECT_GE(pw, 0.2 * hover * (1.0 - 1e-12)) << p.name << " " << v << " " << w;
        }
        const StepEnergy e = model.step(std::max(v, 1.0), 0.1, 10.0, 0.5, w);
        EXPECT_GT(e.flight, 0.0) << p.name << " " << v << " " << w;
        EXPECT_GT(e.turning, 0.0) << p.name << " " << v << " " << w;
      }
    }
    // At 10 m/s from the maximum climb down to the maximum descent: never rising, and strictly
    // falling until the floor (0.2 hover) takes over; down to 1 m/s of descent it is not reached.
    double previous = model.power(10.0, 0.0, p.max_climb_rate);
    const double top = p.max_climb_rate, bottom = -p.max_descent_rate;
    for (int i = 1; i <= 100; ++i) {
      const double w = top + (bottom - top) * i / 100.0;
      const double pw = model.power(10.0, 0.0, w);
      EXPECT_LE(pw, previous) << p.name << " " << w;
      if (w >= -1.0 || pw > 0.2 * hover * (1.0 + 1e-9)) {
        EXPECT_LT(pw, previous) << p.name << " " << w;
      }
      previous = pw;
    }
    // Descent is cheaper than level flight and than hover.
    EXPECT_LT(model.power(10.0, 0.0, -1.0), model.power(10.0, 0.0));
    EXPECT_LT(model.power(0.0, 0.0, -1.0), hover);
  }
}

TEST(EnergyClimbTest, PowerIsFiniteAndPositiveEverywhereIncludingVortexRingAndWindmillStates) {
  // A sweep through steep slow descent (vortex ring, windmill brake: the momentum equation has up
  // to three roots there) and beyond the drag's terminal speed; the power stays continuous too.
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  const double hover = model.power(0.0, 0.0);
  for (double v : {0.0, 0.05, 0.3, 1.0, 2.0, 4.0, 8.0, 20.0}) {
    double previous = model.power(v, 0.0, 8.0);
    for (int i = 1; i <= 4000; ++i) {
      const double w = 8.0 - 48.0 * i / 4000.0;  // 8 m/s up to 40 m/s down
      const double pw = model.power(v, 0.0, w);
      ASSERT_TRUE(std::isfinite(pw)) << v << " " << w;
      ASSERT_GE(pw, 0.2 * hover * (1.0 - 1e-12)) << v << " " << w;
      EXPECT_LT(std::fabs(pw - previous), 0.05 * hover) << "a jump at " << v << " " << w;
      previous = pw;
    }
  }
}

TEST(EnergyClimbTest, StepEnergyInAClimb) {
  const VehicleParams p = testVehicle();
  const EnergyModel model(p);
  const double v = 8.0, kappa = 0.05, length = 30.0, jump = 0.6;
  for (double w : {2.0, -1.0}) {
    const StepEnergy e = model.step(v, kappa, length, jump, w);
    // Flight: the arc's power over length / v, and the jump's turn at the maximum bank's
    // curvature at the same climb rate, its excess over straight flight at that climb rate.
    const double kappa_b = kG * std::tan(30.0 * kPi / 180.0) / (v * v);
    const double t_jump = jump / (kappa_b * v);
    const double expected_flight = model.power(v, kappa, w) * length / v +
                                   (model.power(v, kappa_b, w) - model.power(v, 0.0, w)) * t_jump;
    EXPECT_NEAR(e.flight, expected_flight, 1e-12 * expected_flight) << w;
    EXPECT_EQ(model.stepFlight(v, kappa, length, jump, model.power(v, 0.0, w), w), e.flight) << w;
    // Turning: e_v = m v^2 (u_t + v_i) sin(beta) with the climbing flow, u_t + v_i = P eta / T.
    ASSERT_GT(climbPowerByVectors(p, v, kappa, w), 0.2 * model.power(0.0, 0.0));  // no floor here
    const auto flow = [&](double curvature) {
      // T from the force balance, the flow from the power: u_t + v_i = P eta / T.
      const double V = std::sqrt(v * v + w * w);
      const double drag = 0.5 * p.air_density * V * V * p.drag_coefficient * p.frontal_area;
      const double tx = drag * v / V, tz = p.mass * kG + drag * w / V;
      const double c = p.mass * v * v * std::fabs(curvature);
      return model.power(v, curvature, w) * p.efficiency / std::sqrt(tx * tx + tz * tz + c * c);
    };
    const double ev_arc = p.mass * v * v * flow(kappa) * std::sin(model.bank(v, kappa));
    const double ev_jump = p.mass * v * v * flow(0.0);
    const double expected_turning = ev_arc * kappa * length / v + ev_jump * jump / v;
    EXPECT_NEAR(e.turning, expected_turning, 1e-12 * expected_turning) << w;
  }
  // Climbing makes both figures larger, descending both smaller.
  const StepEnergy level = model.step(v, kappa, length, jump);
  EXPECT_GT(model.step(v, kappa, length, jump, 2.0).flight, level.flight);
  EXPECT_GT(model.step(v, kappa, length, jump, 2.0).turning, level.turning);
  EXPECT_LT(model.step(v, kappa, length, jump, -1.0).flight, level.flight);
  EXPECT_LT(model.step(v, kappa, length, jump, -1.0).turning, level.turning);
}

TEST(EnergyClimbTest, VerticalFlightInPlaceIsAPowerNotAStep) {
  const EnergyModel model(testVehicle());
  EXPECT_GT(model.power(0.0, 0.0, 2.0), model.power(0.0, 0.0));
  try {
    model.step(0.0, 0.0, 0.0, 0.0, 2.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("speed > 0"), std::string::npos) << error.what();
  }
  EXPECT_THROW(model.step(0.0, 0.0, 1.0, 0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(model.stepFlight(0.0, 0.0, 0.0, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(model.step(5.0, 0.0, 1.0, 0.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(model.step(5.0, 0.0, -1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(model.power(5.0, 0.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(model.power(5.0, 0.0, HUGE_VAL), std::invalid_argument);
  EXPECT_THROW(model.power(-1.0, 0.0, 1.0), std::invalid_argument);
  // A hovering step stays free (climb rate 0 is the level model).
  EXPECT_EQ(model.step(0.0, 0.0, 0.0, 1.0, 0.0).flight, 0.0);
}

TEST(EnergyPresetTest, VerticalLimitsArePositiveAndValidated) {
  for (const VehicleParams& p : e2coop::vehiclePresets()) {
    EXPECT_GT(p.max_climb_rate, 0.0) << p.name;
    EXPECT_GT(p.max_descent_rate, 0.0) << p.name;
    EXPECT_GT(p.max_vertical_accel, 0.0) << p.name;
    EXPECT_LE(p.max_climb_rate, 10.0) << p.name;
    EXPECT_LE(p.max_descent_rate, 10.0) << p.name;
    EXPECT_LE(p.max_vertical_accel, kG) << p.name;
  }
  EXPECT_EQ(e2coop::vehiclePreset("quad_consumer").max_climb_rate, 5.0);
  EXPECT_EQ(e2coop::vehiclePreset("quad_consumer").max_descent_rate, 3.0);
  EXPECT_EQ(e2coop::vehiclePreset("quad_industrial").max_climb_rate, 5.0);
  EXPECT_EQ(e2coop::vehiclePreset("quad_industrial").max_descent_rate, 3.0);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    VehicleParams p = testVehicle();
    p.max_climb_rate = bad;
    expectRejected(p, "max_climb_rate");
    p = testVehicle();
    p.max_descent_rate = bad;
    expectRejected(p, "max_descent_rate");
    p = testVehicle();
    p.max_vertical_accel = bad;
    expectRejected(p, "max_vertical_accel");
  }
}

}  // namespace
