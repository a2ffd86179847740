# The baseline of `jupp bench match`: Jupp with the soccer layer and no team layer, scoring in
# the blue goal: it runs the striker skills alone (it chases the ball whatever its teammate or the
# game controller does).
extends: [../../robots/jupp.yaml, ../../behaviors/robot/soccer_layer.yaml]
agents:
  jupp:
    sensors:
      goal: {params: {attacks: blue}}
