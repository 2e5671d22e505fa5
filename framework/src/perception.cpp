#include "e2coop/perception.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace e2coop {

// ---- Kalman filter ------------------------------------------------------------------------------

void ConstantVelocityKalman::initialise(const Vec2& z, const Eigen::Matrix2d& r, int step) {
  x_ << z.x(), z.y(), 0.0, 0.0;
  p_.setZero();
  p_.topLeftCorner<2, 2>() = r;
  p_.bottomRightCorner<2, 2>() =
      Eigen::Matrix2d::Identity() * kInitialVelocitySigma * kInitialVelocitySigma;
  step_ = step;
}

void ConstantVelocityKalman::predict(int step, double dt, double accel_sigma) {
  if (step <= step_) return;
  Covariance f = Covariance::Identity();
  f(0, 2) = f(1, 3) = dt;
  const double s2 = accel_sigma * accel_sigma;
  const double q11 = s2 * dt * dt * dt * dt / 4.0, q12 = s2 * dt * dt * dt / 2.0,
               q22 = s2 * dt * dt;
  Covariance q = Covariance::Zero();
  q(0, 0) = q(1, 1) = q11;
  q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = q12;
  q(2, 2) = q(3, 3) = q22;
  for (; step_ < step; ++step_) {
    x_ = f * x_;
    p_ = f * p_ * f.transpose() + q;
  }
}

void ConstantVelocityKalman::update(const Vec2& z, const Eigen::Matrix2d& r) {
  // H = [I 0]: the position is measured.
  const Eigen::Matrix2d s = p_.topLeftCorner<2, 2>() + r;
  const Eigen::Matrix<double, 4, 2> k = p_.leftCols<2>() * s.inverse();
  x_ += k * (z - x_.head<2>());
  // Joseph form, symmetrised: stays a covariance under rounding.
  Covariance ikh = Covariance::Identity();
  ikh.leftCols<2>() -= k;
  p_ = ikh * p_ * ikh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
}

// ---- Perception ---------------------------------------------------------------------------------

Perception::Perception(const Scenario& scenario, std::size_t members, std::size_t obstacles,
                       std::uint64_t seed)
    : sensing_(scenario.sensing),
      dt_(scenario.time_step),
      loss_(scenario.communication.loss),
      latency_(scenario.latencySteps()),
      radius_(obstacles, 0.0),
      rng_(Rng::derive(seed, kRngStream)),
      settled_(members, std::vector<ObstacleTrack>(obstacles)),
      tracks_(settled_) {}

ObstacleMeasurement Perception::measure(const UavState& member, const ObstacleState& obstacle) {
  const Vec2 rel = obstacle.position - member.position;
  double range = rel.norm();
  double bearing = std::atan2(rel.y(), rel.x());
  if (sensing_.range_noise > 0.0) range += sensing_.range_noise * rng_.normal();
  if (sensing_.bearing_noise > 0.0) bearing += sensing_.bearing_noise * rng_.normal();
  const Vec2 u(std::cos(bearing), std::sin(bearing));
  ObstacleMeasurement m;
  m.position = member.position + range * u;
  // Range noise along the measured line of sight, bearing noise across it (linearised).
  const double floor2 = kMinMeasurementSigma * kMinMeasurementSigma;
  const double radial = sensing_.range_noise * sensing_.range_noise + floor2;
  const double across = range * range * sensing_.bearing_noise * sensing_.bearing_noise + floor2;
  Eigen::Matrix2d rot;
  rot << u.x(), -u.y(), u.y(), u.x();
  m.covariance = rot * Eigen::Vector2d(radial, across).asDiagonal() * rot.transpose();
  m.obstacle = obstacle.id;
  return m;
}

void Perception::fuse(ObstacleTrack& t, const ObstacleMeasurement& m, int step,
                      int arrival) const {
  if (!t.valid) {
    t.filter.initialise(m.position, m.covariance, step);
    t.valid = true;
    t.last_arrival = arrival;
    return;
  }
  t.filter.predict(step, dt_, sensing_.process_noise);
  t.filter.update(m.position, m.covariance);
  t.last_arrival = std::max(t.last_arrival, arrival);
}

