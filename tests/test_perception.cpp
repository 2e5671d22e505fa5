// The perception layer: the constant-velocity Kalman filter, the sensing and communication models
// (noise, dropout, loss, latency, track timeout), and the closed loop under imperfect sensing
// (planners see the tracked view, metrics stay ground truth, perfect sensing is untouched).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "e2coop/arc.hpp"
#include "e2coop/perception.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace {

// ----- the filter alone -------------------------------------------------------------------------

TEST(ConstantVelocityKalman, ConvergesToAMovingObstaclesPositionAndVelocity) {
  const double dt = 0.2, sigma = 0.5;
  const Vec2 p0(20, -10), v(3, -1.5);
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * sigma * sigma;
  Rng rng(7);
  ConstantVelocityKalman kf;
  const auto truth = [&](int k) -> Vec2 { return p0 + v * (k * dt); };
  kf.initialise(truth(0) + sigma * Vec2(rng.normal(), rng.normal()), r, 0);
  EXPECT_EQ(kf.velocity(), Vec2(0, 0));  // initialised from one measurement
  double first_uncertainty = kf.positionUncertainty();
  for (int k = 1; k <= 100; ++k) {
    kf.predict(k, dt, 0.2);
    kf.update(truth(k) + sigma * Vec2(rng.normal(), rng.normal()), r);
  }
  EXPECT_EQ(kf.step(), 100);
  EXPECT_LT((kf.position() - truth(100)).norm(), 0.5);  // well inside one measurement sigma
  EXPECT_LT((kf.velocity() - v).norm(), 0.4);
  EXPECT_LT(kf.positionUncertainty(), first_uncertainty / 4);
  // A prediction alone carries the state forward at the estimated velocity and grows the
  // uncertainty.
  const Vec2 p = kf.position(), vel = kf.velocity();
  const double u = kf.positionUncertainty();
  kf.predict(105, dt, 0.2);
  EXPECT_NEAR((kf.position() - (p + vel * 5 * dt)).norm(), 0.0, 1e-9);
  EXPECT_GT(kf.positionUncertainty(), u);
  // Predicting to the current step (or before) changes nothing.
  const auto state = kf.state();
  kf.predict(105, dt, 0.2);
  kf.predict(90, dt, 0.2);
  EXPECT_EQ(kf.state(), state);
}

// ----- the models, driven directly --------------------------------------------------------------

Scenario perceptionScenario(const std::string& sensing, const std::string& communication) {
  return parseScenario("time_step: 0.2\nmax_time: 120\nsensing: {detection_range: 50, "
                       "avoid_distance: 30" +
                           (sensing.empty() ? "" : ", " + sensing) + "}\ncommunication: {" +
                           communication + "}\n",
                       "perception.yaml");
}

UavState member(int id, const Vec2& p) {
  UavState m;
  m.id = id;
  m.position = p;
  m.speed = 10;
  return m;
}

ObstacleState obstacle(int id, const Vec2& p, const Vec2& v = Vec2::Zero()) {
  return {id, p, v, 0.5};
}

TEST(Perception, TracksAMovingObstacleFusingEveryMembersNoisyMeasurements) {
  const Scenario s = perceptionScenario("range_noise: 0.5, bearing_noise_deg: 1", "loss: 0.2");
  const std::vector<UavState> members = {member(0, {0, 0}), member(1, {10, 10}),
                                         member(2, {-5, 8})};
  const Vec2 p0(25, -10), v(-1.5, 2);
  Perception perception(s, members.size(), 1, 3);
  double error_sum = 0;
  for (int k = 0; k <= 100; ++k) {
    const Vec2 p = p0 + v * (k * s.time_step);
    perception.update(k, members, {obstacle(0, p, v)});
    ASSERT_GE(perception.bestTracker(0), 0) << "step " << k;
    for (std::size_t i = 0; i < members.size(); ++i)
      EXPECT_TRUE(perception.track(i, 0).valid) << "member " << i << " step " << k;
    if (k >= 50) error_sum += (perception.fused(0).position - p).norm();
  }
  const Vec2 p = p0 + v * (100 * s.time_step);
  const ObstacleState o = perception.fused(0);
  EXPECT_EQ(o.id, 0);
  EXPECT_DOUBLE_EQ(o.radius, 0.5);
  EXPECT_LT((o.position - p).norm(), 0.4);
  EXPECT_LT((o.velocity - v).norm(), 0.4);
  EXPECT_LT(error_sum / 51, 0.25);  // three members' measurements of 0.5 m each, filtered
  // The best tracker is the most certain one, and the view carries its uncertainty: the standard
  // deviation along the least certain axis of the track's position.
  const int best = perception.bestTracker(0);
  const Eigen::Matrix4d& covariance = perception.track(std::size_t(best), 0).filter.covariance();
  const double a = covariance(0, 0), b = covariance(0, 1), d = covariance(1, 1);
  const double largest = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  EXPECT_NEAR(o.position_sigma, std::sqrt(largest), 1e-12);
  EXPECT_GT(o.position_sigma, 0.0);
  EXPECT_LT(o.position_sigma, 0.5);  // less than one measurement's sigma, after 100 steps
  for (std::size_t i = 0; i < members.size(); ++i)
    EXPECT_LE(perception.track(std::size_t(best), 0).filter.positionUncertainty(),
              perception.track(i, 0).filter.positionUncertainty());
}

