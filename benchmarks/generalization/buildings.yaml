# Family 8, buildings (static obstacles, FCL boxes and cylinders 30-40 m tall) on the route where the
# dynamic obstacle (5 m/s) meets the swarm: head-on at x = 100 m, or crossing from the right (90 deg)
# at x = 134 m. The members at y = 0, +-11.8 and +-19 m. Layouts (each value is the whole
# `static_obstacles` list; tables.py shows it by its shapes):
#   none         the reference
#   1 cylinder   a tower (r = 8 m) on the path at x = 120 m
#   2 box        a gate: two blocks (x 100..140 m) leaving a 50 m gap (y -25..25 m) on the path
#   4 box        a street canyon: walls at |y| >= 30 m from x = 60 to 200 m, a 20 m cross street at
#                x = 120..140 m
#   6 cylinder   scattered towers (r = 5 m) on and beside the path, x = 80..230 m
# The nominal guidance (the same for every planner) keeps members off buildings; planners differ in
# how they avoid the dynamic obstacle among them.
name: gen_buildings
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  static_obstacles:
    - []
    - [{type: cylinder, center: [120, 0], radius: 8, height: 40}]
    - [{type: box, center: [120, 45], size: [40, 40, 30]},
       {type: box, center: [120, -45], size: [40, 40, 30]}]
    - [{type: box, center: [90, 40], size: [60, 20, 30]},
       {type: box, center: [90, -40], size: [60, 20, 30]},
       {type: box, center: [170, 40], size: [60, 20, 30]},
       {type: box, center: [170, -40], size: [60, 20, 30]}]
    - [{type: cylinder, center: [80, 35], radius: 5, height: 30},
       {type: cylinder, center: [110, -30], radius: 5, height: 30},
       {type: cylinder, center: [140, 8], radius: 5, height: 30},
       {type: cylinder, center: [170, -15], radius: 5, height: 30},
       {type: cylinder, center: [200, 30], radius: 5, height: 30},
       {type: cylinder, center: [230, -5], radius: 5, height: 30}]
  obstacles[0].heading_deg: [90, 180]
