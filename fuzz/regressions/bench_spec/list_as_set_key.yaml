scenario: s.yaml
planners: [E2Coop]
set:
  ? [swarm.count]
  : 3
