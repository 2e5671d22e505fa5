# Family 6, the obstacle's body radius 0.5..20 m (the paper's obstacle is point-like), the obstacle at
# 5 m/s crossing from the right (90 deg) and head-on (180 deg). A 20 m body on a collision course
# with the swarm centre is as wide as the formation; D_obs is kept from the body's surface.
name: gen_obstacle_radius
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  obstacles[0].radius: [0.5, 2, 5, 10, 20]
  obstacles[0].heading_deg: [90, 180]
