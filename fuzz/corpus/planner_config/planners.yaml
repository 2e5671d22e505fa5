# The project's default planner configuration (INTERFACES.md, "Planner configuration"). Every key
# other than `type` is a parameter the planner declares; `e2coop planners` lists them with their
# defaults, ranges and meanings. Without `plugins:`, every module found is loaded.
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  # The baselines with their calibrated defaults (docs/baselines.md: calibrated against the paper's
  # observations in the front and side scenarios, v_obs 0..10 m/s; FFPSO ~26 m from the obstacle at
  # low v_obs, PPSO ~16 m).
  FFPSO:
    type: baselines/FFPSO
  PPSO:
    type: baselines/PPSO
