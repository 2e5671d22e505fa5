# Family 3, cruise speed v_s = 5..15 m/s (the paper flies 10 m/s), the obstacle at 5 m/s crossing from
# the right (90 deg) and head-on (180 deg). The obstacle's start adapts (intercept_distance), so it
# meets the swarm centre at every cruise speed; a faster swarm has less time between D_a and the
# obstacle, and its turns cost more (turning energy grows with v^2).
name: gen_cruise_speed
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  swarm.speed: [5, 7.5, 10, 12.5, 15]
  obstacles[0].heading_deg: [90, 180]
