# Dribble: walk the ball toward the yellow goal instead of kicking it.
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: dribble the ball from the centre toward the yellow goal
agents:
  jupp:
    behaviors:
      dribble: {enabled: true}
      kick: {enabled: false}
world:
  ball:
    pos: 0.4 0 m
run:
  duration_s: 60