TEST(Perception, OnlyObstaclesWithinTheDetectionRangeAreMeasured) {
  const Scenario s = perceptionScenario("range_noise: 0.1", "");
  Perception perception(s, 2, 2, 1);
  const std::vector<UavState> members = {member(0, {0, 0}), member(1, {0, 30})};
  // Obstacle 0 is 50 m from member 0 (on the boundary: detected), obstacle 1 beyond everyone.
  perception.update(0, members, {obstacle(0, {50, 0}), obstacle(1, {0, 100})});
  EXPECT_EQ(perception.stats().measurements, 1);
  EXPECT_TRUE(perception.track(0, 0).valid);
  EXPECT_TRUE(perception.track(1, 0).valid);  // received from member 0
  EXPECT_EQ(perception.bestTracker(1), -1);
  EXPECT_FALSE(perception.track(0, 1).valid);
}

TEST(Perception, DropoutRateIsRespectedAndMissedMeasurementsAreNotFused) {
  const double dropout = 0.3;
  const Scenario s = perceptionScenario("dropout: 0.3", "");
  Perception perception(s, 1, 1, 11);
  const std::vector<UavState> members = {member(0, {0, 0})};
  int updated = 0;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    perception.update(k, members, {obstacle(0, {20, 5})});
    if (perception.track(0, 0).valid && perception.track(0, 0).last_arrival == k) ++updated;
  }
  const PerceptionStats& st = perception.stats();
  EXPECT_EQ(st.measurements, steps);
  const double rate = double(st.dropped) / double(st.measurements);
  const double tolerance = 4 * std::sqrt(dropout * (1 - dropout) / steps);  // 4 sigma
  EXPECT_NEAR(rate, dropout, tolerance);
  EXPECT_EQ(updated, st.measurements - st.dropped);
}

TEST(Perception, MessageLossRateIsRespectedPerReceiver) {
  const double loss = 0.2;
  const Scenario s = perceptionScenario("", "loss: 0.2");
  // Member 0 measures the obstacle; members 1..4 are out of range and learn of it only by message.
  std::vector<UavState> members = {member(0, {0, 0})};
  for (int i = 1; i < 5; ++i) members.push_back(member(i, {-100.0 - 10 * i, 0}));
  Perception perception(s, members.size(), 1, 5);
  const int steps = 2000;
  std::vector<int> received(members.size(), 0);
  for (int k = 0; k < steps; ++k) {
    perception.update(k, members, {obstacle(0, {30, 0})});
    for (std::size_t i = 1; i < members.size(); ++i)
      if (perception.track(i, 0).valid && perception.track(i, 0).last_arrival == k) ++received[i];
  }
  const PerceptionStats& st = perception.stats();
  EXPECT_EQ(st.messages, long(steps) * 5 * 4);  // every member to every other, every step
  const double tolerance = 4 * std::sqrt(loss * (1 - loss) / double(st.messages));
  EXPECT_NEAR(double(st.lost) / double(st.messages), loss, tolerance);
  // Each receiver loses its own share of member 0's messages, independently.
  const double per_receiver = 4 * std::sqrt(loss * (1 - loss) / steps);
  for (std::size_t i = 1; i < members.size(); ++i)
    EXPECT_NEAR(double(received[i]) / steps, 1 - loss, per_receiver) << "member " << i;
  EXPECT_NE(received[1], received[2]);
}

