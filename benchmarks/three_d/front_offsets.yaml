# 3-D (issue 19): the head-on encounter of obstacle_in_front_3d.yaml with the obstacle passing
# 20 m below to 40 m above the swarm's plane, avoided from D_a = 30 m. From 20 m off the plane the
# obstacle stays outside D_a as the safeguard counts it (vertical offsets twice: d_obs 16 m,
# d_obs_vertical 8 m) and nobody avoids. Nearer, E2Coop-vertical (the experimental vertical
# choice) passes over or under where that keeps the safeguard (from 10 m off it only has to hold
# its altitude) and goes round where there is no time to climb; E2Coop (its defaults) and the
# baselines plan in the plane.
name: front_offsets_3d
scenario: ../scenarios/obstacle_in_front_3d.yaml
config: planners.yaml
planners: [E2Coop-vertical, E2Coop, FFPSO, PPSO]
runs: 3
seed: 1
sweep:
  obstacles[0].altitude: [30, 40, 45, 50, 55, 60, 65, 70, 90]
