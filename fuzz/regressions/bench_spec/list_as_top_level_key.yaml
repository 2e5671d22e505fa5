scenario: s.yaml
planners: [E2Coop]
[a]: 1
