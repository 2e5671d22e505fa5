# shield_recover measured on the campaign (benchmarks/RESULTS.md, "2026-12-21 (afternoon)"):
# where no candidate keeps an escape with shield_margin, win the margin back.
#   e2coop campaign --count 1000 --seed 1 --config benchmarks/tuning/shield_recover.yaml [--degraded]
# (the default E2Coop of the same build is the comparison: add its rows with --planners, or fly
# `--planners E2Coop` into another directory)
planner_configs:
  E2Coop-recover:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_recover: 1
    shield_recover_tolerance: 0
