# Penalty: the ball on the penalty mark, the robot half a metre behind it facing the yellow goal;
# it positions itself behind the ball and kicks. `jupp run demos/penalty.yaml`
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: penalty kick into the yellow goal
agents:
  jupp:
    sensors:
      pose: {params: {initial_x_m: 0.6}}
world:
  ball:
    pos: 1.2 0 m            # penalty mark 1.8 m in front of the goal line (x = 3 m)
  robots:
    - {name: jupp, pos: 0.6 0 m, yaw: 0 deg}
run:
  duration_s: 60
