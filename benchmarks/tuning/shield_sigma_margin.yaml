# shield_sigma_margin measured on the degraded campaign (benchmarks/RESULTS.md, "2026-12-21
# (evening)"): the shield keeps k standard deviations of a track's position beyond shield_margin.
#   e2coop campaign --count 1000 --seed 1 --degraded --config benchmarks/tuning/shield_sigma_margin.yaml \
#     --planners E2Coop-sigma1,E2Coop-sigma2,E2Coop-sigma3
# Under perfect sensing a position has no uncertainty, and every setting flies as 0.
planner_configs:
  E2Coop-sigma1:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_sigma_margin: 1
  E2Coop-sigma2:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_sigma_margin: 2
  E2Coop-sigma3:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_sigma_margin: 3
