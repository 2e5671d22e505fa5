# Paper Fig. 16 (obstacle on side): as fig16_front, the obstacle starting at the left-front and
# moving perpendicular to the swarm's velocity.
name: fig16_side
scenario: ../scenarios/obstacle_on_side.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO-paper, PPSO-paper]
runs: 10
seed: 1
sweep:
  obstacles[0].speed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
