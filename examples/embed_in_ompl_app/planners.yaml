# The application picks its planner by name from here, as a MoveIt user picks one from
# ompl_planning.yaml. Swap E2Coop for any other configured planner without recompiling.
plugins: [e2coop_planners]
planner_configs:
  E2Coop:
    type: e2coop/E2Coop
    lambda1: 0.5
