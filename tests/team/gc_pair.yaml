# Two standing robots in two teams and a game controller with short states and halves
# (tests/team/test_game_controller.py moves the ball by hand).
extends: ../../robots/jupp.yaml
world:
  ball: {pos: 0 0 m}
  robots:
    - {name: jupp, pos: -1.0 0 m}
    - {name: sepp, file: ../../robots/sepp.yaml, pos: 1.0 0 m, yaw: 180 deg}
  teams:
    red: {color: [0.8, 0.15, 0.15, 1.0], attacks: yellow, robots: [{name: jupp}]}
    blue: {color: [0.15, 0.3, 0.9, 1.0], attacks: blue, robots: [{name: sepp}]}
world_agents:
  game_controller:
    kind: game_controller
    rate_hz: 25
    params: {initial_s: 0.2, ready_s: 0.5, set_s: 0.3, half_s: 4.0}
