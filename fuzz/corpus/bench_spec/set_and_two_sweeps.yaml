name: two_sweeps
scenario: /abs/scenario.yaml
config: planners.yaml
planners: [E2Coop, PPSO]
runs: 2
seed: 42
time_limit: 2.5
set:
  swarm.count: 4
  obstacles[0].position: [120, 3]
  planner.lambda1: 0.4
sweep:
  obstacles[0].speed: [0, 5, 10]
  safety.d_obs: [6, 12]
  planner.lambda2: [0.1, 1e-3]
