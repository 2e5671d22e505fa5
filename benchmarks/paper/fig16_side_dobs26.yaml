# Paper Fig. 16 (obstacle on side), the FFPSO-matched setting: the paper ran E2Coop with D_obs = 26 m,
# the distance FFPSO's trajectories kept, to compare the two at equal safety (fig16_side.yaml is the
# PPSO-matched 16 m). FFPSO and PPSO do not use D_obs; it changes E2Coop's field and the metrics'
# violation threshold.
name: fig16_side_dobs26
scenario: ../scenarios/obstacle_on_side.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO-paper]
runs: 10
seed: 1
sweep:
  obstacles[0].speed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  safety.d_obs: [26]
