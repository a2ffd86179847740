# Get up: the robot walks forward, is pushed over from behind (face down), gets up and walks on;
# then it is pushed from the front (face up) and gets up again. `jupp run demos/get_up.yaml`
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: pushed over twice while walking; detects the fall, gets up, continues
agents:
  jupp:
    behaviors:
      walk_on: {type: walk_script, params: {script: [[0.0, 0.08, 0.0, 0.0]]}}
      get_up: {inhibits: [walk_on]}
      search_ball: {enabled: false}
      approach_ball: {enabled: false}
      circle_ball: {enabled: false}
      position_for_kick: {enabled: false}
      kick: {enabled: false}
      stay_in_field: {enabled: false}
world_agents:  # beside the robot, not in its tree: the referee acts on the world
  referee:
    kind: scenario
    rate_hz: 83.333333333333
    params:
      # [t s, fx N, fy N, fz N, duration s, robot]: robot is optional (default: the first)
      pushes: [[3.0, 40.0, 0.0, 0.0, 0.15, jupp], [14.0, -40.0, 0.0, 0.0, 0.15, jupp]]
      push_random_yaw: 0.4       # rad, seeded: each run falls a little differently
world:
  ball: null
  robots:
    - {name: jupp, pos: -1.5 0 m, yaw: 0 deg}
run:
  duration_s: 25
