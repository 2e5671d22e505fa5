#!/usr/bin/env bash
# Regenerates every figure and table of benchmarks/RESULTS.md: the paper's Figs. 11, 16 and 17 and
# the comparison with OMPL's planners, into results/ (logs, results.db, summary.csv, figures), and
# copies the figures RESULTS.md shows into benchmarks/figures/.
#   bash benchmarks/reproduce.sh [BUILD_DIR]      (default build/)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bin="${1:-build}/bin/e2coop"
py=/usr/bin/python3   # Debian's matplotlib lives there
figures=benchmarks/figures
mkdir -p "$figures" results

for f in fig16_front fig16_side fig16_front_dobs26 fig16_side_dobs26 fig16_front_early fig16_side_early fig17_dobs fig17_dv2v_tau20 fig17_dv2v_tau10 fig17_lambda; do
  rm -rf "results/$f"
  "$bin" bench "benchmarks/paper/$f.yaml" --out "results/$f" --plot | tee "results/$f.txt"
done
if [ -f benchmarks/paper/ompl_comparison.yaml ]; then
  rm -rf results/ompl_comparison
  "$bin" bench benchmarks/paper/ompl_comparison.yaml --out results/ompl_comparison --plot --jobs 1 |
    tee results/ompl_comparison.txt
fi

# Fig. 11: the demonstration flights over the field's contours.
for demo in demo_single demo_double; do
  rm -rf "results/$demo"
  "$bin" run "benchmarks/scenarios/$demo.yaml" --planner E2Coop --out "results/$demo" \
    --field-at 6 --field-at 9 > "results/$demo.txt"
  "$py" benchmarks/plot_demo.py "results/$demo" "$figures/fig11_$demo.png"
done

cp results/fig16_front/figures/turning_energy_vs_obstacles0_speed.png "$figures/fig16_front_energy.png"
cp results/fig16_side/figures/turning_energy_vs_obstacles0_speed.png "$figures/fig16_side_energy.png"
cp results/fig16_front/figures/min_obstacle_distance_vs_obstacles0_speed.png "$figures/fig16_front_distance.png"
cp results/fig16_side/figures/min_obstacle_distance_vs_obstacles0_speed.png "$figures/fig16_side_distance.png"
cp results/fig17_dobs/figures/turning_energy_vs_safety_d_obs.png "$figures/fig17_dobs_energy.png"
cp results/fig17_lambda/figures/turning_energy_vs_planner_lambda1.png "$figures/fig17_lambda_energy.png"
cp results/fig17_lambda/figures/min_obstacle_distance_vs_planner_lambda1.png "$figures/fig17_lambda_distance.png"
cp results/fig17_dv2v_tau20/figures/turning_energy_vs_swarm_count.png "$figures/fig17_dv2v_tau20_energy.png"
cp results/fig17_dv2v_tau10/figures/turning_energy_vs_swarm_count.png "$figures/fig17_dv2v_tau10_energy.png"
if [ -d results/ompl_comparison ]; then
  cp results/ompl_comparison/figures/turning_energy_vs_obstacles0_speed.png "$figures/ompl_energy.png"
  cp results/ompl_comparison/figures/plan_time_mean_us_vs_obstacles0_speed.png "$figures/ompl_plan_time.png"
  cp results/ompl_comparison/figures/min_obstacle_distance_vs_obstacles0_speed.png "$figures/ompl_distance.png"
fi
echo "reproduce.sh: figures in $figures, data in results/"
