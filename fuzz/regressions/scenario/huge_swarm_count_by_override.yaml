swarm: {uav_radius: 1e-300}
#set
swarm.count=2000000000
swarm.radius=1
