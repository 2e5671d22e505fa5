#pragma once
// The E2Coop fitness of one candidate arc (paper eqs. 11, 17, 88, 35; E2COOP-SPEC section 3):
//
//   f(C) = lambda1 * f_e(C) + (1 - lambda1) * f_s(C),   C = previous arc joined to the candidate.
//
// Energy term, exact for arcs parametrised by arc length: the total absolute turning of C that the
// candidate decides, |heading jump at the junction| + |kappa| * L, each radian weighted by the
// sin(beta) of the paper's e_v = m v^2 (v sin(alpha) + v_i) sin(beta) (1 for a jump, the bank angle
// tan(beta) = v^2 |kappa| / g for the arc; the other factors are the same for every candidate of a
// step), divided by the largest turning
// reference turn (a right angle by default: the turn that costs as much as leaving the contour
// altogether), so lambda1 trades radians of turning against the fraction of the arc on the edge.
//
// Safety term: f_s = -integral over C of |grad Phi_b|, Phi_b the field binarised at the member's
// level z. The gradient of the step is an impulse on the level set; it is made computable as the
// Gaussian-smoothed edge response |grad Phi_b|(q) ~ exp(-s(q)^2 / (2 sigma^2)) (the spec's form
// divided by its peak 2 / (sigma sqrt(2 pi)), so that it is 1 on the contour), where
// s(q) = (Phi(q, t) - z) / |grad Phi(q, t)| is the first-order signed distance from q to the level
// set; inside a forbidden area, where the binary field has no edge, minus the depth of q as a
// fraction of D_s. The integral over the candidate (continued over `horizon` steps) is the mean over
// K samples per step, so f_s is in [-1, 1]; the
// previous arc's part is the same for every candidate and is left out. Samples are taken at the time
// the member reaches them (t = s / v), in the field whose sources move with their obstacles and with
// the virtual leader: the arc that runs along the member's own contour scores best.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "e2coop/box.hpp"
#include "e2coop/energy.hpp"
#include "e2coop/field.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

struct FitnessOptions {
  double lambda1 = 0.5;      ///< weight of the energy term; lambda2 = 1 - lambda1
  double edge_width = 1.0;   ///< sigma, m: width of the smoothed edge
  /// 0: the edge is smoothed in metres, s = (Phi - z) / |grad Phi(q)| (first-order distance to the
  /// level set). > 0: in field units, s = (Phi - z) / edge_gradient, i.e. sigma is measured where
  /// the field's slope is edge_gradient (e.g. an obstacle's forbidden edge), so the edge is sharp
  /// where the field is steep and faint where it is nearly flat.
  double edge_gradient = 0.0;
  int samples = 12;          ///< K, samples per arc
  double turn_reference = M_PI / 2;  ///< rad: the turning that costs f_e = 1
  /// Weigh the arc's turning by sin(beta) of its bank angle (the paper's e_v, exact per arc) while a
  /// heading jump counts in full (sin(beta) = 1); false: every radian counts alike.
  bool bank_weighted = true;
  /// The safety term is evaluated along the candidate continued for this many steps at the same
  /// curvature (1: the step alone, the paper's C). Only the first step is flown.
  int horizon = 1;
  /// Clearance term (see Clearances): its weight and the distance to buildings below which it
  /// starts to count.
  double clearance_weight = 0.0;  ///< 0: off
  /// rad: a body with `straight_on` is checked against the candidate flown as a manoeuvre: turning
  /// on at its curvature (in the sense it turns) until its heading is this far from the previous
  /// arc's end heading, then straight on. 0: straight on after the first step.
  double escape_turn = 0.0;
  double static_margin = 0.0;     ///< m, centre to a building's surface
  /// The vehicle's power model (energy.hpp), owned by the caller; needed by `power_energy` and by
  /// the speed cost. Null: neither is available (the paper's fitness).
  const EnergyModel* vehicle = nullptr;
  /// false: the turning is the paper's curvature proxy above; true: the turning costs the electrical
  /// energy the power model adds over straight flight at the candidate's speed (the heading jump
  /// flown at the maximum bank angle), as a fraction of `turn_reference` jumped at cruise speed.
  bool power_energy = false;
  /// When the candidate chooses its speed: v_s and the speed the member flies now (m/s). The speed
  /// cost is the energy the vehicle pays for flying at v instead of cruising, as a fraction of the
  /// same reference jump: dt (P(v) - v P(v_s) / v_s) (steady power minus the progress it buys at
  /// cruise efficiency) plus the change of the kinetic energy still to regain, m max(0, v_s^2 - v^2)
  /// / (2 eta) (speeding up pays it back, slowing down pays it at once). With the proxy the turning
  /// is also weighted by (v / v_s)^2, the paper's e_v being proportional to v^2.
  double cruise_speed = 0.0;
  double entry_speed = 0.0;
  /// A body with `straight_on` and `speed_trend` sees the candidate keep changing its speed at the
  /// rate of its first step (candidate speed - entry_speed per step) within [min_speed, max_speed],
  /// m/s.
  bool speed_trend = false;
  double min_speed = 0.0, max_speed = 0.0;
  /// m/s, > 0: no candidate this fitness scores flies faster (planMember: the top of the speed
  /// band or the present speed). The clearance term then skips the bodies that stay beyond their
  /// reach from every candidate that slow (a bound from the start point: the candidate is within
  /// speed_bound t of it at time t), which cannot add to it; a faster candidate sees every body.
  double speed_bound = 0.0;
  /// The clearance term skips a body whose bounding box is farther than its separation from the
  /// candidate's, and a step over which the two stay farther apart than it on one side in x or y
  /// (they add exactly nothing); false evaluates every body and every step (for tests).
  bool skip_apart_bodies = true;
};

