# Paper Fig. 17, impact of lambda1 (obstacle in front, 3 repetitions): lambda1 <= 0.1 gives many
# turnings and small member distances, lambda1 > 0.4 is stable, 0.9 failed in the paper.
name: fig17_lambda
scenario: ../scenarios/obstacle_in_front.yaml
config: ../planners.yaml
planners: [E2Coop]
runs: 3
seed: 1
sweep:
  planner.lambda1: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
