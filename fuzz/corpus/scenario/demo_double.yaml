# The paper's ODA Demonstration with two obstacles (Fig. 11): as demo_single, plus a second obstacle
# crossing the swarm's path from the right.
name: demo_double
time_step: 0.2
max_time: 120
swarm:
  count: 5
  formation: circle
  radius: 20
  center: [0, 0]
  heading_deg: 0
  speed: 5
  destination: [250, 0]
  uav_radius: 0.3
  vehicle: quad_consumer
obstacles:
  - position: [150, 5]
    speed: 10
    heading_deg: 180
    radius: 0.5
  - position: [100, -200]
    speed: 10
    heading_deg: 90
    radius: 0.5
sensing:
  detection_range: 50
  avoid_distance: 30
safety:
  d_obs: 5
  d_v2v: 10