/// What a member keeps clear of while it plans (not in the paper; E2COOP-SPEC leaves members'
/// separation to the level adjustment and buildings to the global planner, and the field keeps
/// D_obs only softly, which in tight formations kept none of them apart): bodies (the other
/// members, the obstacles) at their predicted positions at the end of each step h of their
/// horizon, each with the centre distance to keep, and every building near as the half-plane
/// through its nearest surface point (for a convex building a lower bound of the clearance). Over
/// a member's horizon the candidate is continued at its curvature (as the safety term does); over
/// an obstacle's, usually longer, horizon it is flown for one step and then straight on (so that
/// stepping aside from a faster obstacle is seen to let it pass, instead of running ahead of it).
/// The term is
///
///   f_c = sum over bodies b of max(0, 1 - d_b / separation_b)^2, d_b the closest approach of
///         the member and b moving linearly between the step ends (so that a fast crossing is not
///         missed between samples)
///       + sum over buildings and steps h of max(0, 1 - c(p(h)) / static_margin)^2,
///
/// added to the fitness with `clearance_weight`; zero wherever the member keeps its distances, so
/// it leaves the paper's fitness untouched in open formations.
struct Clearances {
  struct Body {
    Vec2 start{0, 0};  ///< where it is now
    /// [h - 1], h = 1..its horizon (at most 64 steps); owned by the caller, which keeps it alive
    /// while the fitness is evaluated (the planner's predictions, shared by every member).
    const std::vector<Vec2>* path = nullptr;
    double separation = 0.0;  ///< m, centre to centre
    bool straight_on = false;  ///< the candidate is continued straight after its first step
    /// Optional second prediction, [h - 1] as `path`: the body keeps turning at its arc's
    /// curvature. When set, the candidate continued at its own curvature is checked against it too
    /// (over the candidate's horizon) and the closer approach of the two predictions counts.
    const std::vector<Vec2>* turning_path = nullptr;
    double weight = 1.0;  ///< multiplies this body's share of f_c
    /// m. 0: the shortfall counts as a fraction of the separation, max(0, 1 - d / separation);
    /// > 0: in units of this many metres, max(0, separation - d) / ramp (a steep wall for a large
    /// separation such as D_obs, where a fraction would make a metre inside nearly free).
    double ramp = 0.0;
    /// The shortfall counts at most this much (a safeguard kept softly must not outweigh contact
    /// with a building or another body, which count without a cap).
    double cap = std::numeric_limits<double>::infinity();
    /// s. 0: the closest approach over the horizon counts. > 0: the worst step does, each step's
    /// shortfall squared weighted by min(1, urgency / t), t the time at the end of that step (a
    /// shortfall predicted far ahead, from a straight-line prediction, counts less than one soon).
    double urgency = 0.0;
    /// With `straight_on` and the options' speed_trend: the candidate keeps changing its speed as
    /// in its first step (FitnessOptions::speed_trend) against this body.
    bool speed_trend = false;
    /// m/s. > 0 (a `straight_on` body): lingering beside it costs too. When the candidate comes
    /// within separation + linger_band of the body over the horizon, and its straight flight at
    /// the horizon's end moves relative to the body slower than this, it adds
    /// linger_weight (1 - v_rel / linger_speed)^2: flying along with an obstacle (running ahead of
    /// one as fast) never ends the encounter, slowing down or stepping aside does.
    double linger_speed = 0.0;
    double linger_band = 0.0;   ///< m
    double linger_weight = 0.0;
  };
  std::vector<Body> bodies;
  struct Wall {
    Vec2 point{0, 0};   ///< nearest point of the building's surface
    Vec2 normal{1, 0};  ///< unit, pointing away from the building
  };
  std::vector<Wall> walls;
  /// m per step: the motion of the frame in which the clearance term also boxes the candidate's
  /// and each body's paths (with skip_apart_bodies; for the bodies whose box there is the
  /// smaller): seen from a frame that moves with them, bodies flying in formation with the member
  /// keep small boxes, and a body whose box of the moment stays farther than its separation from
  /// the candidate's is skipped. Only the term's speed depends on it, never its value (the
  /// swarm's mean velocity times dt serves best).
  Vec2 drift{0, 0};
};

