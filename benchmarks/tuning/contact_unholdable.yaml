# The experiment of benchmarks/RESULTS.md, "2026-12-21: the shield guards unholdable encounters
# against contact": E2Coop as configured by default (shield_contact_unholdable 1 since then) beside
# the same planner with the earlier default, where the safeguard shield does not guard at all the
# obstacles it does not guard for D_obs.
#   e2coop campaign --count 1000 --seed 1 --config benchmarks/tuning/contact_unholdable.yaml
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  E2Coop-no-contact:
    type: e2coop/E2Coop
    lambda1: 0.5
    shield_contact_unholdable: 0
