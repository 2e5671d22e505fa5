# Family 1, obstacle-to-swarm speed ratio x crossing angle. The swarm flies at 10 m/s on course 0 deg;
# obstacles[0].speed 0..20 m/s is the speed ratio 0..2 (ratio = speed / 10), obstacles[0].heading_deg
# is the crossing angle, the obstacle's direction of motion relative to the swarm's course:
# 180 = head-on, 90 = crossing from the swarm's right to its left, 30 = nearly the same direction
# (the swarm catches a slower obstacle up; a faster one comes from behind at a shallow angle).
# intercept_distance (150 m, scenarios/encounter.yaml) puts the obstacle on a collision course with
# the swarm centre for every combination, meeting it 4..29 s (40..290 m) into the flight.
# Angle 0 (same direction) is overtaking.yaml: at ratio 1 and angle 0 the obstacle flies with the
# swarm and never meets it (the loader refuses that point), so it cannot sit in this product.
# Ratio 0 is a standing obstacle on the path: its six angle points are the same encounter.
name: gen_speed_angle
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  obstacles[0].speed: [0, 5, 10, 15, 20]
  obstacles[0].heading_deg: [30, 60, 90, 120, 150, 180]
