# Paper Fig. 17, impact of D_v2v for N = 2..10 on a circle of radius tau = 20 m (obstacle in front,
# 3 repetitions): the paper finds D_v2v matters from N = 6.
name: fig17_dv2v_tau20
scenario: ../scenarios/obstacle_in_front.yaml
config: ../planners.yaml
planners: [E2Coop]
runs: 3
seed: 1
set:
  swarm.radius: 20
sweep:
  swarm.count: [2, 4, 6, 8, 10]
  safety.d_v2v: [0.5, 2, 4]
