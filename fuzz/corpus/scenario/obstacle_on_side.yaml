# The paper's "Obstacle on Side": the obstacle starts 200 m from the swarm centre, on the left-front,
# and moves perpendicular to the swarm's velocity toward its path. intercept_distance places it so
# that it crosses the path just when the swarm centre gets there, whatever its speed (at 10 m/s it
# starts 45 deg to the left; a standing obstacle waits on the path 200 m ahead).
name: obstacle_on_side
time_step: 0.2
max_time: 120
swarm:
  count: 5
  formation: circle
  radius: 20
  center: [0, 0]
  heading_deg: 0
  speed: 10
  destination: [400, 0]
  uav_radius: 0.3
  vehicle: quad_industrial
obstacles:
  - intercept_distance: 200
    speed: 5
    heading_deg: -90      # perpendicular to v_s, toward the swarm's path
    radius: 0.5
sensing:
  detection_range: 50
  avoid_distance: 30
safety:
  d_obs: 16
  d_v2v: 0.5
