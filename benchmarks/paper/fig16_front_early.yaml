# Paper Fig. 16 (obstacle in front) with the avoidance start of the authors' prototype instead of the
# paper's D_a = 30 m (E2COOP-SPEC section 8): the swarm starts avoiding at 60 m plus 1 s times the
# obstacle's speed (sensing.avoid_lead_time), R_d raised to 80 m so that the obstacle is seen by
# then. The paper explains its falling energy with v_obs by avoidance that "starts early and
# finishes quickly" at high obstacle speeds; fig16_front.yaml is the paper's stated setting.
name: fig16_front_early
scenario: ../scenarios/obstacle_in_front.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO-paper, PPSO-paper]
runs: 10
seed: 1
set:
  sensing.detection_range: 80
  sensing.avoid_distance: 60
  sensing.avoid_lead_time: 1
sweep:
  obstacles[0].speed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
