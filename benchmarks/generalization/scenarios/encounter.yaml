# The generalization suite's encounter (benchmarks/generalization/README.md): five UAVs on a circle
# (tau = 20 m) flying at 10 m/s from [0, 0] to [500, 0] (course 0 deg, along +x), and one obstacle on
# a collision course with the swarm centre. intercept_distance places the obstacle 150 m from the
# centre so that, at its speed and heading, it reaches the centre's straight path exactly when the
# centre does, whatever the speed and heading a family sweeps: the encounter happens 100..300 m
# along the route, never at the start or the destination. heading_deg is the obstacle's direction
# of motion relative to the swarm's course: 180 = head-on, 90 = crossing from the swarm's right
# (starboard) to its left, 0 = the same direction (overtaken, or overtaking from behind).
name: gen_encounter
time_step: 0.2
max_time: 200           # room for the slowest cruise speed (5 m/s over 500 m) and detours
swarm:
  count: 5
  formation: circle
  radius: 20
  center: [0, 0]
  heading_deg: 0
  speed: 10
  destination: [500, 0]
  uav_radius: 0.3
  vehicle: quad_industrial
obstacles:
  - intercept_distance: 150
    speed: 5
    heading_deg: 180      # head-on; the families sweep it
    radius: 0.5
sensing:
  detection_range: 50     # R_d
  avoid_distance: 30      # D_a
safety:
  d_obs: 16
  d_v2v: 0.5
