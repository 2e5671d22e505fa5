#set
swarm.count=3
sensing.avoid_distance=20
name=x
