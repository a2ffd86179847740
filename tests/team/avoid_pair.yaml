# A striker walking to the ball with a standing robot in between (tests/team/test_avoidance.py):
# Jupp with the soccer layer at x = -1.2 m facing the ball at x = 1.0 m; Sepp (robots/sepp.yaml:
# no skills, it stands) on the line between them, at the centre spot, facing Jupp.
extends: [../../robots/jupp.yaml, ../../behaviors/robot/soccer_layer.yaml]
world:
  ball: {pos: 1.0 0 m}
  robots:
    - {name: jupp, pos: -1.2 0 m}
    - {name: sepp, file: ../../robots/sepp.yaml, pos: 0 0 m, yaw: 180 deg}
run: {duration_s: 60}
