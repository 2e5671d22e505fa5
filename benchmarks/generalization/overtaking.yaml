# Family 1, angle 0: the obstacle moves in the swarm's direction (crossing angle 0 deg). Below ratio 1
# the swarm overtakes it from behind; above ratio 1 it overtakes the swarm from behind (it starts
# behind the swarm, outside R_d). Ratio 1 is left out: an obstacle flying with the swarm never meets
# it. The closing speed is only |1 - ratio| x 10 m/s, so the obstacle starts 100 m from the centre and
# the route is 600 m long (meeting after 5..40 s, 50..400 m).
name: gen_overtaking
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
set:
  obstacles[0].intercept_distance: 100
  swarm.destination: [600, 0]
sweep:
  obstacles[0].speed: [2.5, 5, 7.5, 12.5, 15, 20]
  obstacles[0].heading_deg: [0]
