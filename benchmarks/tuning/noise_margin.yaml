# shield_noise_margin measured on the degraded campaign (benchmarks/RESULTS.md, "2026-12-21
# (morning)"; left off): the defaults beside three margins. The rows of that section were flown
# with shield_lost_tolerance 1, the default then; add `shield_lost_tolerance: 1` to each to repeat them.
#   e2coop campaign --count 1000 --seed 1 --degraded --config benchmarks/tuning/noise_margin.yaml
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  N05:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_noise_margin: 0.5
  N10:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_noise_margin: 1.0
  N15:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_noise_margin: 1.5
