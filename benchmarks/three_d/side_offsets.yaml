# 3-D (issue 19): the paper's "obstacle on side" crossing flown at 50 m, the obstacle crossing at
# 2, 5 and 10 m/s from 15 m below to 15 m above the swarm's plane (D_a = 30 m, the safeguard 16 m
# horizontally and 16 m vertically: a sphere). E2Coop-vertical with the experimental vertical
# choice, E2Coop (its defaults) in the plane, and the fair baselines (in the plane).
name: side_offsets_3d
scenario: ../scenarios/obstacle_on_side.yaml
config: planners.yaml
planners: [E2Coop-vertical, E2Coop, FFPSO, PPSO]
runs: 2
seed: 1
set:
  swarm.altitude: 50
sweep:
  obstacles[0].speed: [2, 5, 10]
  obstacles[0].altitude: [35, 45, 50, 55, 65]