void Perception::update(int step, const std::vector<UavState>& members,
                        const std::vector<ObstacleState>& truth) {
  const std::size_t n = members.size();
  for (std::size_t j = 0; j < truth.size(); ++j) radius_[j] = truth[j].radius;

  // Sense and broadcast. The random numbers are drawn in a fixed order (members, then obstacles;
  // then senders, then receivers), and only for the models that are switched on.
  Broadcast b;
  b.step = step;
  b.senders = members;
  b.measurements.resize(n);
  b.delivered.assign(n, std::vector<char>(n, 1));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < truth.size(); ++j) {
      if ((truth[j].position - members[i].position).norm() > sensing_.detection_range) continue;
      ++stats_.measurements;
      if (sensing_.dropout > 0.0 && rng_.uniform() < sensing_.dropout) {
        ++stats_.dropped;
        continue;
      }
      ObstacleState o = truth[j];
      o.id = int(j);
      b.measurements[i].push_back(measure(members[i], o));
    }
  }
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t r = 0; r < n; ++r) {
      if (r == s) continue;
      ++stats_.messages;
      if (loss_ > 0.0 && rng_.uniform() < loss_) {
        b.delivered[s][r] = 0;
        ++stats_.lost;
      }
    }
  }
  recent_.push_back(std::move(b));

  // The step whose messages arrive now is settled: every member fuses its own and the delivered
  // measurements of that step, in sender order, into its settled tracks.
  const int settle = step - latency_;
  if (settle >= 0 && !recent_.empty() && recent_.front().step == settle) {
    const Broadcast& old = recent_.front();
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t s = 0; s < n; ++s) {
        if (s != r && !old.delivered[s][r]) continue;
        const int arrival = s == r ? settle : step;
        for (const auto& m : old.measurements[s])
          fuse(settled_[r][std::size_t(m.obstacle)], m, settle, arrival);
      }
    }
    recent_.pop_front();
  }

  // Now: the settled tracks plus the member's own measurements of the steps still in flight for
  // the others (exactly the measurements it has, fused in time order), predicted to `step`.
  for (std::size_t r = 0; r < n; ++r) {
    tracks_[r] = settled_[r];
    for (const Broadcast& br : recent_)
      for (const auto& m : br.measurements[r])
        fuse(tracks_[r][std::size_t(m.obstacle)], m, br.step, br.step);
    for (std::size_t j = 0; j < tracks_[r].size(); ++j) {
      ObstacleTrack& t = tracks_[r][j];
      if (!t.valid) continue;
      if (double(step - t.last_arrival) * dt_ > sensing_.track_timeout + 1e-9) {
        // Nothing new for longer than the timeout: the member forgets the obstacle.
        t.valid = false;
        settled_[r][j].valid = false;
        continue;
      }
      t.filter.predict(step, dt_, sensing_.process_noise);
    }
  }
}

int Perception::bestTracker(std::size_t obstacle) const {
  int best = -1;
  double best_uncertainty = 0.0;
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    const ObstacleTrack& t = tracks_[r][obstacle];
    if (!t.valid) continue;
    const double u = t.filter.positionUncertainty();
    if (best < 0 || u < best_uncertainty) {
      best = int(r);
      best_uncertainty = u;
    }
  }
  return best;
}

ObstacleState Perception::fused(std::size_t obstacle) const {
  ObstacleState o;
  o.id = int(obstacle);
  o.radius = radius_[obstacle];
  const int best = bestTracker(obstacle);
  if (best < 0) return o;
  const auto& f = tracks_[std::size_t(best)][obstacle].filter;
  o.position = f.position();
  o.velocity = f.velocity();
  const Eigen::Matrix2d position_covariance = f.covariance().topLeftCorner<2, 2>();
  o.position_sigma =
      std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(
                                  position_covariance, Eigen::EigenvaluesOnly)
                                  .eigenvalues()
                                  .maxCoeff()));
  return o;
}

}  // namespace e2coop
