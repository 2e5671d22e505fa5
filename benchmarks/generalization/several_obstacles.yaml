# Family 7, several obstacles: 1 (the reference) to 5 obstacles at 5 m/s, each on a collision course
# with the swarm centre (intercept_distance = closing speed x meeting time), arriving in turn:
#   1: head-on (180 deg), meeting at t = 10 s (100 m along the route)
#   2: + crossing from the right (90 deg), t = 18 s
#   3: + crossing from the left (-90 deg), also t = 18 s: a pincer with 2
#   4: + oblique from the front-right (135 deg), t = 26 s
#   5: + oblique from the front-left (-135 deg), also t = 26 s: a second pincer
# Each value is the whole `obstacles` list (the sweep cannot add list entries one key at a time);
# tables.py shows it as "N obstacles".
name: gen_several_obstacles
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  obstacles:
    - [{intercept_distance: 150, speed: 5, heading_deg: 180}]
    - [{intercept_distance: 150, speed: 5, heading_deg: 180},
       {intercept_distance: 201.2, speed: 5, heading_deg: 90}]
    - [{intercept_distance: 150, speed: 5, heading_deg: 180},
       {intercept_distance: 201.2, speed: 5, heading_deg: 90},
       {intercept_distance: 201.2, speed: 5, heading_deg: -90}]
    - [{intercept_distance: 150, speed: 5, heading_deg: 180},
       {intercept_distance: 201.2, speed: 5, heading_deg: 90},
       {intercept_distance: 201.2, speed: 5, heading_deg: -90},
       {intercept_distance: 363.7, speed: 5, heading_deg: 135}]
    - [{intercept_distance: 150, speed: 5, heading_deg: 180},
       {intercept_distance: 201.2, speed: 5, heading_deg: 90},
       {intercept_distance: 201.2, speed: 5, heading_deg: -90},
       {intercept_distance: 363.7, speed: 5, heading_deg: 135},
       {intercept_distance: 363.7, speed: 5, heading_deg: -135}]
