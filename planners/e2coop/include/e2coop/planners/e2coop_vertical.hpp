#pragma once
// E2Coop in 3-D, its vertical choice (issue 19; docs/e2coop.md, "3-D"): whether an avoiding member
// passes its threats over or under them rather than round them, priced by the vehicle's power
// model. A core free of framework types beyond the plain states (types.hpp) and the energy model:
// tested directly (tests/test_three_d.cpp).
//
// The member is taken to fly on as its guidance would (straight on at its speed and heading); each
// threat at constant velocity. A threat is in conflict when the member's straight path passes it
// horizontally within its safeguard (D_obs plus both radii); during the window of the pass the
// member must then be D_obs_vertical (plus the radii, a cylinder's half height and `margin`) above
// or below it. Over needs the highest such altitude of every conflict, under the lowest; each is
// possible when it lies in the altitude band and the member, at its vertical limits (accelerating
// from its climb rate to its climb or descent rate), gets there before the first window opens.
//
// Energy, from the power model at the member's speed:
//  - vertical: climbing (or descending) the height at the vehicle's rate, and back again after
//    the pass: (P(v, 0, w) - P(v, 0, 0)) |dz| / w for each way;
//  - round: the least lateral offset that clears every conflict horizontally (D_obs plus the radii
//    less the miss distance), flown as a smooth jog (half a cosine out by the first pass, the same
//    back): the power above straight flight at each step's curvature, plus straight flight's power
//    over the extra length.
// The estimate of going round is a model of the manoeuvre, not E2Coop's own plan (which the field
// and the search decide step by step); the choice is the cheaper of the two.

#include <limits>
#include <vector>

#include "e2coop/energy.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

struct VerticalLimits {
  double time_step = 0.2;      ///< s
  double d_obs = 16.0;         ///< m, horizontal safeguard from an obstacle's surface
  double d_obs_vertical = 16;  ///< m, vertical safeguard
  double uav_radius = 0.3;     ///< m
  double floor = 0.0, ceiling = 1e300;  ///< m, the altitude band
  double margin = 1.0;         ///< m, kept beyond the vertical safeguard
  double max_climb_rate = 5.0, max_descent_rate = 3.0, max_vertical_accel = 2.0;  ///< vehicle
};

struct VerticalChoice {
  bool conflict = false;   ///< some threat passes within its horizontal safeguard
  bool vertical = false;   ///< pass over or under (else round, or nothing to do)
  double target = 0.0;     ///< m, the altitude to hold through the passes (vertical)
  double deadline = 0.0;   ///< s, when the first window opens
  double vertical_energy = 0.0;  ///< J, the cheaper of over and under (infinite: neither possible)
  double round_energy = 0.0;     ///< J, the estimate of going round
  bool over = false;       ///< the vertical option is over (else under)
};

/// The choice for `member` (its altitude and climb rate included) against `threats`. With
/// `guided_heading` (rad; NaN: none) the member is also taken to fly straight on that heading (the
/// way its guidance turns it): a threat either path passes within its safeguard is a conflict,
/// over both windows.
VerticalChoice chooseVertical(const UavState& member, const std::vector<ObstacleState>& threats,
                              const VerticalLimits& limits, const EnergyModel& model,
                              double guided_heading = std::numeric_limits<double>::quiet_NaN());

/// The time (s) member at climb rate w0 needs to change its altitude by dz at its limits (the
/// rate capped by the climb or descent rate, changed by at most the acceleration per second), in
/// whole time steps; infinite when it cannot.
double verticalReachTime(double dz, double w0, const VerticalLimits& limits);

/// The estimate of going round (J above straight flight): a lateral jog of `offset` m at `speed`,
/// out over `t_out` s and back over as long.
double roundEnergy(double offset, double speed, double t_out, double time_step,
                   const EnergyModel& model);

}  // namespace e2coop