TEST(Perception, LatencyDelaysWhatOthersLearnButNotOwnMeasurements) {
  // latency 0.3 s is two steps of 0.2 s (rounded up).
  const Scenario s = perceptionScenario("", "latency: 0.3");
  ASSERT_EQ(s.latencySteps(), 2);
  const std::vector<UavState> members = {member(0, {0, 0}), member(1, {-200, 0})};
  Perception perception(s, members.size(), 1, 1);
  const Vec2 a(20, 0), b(20, 10);
  for (int k = 0; k < 20; ++k) {
    perception.update(k, members, {obstacle(0, a)});
    EXPECT_TRUE(perception.track(0, 0).valid) << k;
    EXPECT_EQ(perception.track(1, 0).valid, k >= 2) << k;  // member 1 hears of it 2 steps late
  }
  EXPECT_NEAR((perception.track(1, 0).filter.position() - a).norm(), 0.0, 1e-3);
  // The obstacle jumps to b at step 20: member 0 sees it at once, member 1 two steps later.
  for (int k = 20; k < 23; ++k) {
    perception.update(k, members, {obstacle(0, b)});
    EXPECT_LT((perception.track(0, 0).filter.position() - b).norm(), 1.0) << k;
    const double off_a = (perception.track(1, 0).filter.position() - a).norm();
    if (k < 22) {
      EXPECT_LT(off_a, 1e-2) << k;
    } else {
      EXPECT_GT(off_a, 5.0) << k;
    }
  }
  // Every track is predicted to now even when its newest measurement is older.
  EXPECT_EQ(perception.track(1, 0).filter.step(), 22);
}

TEST(Perception, LatencyIsReplayedInTimeOrderSoTheEstimateMatchesNoLatency) {
  // With a noiseless (floor-sigma) sensor, a member that measures the obstacle itself and also
  // hears the others late ends up with the same estimate as without latency: the late
  // measurements are fused in time order, not after its own newer ones.
  const std::vector<UavState> members = {member(0, {0, 0}), member(1, {5, 5})};
  const Vec2 v(2, -1);
  Perception late(perceptionScenario("", "latency: 0.6"), 2, 1, 1);
  Perception prompt(perceptionScenario("", ""), 2, 1, 1);  // the filter path without latency
  for (int k = 0; k < 40; ++k) {
    const std::vector<ObstacleState> truth = {obstacle(0, Vec2(25, 10) + v * (0.2 * k), v)};
    late.update(k, members, truth);
    prompt.update(k, members, truth);
  }
  EXPECT_NEAR((late.track(0, 0).filter.position() - prompt.track(0, 0).filter.position()).norm(),
              0.0, 1e-3);
  EXPECT_NEAR((late.track(0, 0).filter.velocity() - v).norm(), 0.0, 1e-2);
}

TEST(Perception, TracksNotUpdatedForTheTimeoutAreDropped) {
  const Scenario s = perceptionScenario("range_noise: 0.2, track_timeout: 1.0", "");
  Perception perception(s, 1, 1, 1);
  const std::vector<UavState> members = {member(0, {0, 0})};
  for (int k = 0; k < 10; ++k) perception.update(k, members, {obstacle(0, {30, 0})});
  // Out of range from step 10: the track coasts for 1 s (5 steps), then is forgotten.
  for (int k = 10; k < 20; ++k) {
    perception.update(k, members, {obstacle(0, {300, 0})});
    EXPECT_EQ(perception.track(0, 0).valid, k - 9 <= 5) << k;
  }
  EXPECT_EQ(perception.bestTracker(0), -1);
  // Back in range: a new track from the first measurement.
  perception.update(20, members, {obstacle(0, {30, 0})});
  EXPECT_TRUE(perception.track(0, 0).valid);
  EXPECT_EQ(perception.track(0, 0).filter.velocity(), Vec2(0, 0));
}

