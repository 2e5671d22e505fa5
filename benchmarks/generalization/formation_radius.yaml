# Family 2, formation radius: five UAVs on a circle of radius tau = 8 m (neighbours 9.4 m apart) to
# 40 m (47 m apart; the formation is wider than D_a = 30 m), against an obstacle at 5 m/s crossing
# from the right (heading 90 deg) and head-on (180 deg). The paper flies tau = 20 m only.
name: gen_formation_radius
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  swarm.radius: [8, 12, 20, 30, 40]
  obstacles[0].heading_deg: [90, 180]
