plugins: [e2coop_planners, e2coop_baselines]
planner_configs:
  E2Coop: {type: e2coop/E2Coop, lambda1: 0.3, lambda2: 1e-2, use_field: true}
  FFPSO:
    type: baselines/FFPSO
    particles: 40
    inertia: -0.5
  "weird name": {type: x/Y, p: .5}