TEST(Perception, SameSeedSameDrawsDifferentSeedDifferentDraws) {
  const Scenario s = perceptionScenario("range_noise: 1, dropout: 0.2", "loss: 0.3");
  const std::vector<UavState> members = {member(0, {0, 0}), member(1, {10, 0})};
  auto run = [&](std::uint64_t seed) {
    Perception p(s, 2, 1, seed);
    for (int k = 0; k < 30; ++k) p.update(k, members, {obstacle(0, {30, 5})});
    return p.fused(0).position;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

// ----- the closed loop ------------------------------------------------------------------------

std::string scenarioPath(const std::string& name) {
  return std::string(E2COOP_SOURCE_DIR) + "/benchmarks/scenarios/" + name + ".yaml";
}

std::unique_ptr<LocalPlanner> e2coopPlanner() {
  static PlannerRegistry registry;
  static PluginLoader loader;
  static bool loaded = false;
  if (!loaded) {
    loader.load("e2coop_planners", registry);
    loaded = true;
  }
  const auto config =
      loadPlannerConfig(std::string(E2COOP_SOURCE_DIR) + "/benchmarks/planners.yaml");
  return instantiate(config, "E2Coop", registry);
}

/// Flies a scenario with E2Coop, checking at every step what the planner was given.
struct Checked {
  Flight flight;
  int steps_with_view = 0;
  double max_view_error = 0;  ///< m, tracked position vs ground truth, over the steps in view
};

Checked flyChecked(const Scenario& s, std::uint64_t seed) {
  auto planner = e2coopPlanner();
  Simulator sim(s, *planner, seed);
  Checked c;
  auto check = [&] {
    const double rd = s.sensing.detection_range;
    for (std::size_t j = 0; j < sim.obstacles().size(); ++j) {
      const ObstacleState& truth = sim.obstacles()[j];
      if (!sim.perception()) {
        // Perfect sensing: the view is the ground truth within R_d, exactly.
        double nearest = 1e300;
        for (const auto& m : sim.members())
          nearest = std::min(nearest, (m.position - truth.position).norm());
        EXPECT_EQ(sim.detected()[j], nearest <= rd);
        EXPECT_EQ(sim.perceivedObstacles()[j].position, truth.position);
        EXPECT_EQ(sim.perceivedObstacles()[j].velocity, truth.velocity);
      } else if (sim.detected()[j]) {
        // Imperfect: the view is the most certain member track.
        const ObstacleState fused = sim.perception()->fused(j);
        EXPECT_EQ(sim.perceivedObstacles()[j].position, fused.position);
        EXPECT_EQ(sim.perceivedObstacles()[j].velocity, fused.velocity);
        c.max_view_error =
            std::max(c.max_view_error, (fused.position - truth.position).norm());
      }
      if (sim.detected()[j]) ++c.steps_with_view;
    }
    // The view handed to planners holds exactly the detected obstacles as perceived.
    const SwarmView& v = sim.lastView();
    std::size_t k = 0;
    for (std::size_t j = 0; j < sim.obstacles().size(); ++j) {
      if (!sim.detected()[j]) continue;
      ASSERT_LT(k, v.obstacles.size());
      EXPECT_EQ(v.obstacles[k].id, int(j));
      EXPECT_EQ(v.obstacles[k].position, sim.perceivedObstacles()[j].position);
      ++k;
    }
    EXPECT_EQ(k, v.obstacles.size());
  };
  while (sim.step()) check();
  c.flight = sim.run("E2Coop", "e2coop/E2Coop");
  return c;
}

/// Metrics are ground truth: recompute the closest approach from the recorded true positions,
/// surface to surface (centre distance minus the obstacle's and the member's radii), over the
/// samples (every step's end, and t = 0: the safety figures cover every step from its start).
double sampledMinObstacleDistance(const Flight& f, const Scenario& s) {
  double best = 1e300;
  std::size_t o = 0;
  for (const TrajectorySample& t : f.trajectory) {
    while (o < f.obstacles.size() && f.obstacles[o].t < t.t - 1e-9) ++o;
    for (std::size_t k = o; k < f.obstacles.size() && f.obstacles[k].t < t.t + 1e-9; ++k) {
      const double radii =
          s.obstacles[std::size_t(f.obstacles[k].obstacle)].radius + s.swarm.uav_radius;
      best = std::min(best, (t.state.position - f.obstacles[k].position).norm() - radii);
    }
  }
  return best;
}

/// The same closest approach over continuous time, rebuilt from the recorded true states: each
/// member flies one circular arc per step (its start and end positions and its end heading fix it:
/// an arc may start with a heading jump, so the start heading is not the previous end heading),
/// each obstacle a straight line; both are sampled densely along the steps that come near the
/// sampled minimum.
double denseMinObstacleDistance(const Flight& f, const Scenario& s) {
  const double sampled = sampledMinObstacleDistance(f, s);
  std::map<std::pair<int, double>, Vec2> obstacle;  // (obstacle, t) -> position
  for (const ObstacleSample& o : f.obstacles) obstacle[{o.obstacle, o.t}] = o.position;
  std::map<int, std::vector<const TrajectorySample*>> members;
  for (const TrajectorySample& t : f.trajectory) members[t.uav].push_back(&t);
  double best = sampled;
  for (const auto& [uav, samples] : members) {
    for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
      const UavState &a = samples[k]->state, &b = samples[k + 1]->state;
      const double t0 = samples[k]->t, t1 = samples[k + 1]->t;
      const Vec2 d = b.position - a.position;
      const double chord = d.norm();
      if (chord < 1e-12) continue;
      const double turn = 2.0 * wrapAngle(b.heading - std::atan2(d.y(), d.x()));
      const double length = std::abs(turn) < 1e-12 ? chord : chord * (turn / 2) / std::sin(turn / 2);
      const Arc arc{a.position, wrapAngle(b.heading - turn), turn / length, length};
      EXPECT_LT((arcEnd(arc) - b.position).norm(), 1e-6) << "not one arc per step";
      for (std::size_t j = 0; j < s.obstacles.size(); ++j) {
        const auto o0 = obstacle.find({int(j), t0}), o1 = obstacle.find({int(j), t1});
        if (o0 == obstacle.end() || o1 == obstacle.end()) continue;
        const double radii = s.obstacles[j].radius + s.swarm.uav_radius;
        if ((a.position - o0->second).norm() - radii > sampled + 10.0) continue;  // far away
        const int n = 2000;
        for (int q = 0; q <= n; ++q) {
          const double u = double(q) / n;
          const Vec2 o = o0->second + u * (o1->second - o0->second);
          best = std::min(best, (arcPoint(arc, u * length) - o).norm() - radii);
        }
      }
    }
  }
  return best;
}

TEST(PerceptionClosedLoop, PerfectSensingIsTheGroundTruthAndDrawsNoRandomNumbers) {
  const Scenario s = loadScenario(scenarioPath("obstacle_in_front"));
  ASSERT_TRUE(s.perfectSensing());
  const Checked a = flyChecked(s, 2);
  EXPECT_GT(a.steps_with_view, 0);
  // The tracking keys do nothing under perfect sensing: the same flight, sample for sample.
  const Scenario tuned = loadScenario(scenarioPath("obstacle_in_front"),
                                      {"sensing.process_noise=7", "sensing.track_timeout=0.1"});
  const Checked b = flyChecked(tuned, 2);
  ASSERT_EQ(a.flight.trajectory.size(), b.flight.trajectory.size());
  for (std::size_t i = 0; i < a.flight.trajectory.size(); ++i) {
    ASSERT_EQ(a.flight.trajectory[i].state.position, b.flight.trajectory[i].state.position) << i;
    ASSERT_EQ(a.flight.trajectory[i].state.heading, b.flight.trajectory[i].state.heading) << i;
  }
  EXPECT_EQ(toJson(a.flight.metrics, false), toJson(b.flight.metrics, false));
}

TEST(PerceptionClosedLoop, NoisySensingChangesTheFlightButMetricsStayGroundTruth) {
  const Scenario perfect = loadScenario(scenarioPath("obstacle_in_front"));
  const Scenario noisy = loadScenario(scenarioPath("obstacle_in_front"),
                                      {"sensing.range_noise=2", "sensing.bearing_noise_deg=2",
                                       "communication.loss=0.3", "communication.latency=0.2"});
  const Checked p = flyChecked(perfect, 1);
  const Checked n = flyChecked(noisy, 1);
  EXPECT_GT(n.max_view_error, 0.1);  // the planner saw estimates, not the truth
  EXPECT_LT(n.max_view_error, 10.0);
  bool differs = p.flight.trajectory.size() != n.flight.trajectory.size();
  for (std::size_t i = 0; !differs && i < p.flight.trajectory.size(); ++i)
    differs = p.flight.trajectory[i].state.position != n.flight.trajectory[i].state.position;
  EXPECT_TRUE(differs);
  // The obstacles themselves fly the same (ground truth), and the metrics are measured on them.
  ASSERT_GE(n.flight.obstacles.size(), 2u);
  EXPECT_EQ(n.flight.obstacles[1].position, p.flight.obstacles[1].position);
  // The metric is the true minimum over the whole flight, surface to surface (between samples
  // too): at most the sampled minimum, and close to it (a closest approach half a step's 3 m of
  // relative motion from the nearest sample, about 15 m off, is (1.5 m)^2 / (2 x 15 m) = 0.075 m
  // below it); and it is the true flight's continuous minimum, to the recorder's 1 mm chords.
  for (const auto& [c, s] : {std::pair<const Checked&, const Scenario&>{n, noisy}, {p, perfect}}) {
    const double metric = c.flight.metrics.min_obstacle_distance;
    const double sampled = sampledMinObstacleDistance(c.flight, s);
    EXPECT_LE(metric, sampled + 1e-9);
    EXPECT_GT(metric, sampled - 0.1);
    EXPECT_NEAR(metric, denseMinObstacleDistance(c.flight, s), 2e-3);
  }
}

TEST(PerceptionClosedLoop, AvoidanceIsTriggeredByTheTrackedView) {
  // A standing obstacle ahead; with 3 m range noise the trigger (some member within D_a of the
  // obstacle) is decided on the estimate, which the planner is then given.
  const Scenario s = loadScenario(scenarioPath("obstacle_in_front"),
                                  {"obstacles[0].speed=0", "sensing.range_noise=3"});
  auto planner = e2coopPlanner();
  Simulator sim(s, *planner, 3);
  ASSERT_NE(sim.perception(), nullptr);
  bool triggered = false;
  while (!triggered && sim.step()) {
    for (Mode m : sim.modes()) triggered = triggered || m == Mode::Avoiding;
    if (!triggered) continue;
    // D_a is measured from the (perceived) obstacle's surface: from its centre it is D_a plus
    // both bodies' radii (plus the lead time's share of its perceived speed).
    const ObstacleState& seen = sim.perceivedObstacles()[0];
    const double da = s.sensing.avoid_distance +
                      s.sensing.avoid_lead_time * seen.velocity.norm() + seen.radius +
                      s.swarm.uav_radius;
    double nearest = 1e300;
    for (const auto& m : sim.members())
      nearest = std::min(nearest, (m.position - seen.position).norm());
    EXPECT_LT(nearest, da);
  }
  EXPECT_TRUE(triggered);
}

class DegradedFlight
    : public ::testing::TestWithParam<std::tuple<std::string, std::uint64_t>> {};

TEST_P(DegradedFlight, E2CoopReachesTheDestinationWithoutCollision) {
  const auto& [name, seed] = GetParam();
  std::vector<std::string> overrides = {"sensing.range_noise=0.5", "communication.loss=0.2"};
  if (name == "obstacle_in_front") overrides.push_back("obstacles[0].speed=5");
  const Scenario s = loadScenario(scenarioPath(name), overrides);
  ASSERT_FALSE(s.perfectSensing());
  const Checked c = flyChecked(s, seed);
  const FlightMetrics& m = c.flight.metrics;
  EXPECT_TRUE(m.reached_goal);
  EXPECT_EQ(m.collisions, 0) << "closest approach " << m.min_obstacle_distance;
  EXPECT_EQ(m.rejected_arcs, 0);
  EXPECT_GT(c.steps_with_view, 0);
  int avoiding = 0;
  for (const auto& u : m.uavs) avoiding += u.avoiding_steps;
  EXPECT_GT(avoiding, 0);
}

INSTANTIATE_TEST_SUITE_P(RangeNoiseAndLoss, DegradedFlight,
                         ::testing::Combine(::testing::Values("demo_single", "obstacle_in_front"),
                                            ::testing::Values(1u, 2u, 3u)));

}  // namespace
}  // namespace e2coop
