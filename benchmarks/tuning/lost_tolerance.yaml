# The experiment of benchmarks/RESULTS.md, "2026-12-21 (morning)": E2Coop as configured by default
# (shield_lost_tolerance 0.25 since then) beside the same planner with the earlier tolerance, 1 m:
# where no escape is left, how much closer than the best candidate's escape the planned arc's may
# come before the shield overrides it.
#   e2coop campaign --count 500 --seed 70501 --config benchmarks/tuning/lost_tolerance.yaml [--degraded]
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  E2Coop-lost-1:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_lost_tolerance: 1
