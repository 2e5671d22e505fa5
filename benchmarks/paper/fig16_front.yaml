# Paper Fig. 16 (obstacle in front): turning energy against the obstacle's speed, E2Coop against
# the baselines, 10 repetitions. E2Coop flies with D_obs = 16 m (PPSO's observed distance); see
# fig16_front_dobs26.yaml for the FFPSO-matched 26 m.
name: fig16_front
scenario: ../scenarios/obstacle_in_front.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO-paper, PPSO-paper]
runs: 10
seed: 1
sweep:
  obstacles[0].speed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
