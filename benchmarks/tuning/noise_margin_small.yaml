# shield_noise_margin at 0.1 and 0.2 m with shield_recover (benchmarks/RESULTS.md, "2026-12-21
# (afternoon)"); the margin is kept only from a track whose view has jumped, so only degraded
# flights can change.
#   e2coop campaign --count 1000 --seed 1 --degraded --config benchmarks/tuning/noise_margin_small.yaml
planner_configs:
  E2Coop-noise-0.1:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_noise_margin: 0.1
  E2Coop-noise-0.2:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_noise_margin: 0.2
