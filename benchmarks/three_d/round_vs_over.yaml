# 3-D (issue 19): round versus over. The head-on encounter of obstacle_in_front_3d.yaml avoided
# from D_a = 60 m (R_d = 80 m; at the default 30 m there is no time to climb the safeguard's
# height), the obstacle 0-8 m above the swarm's plane, flown by two vehicles: the consumer
# quadcopter (1.4 kg) and the industrial one (7.1 kg, whose climbing costs five times as much).
# E2Coop-vertical chooses between going round and passing over or under by the power model
# (e2coop_vertical.hpp); E2Coop (its defaults) stays in the plane; the baselines plan in the plane.
name: round_vs_over
scenario: ../scenarios/obstacle_in_front_3d.yaml
config: planners.yaml
planners: [E2Coop-vertical, E2Coop, FFPSO, PPSO]
runs: 3
seed: 1
set:
  sensing.detection_range: 80
  sensing.avoid_distance: 60
sweep:
  swarm.vehicle: [quad_consumer, quad_industrial]
  obstacles[0].altitude: [50, 52, 54, 56, 58]
