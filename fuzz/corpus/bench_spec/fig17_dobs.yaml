# Paper Fig. 17, impact of D_obs (obstacle in front, 3 repetitions as the paper): E2Coop's energy
# grows with the safeguard distance.
name: fig17_dobs
scenario: ../scenarios/obstacle_in_front.yaml
config: ../planners.yaml
planners: [E2Coop]
runs: 3
seed: 1
sweep:
  safety.d_obs: [6, 10, 14, 18, 22, 26]
