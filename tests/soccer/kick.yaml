# Test fixture: the robot stands with the ball before its left foot and kicks it.
extends: [../../robots/jupp.yaml, ../../behaviors/robot/soccer_layer.yaml]
agents:
  jupp:
    behaviors:
      search_ball: {enabled: false}
      approach_ball: {enabled: false}
      circle_ball: {enabled: false}
      position_for_kick: {enabled: false}
      stay_in_field: {enabled: false}
      kick: {params: {align_tol_rad: 180 deg}}   # any heading: the goal may lie anywhere
world:
  ball:
    pos: 0.15 0.07 m
run:
  duration_s: 8
