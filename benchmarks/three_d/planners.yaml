# The 3-D studies' planners (issue 19): E2Coop as configured by default (in the horizontal plane),
# the same with its experimental vertical choice, and the fair baselines, which plan in the plane.
# The values are benchmarks/planners.yaml's.
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  E2Coop-vertical:
    type: e2coop/E2Coop
    lambda1: 0.5
    vertical_avoidance: 1
  FFPSO:
    type: baselines/FFPSO
  PPSO:
    type: baselines/PPSO
