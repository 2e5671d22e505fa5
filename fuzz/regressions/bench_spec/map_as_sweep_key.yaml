scenario: s.yaml
planners: [E2Coop]
sweep:
  ? {a: 1}
  : [1, 2]
