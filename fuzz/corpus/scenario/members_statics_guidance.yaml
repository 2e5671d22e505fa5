name: members_statics
time_step: 0.1
max_time: 60
swarm:
  formation: members
  members: [[0, 0], [5, 0], [0, 5]]
  heading_deg: 10
  speed: 8
  destination: [300, 20]
  uav_radius: 0.4
  vehicle: quad_consumer
obstacles:
  - {position: [100, 0], velocity: [-3, 0.5], radius: 1}
  - {intercept_distance: 150, speed: 0, heading_deg: 90}
static_obstacles:
  - {type: box, center: [60, 30], size: [10, 20, 40], yaw_deg: 30}
  - {type: cylinder, center: [120, -30], radius: 5, height: 50}
  - {type: sphere, center: [200, 0], radius: 3}
sensing: {detection_range: 60, avoid_distance: 40}
safety: {d_obs: 10, d_v2v: 1}
guidance: {lookahead: 15, goal_tolerance: 4, speed_gain: 0.2, max_speed_ratio: 0.3, max_turn_rate_deg: 45}
