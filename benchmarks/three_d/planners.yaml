# The 3-D studies' planners (issue 19): E2Coop with its vertical choice (the default), the same in
# the horizontal plane only, and the fair baselines, which plan in the plane. The values are
# benchmarks/planners.yaml's.
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
  E2Coop-planar:
    type: e2coop/E2Coop
    lambda1: 0.5
    vertical_avoidance: 0
  FFPSO:
    type: baselines/FFPSO
  PPSO:
    type: baselines/PPSO
