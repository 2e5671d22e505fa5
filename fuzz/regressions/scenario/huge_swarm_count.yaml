swarm: {count: 2147483647, radius: 1, uav_radius: 1e-300}
