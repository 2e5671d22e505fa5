#!/usr/bin/env bash
# Re-flies the configurations of benchmarks/tuning/README.md ("What was tried" and "Sensitivity")
# on the training seeds 1-2 and prints both tables (tune.py's full per-family form).
#   bash benchmarks/tuning/search_log.sh [BUILD_DIR]        (default build/; about 7 minutes on 2 cores)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build}"
cd "$here"
tune=(/usr/bin/python3 benchmarks/tuning/tune.py "$build" --runs 2)
# Before the extensions (issue-12 planner), then one extension more per row, in the order built.
earlier="speed_choice=0 power_energy=0 release_clear=0 pass_behind=0 turn_reference_deg=360 contact_weight=1"
"${tune[@]}" \
  --variant earlier $earlier keep_d_obs=0 \
  --variant +keep_d_obs $earlier obstacle_horizon=4 obstacle_weight=4 \
  --variant +release speed_choice=0 power_energy=0 pass_behind=0 turn_reference_deg=360 obstacle_horizon=4 obstacle_weight=4 contact_weight=1 \
  --variant +speed power_energy=0 pass_behind=0 turn_reference_deg=360 obstacle_horizon=4 obstacle_weight=4 contact_weight=1 \
  --variant +pass_behind power_energy=0 turn_reference_deg=360 obstacle_horizon=4 obstacle_weight=4 contact_weight=1 \
  --variant +horizon8 power_energy=0 turn_reference_deg=360 obstacle_weight=4 contact_weight=1 \
  --variant +power turn_reference_deg=360 obstacle_weight=4 contact_weight=1 \
  --variant +turn_ref180 obstacle_weight=4 contact_weight=1 \
  --variant +weight2 contact_weight=1 \
  --variant no_speed speed_choice=0 \
  --variant proxy power_energy=0 \
  --variant no_release release_clear=0 \
  --variant escape90 escape_turn_deg=90 \
  --variant ramp2_urgency2 d_obs_ramp=2 d_obs_urgency=2 \
  --variant speed_trend1 speed_trend=1 \
  --variant speed_trend2 speed_trend=2 \
  --variant lambda0.6 lambda1=0.6
"${tune[@]}" --sensitivity lambda1,turn_reference_deg,obstacle_weight,obstacle_horizon,d_obs_margin,min_speed_ratio,max_acceleration,release_horizon,clearance_weight,edge_width,max_heading_jump_deg,contact_weight
