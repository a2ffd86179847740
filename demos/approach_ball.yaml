# Approach the ball: search (turn), then walk to it and stop in front of it.
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: find the ball behind the robot and walk to it
agents:
  jupp:
    behaviors:
      circle_ball: {enabled: false}
      kick: {enabled: false}
      position_for_kick: {type: position_for_kick, params: {behind_m: 0.2, foot_offset_m: 0.0}}
world:
  ball:
    pos: -1.0 0.8 m
run:
  duration_s: 40
