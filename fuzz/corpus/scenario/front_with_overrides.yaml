# The paper's "Obstacle in Front" (Simulation Setup): a circle formation (tau = 20 m) flying at
# v_s = 10 m/s meets an obstacle 200 m ahead coming head-on. Sweep the obstacle's speed with
# --set obstacles[0].speed=V (0..10 m/s in the paper).
name: obstacle_in_front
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
  - position: [200, 0]
    speed: 5
    heading_deg: 180      # head-on
    radius: 0.5
sensing:
  detection_range: 50     # R_d
  avoid_distance: 30      # D_a
safety:
  d_obs: 16               # the paper's PPSO-matched setting (26 for the FFPSO comparison)
  d_v2v: 0.5
#set
swarm.count=8
obstacles[0].speed=3
safety.d_obs=[1, 2]
guidance.lookahead=.inf
