scenario: s.yaml
planners: [E2Coop]
sweep:
  a: &l [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  b: *l
  c: *l
  d: *l
  e: *l
  f: *l
  g: *l
  h: *l
