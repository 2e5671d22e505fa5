# The paper's "Obstacle in Front" in 3-D: the same circle formation, flying at 50 m, meets an
# obstacle 200 m ahead coming head-on. Its altitude sets the vertical offset of the encounter
# (--set obstacles[0].altitude=Z; at 50 m it is the paper's encounter, flown in the plane
# z = 50 m). The safeguard is 16 m horizontally and 8 m vertically (docs/scenario.md, "3-D").
name: obstacle_in_front_3d
time_step: 0.2
max_time: 120
swarm:
  count: 5
  formation: circle
  radius: 20
  center: [0, 0, 50]
  heading_deg: 0
  speed: 10
  destination: [400, 0, 50]
  uav_radius: 0.3
  vehicle: quad_industrial
altitude:
  floor: 5
  ceiling: 120
obstacles:
  - position: [200, 0, 50]
    speed: 5
    heading_deg: 180      # head-on
    radius: 0.5
sensing:
  detection_range: 50     # R_d
  avoid_distance: 30      # D_a
safety:
  d_obs: 16
  d_obs_vertical: 8
  d_v2v: 0.5
