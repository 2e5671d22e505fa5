#pragma once
// Imperfect perception (paper, "Safety"): every member's Lidar measures the obstacles within R_d
// with range and bearing noise and dropout; every member broadcasts its state and its measurements
// to the others over a link with message loss and latency; every member tracks every obstacle with
// a constant-velocity Kalman filter fusing its own and the received measurements. The simulator
// hands the planners one swarm view formed from the members' tracks (docs/e2coop.md, "Perception").
//
// Time is kept in whole planning steps (t = step * time_step): sensing happens once per step, and
// a message sent at step s is delivered at step s + latencySteps().

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "e2coop/rng.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

/// The constant-velocity Kalman filter of one obstacle: state [x, y, vx, vy] (m, m/s).
/// Process noise: discrete white-noise acceleration (Bar-Shalom), per step of duration dt and axis
/// Q = sigma_a^2 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]], sigma_a = sensing.process_noise.
class ConstantVelocityKalman {
 public:
  using State = Eigen::Vector4d;
  using Covariance = Eigen::Matrix4d;

  /// m/s: standard deviation of the velocity at initialisation (velocity 0): the obstacles of the
  /// paper's scenarios fly at 0-10 m/s.
  static constexpr double kInitialVelocitySigma = 10.0;

  /// Starts the track at `step` from one position measurement `z` with covariance `r`.
  void initialise(const Vec2& z, const Eigen::Matrix2d& r, int step);
  /// Predicts forward to `step` (no-op when already there), one time step at a time.
  void predict(int step, double dt, double accel_sigma);
  /// Fuses one position measurement taken at the filter's current step.
  void update(const Vec2& z, const Eigen::Matrix2d& r);

  Vec2 position() const { return x_.head<2>(); }
  Vec2 velocity() const { return x_.tail<2>(); }
  const State& state() const { return x_; }
  const Covariance& covariance() const { return p_; }
  /// Trace of the position block of the covariance, m^2: how certain the position is.
  double positionUncertainty() const { return p_(0, 0) + p_(1, 1); }
  int step() const { return step_; }

 private:
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
  int step_ = 0;
};

/// One obstacle measured by one member at one step, already in world coordinates (the sender
/// converts its range and bearing with its own state, which the message carries).
struct ObstacleMeasurement {
  int obstacle = 0;
  Vec2 position{0, 0};                                 ///< m
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< m^2
};

/// One member's track of one obstacle as the member knows it now.
struct ObstacleTrack {
  bool valid = false;
  ConstantVelocityKalman filter;
  int last_arrival = 0;  ///< step at which the newest fused measurement reached this member
};

/// Counters for the statistics of the models (tests, diagnostics).
struct PerceptionStats {
  long measurements = 0;  ///< obstacle within R_d of a member at a step: a measurement was due
  long dropped = 0;       ///< of those, missed (dropout)
  long messages = 0;      ///< sender -> receiver deliveries due (one message per member per step)
  long lost = 0;          ///< of those, lost
};

/// Noise, dropout, loss, latency and tracking for a flight: one instance per simulator.
class Perception {
 public:
  /// m: floor of the measurement standard deviation on each axis, so that the filter stays
  /// well-posed when range and bearing noise are 0 but dropout, loss or latency are not.
  static constexpr double kMinMeasurementSigma = 1e-3;
  /// The Rng stream (Rng::derive(seed, kRngStream)) of the perception models; planners use the
  /// member indices 0..N-1.
  static constexpr std::uint64_t kRngStream = 0x70657263;  // "perc"

  Perception(const Scenario& scenario, std::size_t members, std::size_t obstacles,
             std::uint64_t seed);

  /// The sensing instant of `step` (call once per step, steps increasing by one): every member
  /// measures, broadcasts, receives what is delivered now, and updates its tracks to `step`.
  void update(int step, const std::vector<UavState>& members,
              const std::vector<ObstacleState>& truth);

  /// Member `member`'s track of obstacle `obstacle` (valid false when it has none).
  const ObstacleTrack& track(std::size_t member, std::size_t obstacle) const {
    return tracks_[member][obstacle];
  }
  /// The member whose track of `obstacle` is the most certain (smallest positionUncertainty,
  /// lowest index on a tie), or -1 when no member tracks it.
  int bestTracker(std::size_t obstacle) const;
  /// The swarm's view of `obstacle` (bestTracker's track, the true radius), valid when
  /// bestTracker(obstacle) >= 0.
  ObstacleState fused(std::size_t obstacle) const;

  const PerceptionStats& stats() const { return stats_; }

 private:
  struct Broadcast {
    int step = 0;
    std::vector<UavState> senders;                             ///< each sender's state
    std::vector<std::vector<ObstacleMeasurement>> measurements;  ///< per sender
    std::vector<std::vector<char>> delivered;                  ///< [sender][receiver]
  };

  ObstacleMeasurement measure(const UavState& member, const ObstacleState& obstacle);
  /// Fuses one measurement of `step` into `t` (starting the track when there is none).
  void fuse(ObstacleTrack& t, const ObstacleMeasurement& m, int step, int arrival) const;

  SensingSpec sensing_;
  double dt_;
  double loss_;
  int latency_;  ///< steps
  std::vector<double> radius_;
  Rng rng_;
  /// Broadcasts of the last `latency_` steps (the oldest first), for the re-filtering below.
  std::deque<Broadcast> recent_;
  /// [member][obstacle]: the track fusing every measurement taken up to step - latency (all that
  /// will ever arrive of those steps has arrived).
  std::vector<std::vector<ObstacleTrack>> settled_;
  /// [member][obstacle]: settled_ plus the member's own newer measurements, predicted to now.
  std::vector<std::vector<ObstacleTrack>> tracks_;
  PerceptionStats stats_;
};

}  // namespace e2coop
