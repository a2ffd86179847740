# Scenario (tests and `jupp bench soccer`): the robot starts lying and must get up, then stand;
# the soccer layer with every ball skill disabled. Seeded joint perturbations: soccer_trials.py.
extends: [../../robots/jupp.yaml, ../../behaviors/robot/soccer_layer.yaml]
agents:
  jupp:
    behaviors:
      search_ball: {enabled: false}
      approach_ball: {enabled: false}
      circle_ball: {enabled: false}
      position_for_kick: {enabled: false}
      kick: {enabled: false}
      stay_in_field: {enabled: false}
world:
  ball: null
  robots:
    - {name: jupp, pos: 0 0 m, yaw: 0 deg, posture: face_up}
run:
  duration_s: 9
