# Walk around the ball while keeping it in view (straight ahead), counter-clockwise.
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: circle the ball at 0.3 m, looking at it
agents:
  jupp:
    behaviors:
      circle_ball: {params: {direction: 1.0, radius_m: 0.3, near_m: 0.6}}
      kick: {enabled: false}
      position_for_kick: {enabled: false}
      stay_in_field: {enabled: false}
world:
  ball:
    pos: 0.6 0 m
run:
  duration_s: 40
