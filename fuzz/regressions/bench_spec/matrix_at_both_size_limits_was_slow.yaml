scenario: s.yaml
planners: [E2Coop]
sweep:
  a: &l [0, 1, 2,3, 4, 6,  ,7, 8, 9]
  b: *l
  c: *l
  d: *l
  e: [0]
  f: [0]
  g: [0]
  h: [0]
  obstaclesj: [0]
  1k: [0]
