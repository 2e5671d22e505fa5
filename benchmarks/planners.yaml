# The project's default planner configuration (INTERFACES.md, "Planner configuration"). Every key
# other than `type` is a parameter the planner declares; `e2coop planners` lists them with their
# defaults, ranges and meanings. Without `plugins:`, every module found is loaded.
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  # The baselines held to the scenario's safety requirement, as E2Coop is (docs/baselines.md, "Fair
  # baselines"): safety.d_obs from the obstacle's surface, no step into a body they can see. Every
  # comparison outside benchmarks/paper/ is against these.
  FFPSO:
    type: baselines/FFPSO
  PPSO:
    type: baselines/PPSO
  # The calibrated paper behaviour (docs/baselines.md, "Calibration"): FFPSO ~26 m, PPSO ~16 m from
  # the obstacle's centre at low v_obs, whatever D_obs and the obstacle's radius. Used by the
  # reproductions of the paper's figures in benchmarks/paper/.
  FFPSO-paper:
    type: baselines/FFPSO
    fair_safety: 0
  PPSO-paper:
    type: baselines/PPSO
    fair_safety: 0
  # OMPL's planners, receding-horizon (planners/replanning): each avoiding member replans in a local
  # Dubins window every step under a 5 ms budget; the optimising ones use the energy objective.
  RRTConnect:
    type: ompl/RRTConnect
  RRTstar:
    type: ompl/RRTstar
  InformedRRTstar:
    type: ompl/InformedRRTstar
  BITstar:
    type: ompl/BITstar
  PRMstar:
    type: ompl/PRMstar
