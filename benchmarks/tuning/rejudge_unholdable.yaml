# shield_rejudge_unholdable measured on the campaign (benchmarks/RESULTS.md, "2026-12-21
# (morning)"; left off). The rows of that section were flown with shield_lost_tolerance 1, the
# default then; add `shield_lost_tolerance: 1` to both to repeat them.
#   e2coop campaign --count 1000 --seed 1 --config benchmarks/tuning/rejudge_unholdable.yaml
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  E2Coop-rejudge-unholdable:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_rejudge_unholdable: 1
