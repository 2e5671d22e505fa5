# The paper's ODA Demonstration with one obstacle (Fig. 11): 5 UAVs at v_s = 5 m/s, an obstacle at
# v_obs = 10 m/s, D_v2v = 10 m, D_obs = 5 m (lambda1 = lambda2 = 0.5 is E2Coop's default).
name: demo_single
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
sensing:
  detection_range: 50
  avoid_distance: 30
safety:
  d_obs: 5
  d_v2v: 10
