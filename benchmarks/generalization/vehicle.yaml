# Family 9, both vehicle presets of the energy model (swarm.vehicle: quad_consumer, about 1.4 kg;
# quad_industrial, about 6-9 kg, the default) against a standing obstacle and one at 5 and 10 m/s,
# crossing from the right (90 deg) and head-on (180 deg). Energies scale with the vehicle's mass and
# rotor model; the planners' choices do not depend on it, the savings may.
name: gen_vehicle
scenario: scenarios/encounter.yaml
config: ../planners.yaml
planners: [E2Coop, FFPSO, PPSO]
runs: 5
seed: 1001                # the REPORT seeds 1001..1005 (README.md); tuning uses 1..1000
sweep:
  swarm.vehicle: [quad_consumer, quad_industrial]
  obstacles[0].speed: [0, 5, 10]
  obstacles[0].heading_deg: [90, 180]
