planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    [lambda1]: 0.3
