# How shield_lost_tolerance was chosen (benchmarks/RESULTS.md, "2026-12-21 (morning)"): the two
# tolerances tried beside the earlier 1 m, on the tuning range.
#   e2coop campaign --count 1000 --seed 1 --config benchmarks/tuning/lost_tolerance_search.yaml [--degraded]
planner_configs:
  E2Coop-lost-0.25:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_lost_tolerance: 0.25
  E2Coop-lost-0:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_lost_tolerance: 0
