# 3-D, first part (issue 19): the head-on encounter of obstacle_in_front_3d.yaml with the obstacle
# passing 0-40 m above the swarm's plane. Every planner still plans in the plane, so this measures
# what a planar planner costs and keeps when the encounter has a vertical offset: from 25 m up the
# obstacle is outside D_a as the safeguard counts it (vertical offsets twice, d_obs / d_obs_vertical)
# and nobody should need to avoid.
name: front_offsets_3d
scenario: ../scenarios/obstacle_in_front_3d.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 3
seed: 1
sweep:
  obstacles[0].altitude: [50, 55, 60, 65, 70, 75, 90]
