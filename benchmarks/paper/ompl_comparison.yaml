# E2Coop against OMPL's planners in the same closed loop (receding-horizon replanning), obstacle in
# front: energy, safety and planning time. OMPL's planners work under a wall-clock budget, so their
# figures vary from run to run and with the machine's load.
name: ompl_comparison
scenario: ../scenarios/obstacle_in_front.yaml
config: ../planners.yaml
planners: [E2Coop, RRTConnect, RRTstar, InformedRRTstar, BITstar, PRMstar]
runs: 3
seed: 1
sweep:
  obstacles[0].speed: [0, 5, 10]
