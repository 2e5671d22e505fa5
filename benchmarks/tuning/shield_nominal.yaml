# shield_nominal measured on the campaign (benchmarks/RESULTS.md, "2026-12-21 (afternoon)"): the
# default and the guidance flying every nominal member (the earlier behaviour), side by side.
#   e2coop campaign --count 1000 --seed 1 --config benchmarks/tuning/shield_nominal.yaml [--degraded]
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  E2Coop-guidance-flies-nominal:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_nominal: 0
