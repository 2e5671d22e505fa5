plugins: [e2coop_planners, example_planners]
planner_configs:
  Evade:
    type: example/Evade
    turn_rate_deg: 40
  E2Coop:
    type: e2coop/E2Coop