class ArcFitness {
 public:
  /// `level` is z = Phi(p0) + delta Phi; `previous_heading` is the end heading of the previous arc;
  /// `length` is the arc length L and `duration` the step's dt. Not for use by several threads at
  /// once (a small memo of the vehicle's powers is kept).
  ArcFitness(const EnvironmentField& field, const Vec2& start, double previous_heading,
             double level, double length, double duration, const FitnessOptions& options,
             const Clearances* clearances = nullptr);

  double energyTerm(double omega, double kappa) const { return energyTerm(omega, kappa, speed()); }
  double safetyTerm(double omega, double kappa) const { return safetyTerm(omega, kappa, speed()); }
  /// f_c of the candidate continued over the horizon (0 without clearances).
  double clearanceTerm(double omega, double kappa) const {
    return clearanceTerm(omega, kappa, speed());
  }
  double operator()(double omega, double kappa) const { return (*this)(omega, kappa, speed()); }

  /// The same terms for a candidate that also chooses its speed (m/s; its arc is speed * duration
  /// long). At the constructor's length / duration they are the two-argument forms.
  double energyTerm(double omega, double kappa, double speed) const;
  double safetyTerm(double omega, double kappa, double speed) const;
  double clearanceTerm(double omega, double kappa, double speed) const;
  double operator()(double omega, double kappa, double speed) const;
  /// The speed cost alone (0 unless the options give a vehicle and a cruise speed).
  double speedCost(double speed) const;
  /// The speed of the constructor's arc, length / duration.
  double speed() const { return duration_ > 0.0 ? length_ / duration_ : 0.0; }

  /// The smoothed edge response at q and time t, in [0, 1]; inside a forbidden area minus the
  /// depth (fraction of D_s), in [-1, 0).
  double edgeResponse(const Vec2& q, double t) const;

  /// How many times the clearance term has skipped a body for its bounding box so far.
  std::size_t bodiesSkippedApart() const { return skipped_apart_; }
  /// How many steps of the bodies compared the clearance term has skipped as apart so far.
  std::size_t stepsSkippedApart() const { return steps_skipped_; }
  /// How many clearance bodies no candidate up to speed_bound can reach (skipped by the term).
  std::size_t bodiesBeyondReach() const {
    return std::size_t(std::count(beyond_.begin(), beyond_.end(), char(1)));
  }

 private:
  const EnvironmentField& field_;
  Vec2 start_;
  double previous_heading_, level_, length_, duration_;
  FitnessOptions options_;
  const Clearances* clearances_;
  double inv_two_sigma2_;
  /// The edge response given the field's value and forbidden depth at a point and the squared
  /// slope the edge is measured with (edgeResponse, and the safety term's batches).
  double edgeOf(double value, double depth, double g2) const;
  /// The paper's proxy: the turning weighted by the bank angle's sine, per turn_reference.
  double proxyTurning(double jump, double kappa, double length, double speed) const;
  /// The speed cost given straight flight's power at `speed` (W).
  double speedCost(double speed, double straight_power) const;

  double energy_unit_ = 0.0;     ///< J: the reference jump's energy (power model)
  double cruise_power_ = 0.0;    ///< W: straight flight at cruise speed
  /// Per clearance body: true when no candidate up to speed_bound can come within its reach.
  std::vector<char> beyond_;
  /// Per clearance body: the bounding boxes of its path and of its turning path (each with its
  /// start, over the steps the term compares), and whether a candidate whose own paths' boxes are
  /// farther than its separation from them may skip it (not for a lingering body: see the
  /// constructor).
  struct BodyBox {
    Box path, turning;
    /// The same in the drifting frame (Clearances::drift; Box::drifting), and whether they are
    /// the smaller (a body flying with the swarm; an obstacle crossing it is not tested there).
    Box path_drifting, turning_drifting;
    bool drifts = false;
    bool skippable = false;
  };
  std::vector<BodyBox> boxes_;
  mutable std::size_t skipped_apart_ = 0;
  mutable std::size_t steps_skipped_ = 0;
  /// The longest straight-on path, in steps, any clearance body compares with (at least 1).
  int straight_count_ = 1;
  /// The vehicle's powers at the last few speeds asked for (the PSO's particles often sit at the
  /// same bound): made once per speed, the same values as made each time.
  static constexpr std::size_t kSpeedMemo = 4;
  mutable EnergyModel::SpeedPowers speed_memo_[kSpeedMemo];
  mutable std::size_t speed_memo_used_ = 0, speed_memo_next_ = 0;
  /// The powers at `speed`, from the memo or made (then `solved`, with the power of the arc at
  /// `curvature` in `arc_power`, its thrust solved alongside the speed's two).
  const EnergyModel::SpeedPowers& powersAt(double speed, double curvature, bool& solved,
                                           double& arc_power) const;
  /// Whether the body stays beyond `reach` of every candidate up to speed_bound over n steps.
  bool beyondReach(const std::vector<Vec2>& path, const Vec2& from, int n, double reach) const;
};

}  // namespace e2coop
