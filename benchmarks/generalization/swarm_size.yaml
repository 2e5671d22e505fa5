# Family 4, swarm size N = 2..20 on the circle of radius 20 m (20 members are 6.3 m apart), the
# obstacle at 5 m/s crossing from the right (90 deg) and head-on (180 deg). The paper flies N = 5
# (and 2..10 for D_v2v in Fig. 17); the dense swarms test the separation and the adjustment layer.
name: gen_swarm_size
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  swarm.count: [2, 5, 10, 15, 20]
  obstacles[0].heading_deg: [90, 180]
