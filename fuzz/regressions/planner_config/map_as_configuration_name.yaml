planner_configs:
  ? {a: 1}
  : {type: e2coop/E2Coop}
