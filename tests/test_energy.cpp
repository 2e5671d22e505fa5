// Tests of the energy model (E2COOP-SPEC section 6). The reference numbers are worked out by hand
// in the comments for a made-up vehicle (not a preset), so the tests do not depend on preset
// tuning.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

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

TEST(EnergyModelTest, ConstructorRejectsInvalidParametersNamingTheField) {
  const auto expectRejected = [](VehicleParams p, const std::string& field) {
    try {
      const EnergyModel model(p);
      ADD_FAILURE() << "expected std::invalid_argument for " << field;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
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

}  // namespace
