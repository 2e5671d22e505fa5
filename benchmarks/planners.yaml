# The project's default planner configuration (INTERFACES.md, "Planner configuration"). Every key
# other than `type` is a parameter the planner declares; `e2coop planners` lists them with their
# defaults and ranges.
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.3
