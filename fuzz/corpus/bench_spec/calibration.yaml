# The baselines' calibration table (docs/baselines.md): each planner once per obstacle speed, in the
# paper's two scenarios. Run twice, once per scenario:
#   e2coop bench benchmarks/calibration.yaml --out results/calibration_front
#   e2coop bench benchmarks/calibration.yaml --out results/calibration_side \
#     (with scenario: scenarios/obstacle_on_side.yaml)
name: calibration_front
scenario: scenarios/obstacle_in_front.yaml
config: planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 1
seed: 1
sweep:
  obstacles[0].speed: [0, 2, 4, 6, 8, 10]
