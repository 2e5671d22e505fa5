# Family 5, the safeguard distance D_obs = 8..26 m (the paper's settings are 16 and 26 m), the obstacle
# at 5 m/s crossing from the right (90 deg) and head-on (180 deg). Every planner is asked to keep it
# (the fair FFPSO and PPSO read safety.d_obs); obstacle_violations counts the steps inside it.
name: gen_d_obs
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  safety.d_obs: [8, 12, 16, 20, 26]
  obstacles[0].heading_deg: [90, 180]
