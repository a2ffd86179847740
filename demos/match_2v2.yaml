# 2 vs 2, as Jupp and Sepp played it at RoboCup 2005 (paper, VI: "The KidSize robots Jupp and
# Sepp reached the final in the 2 vs. 2 soccer games"): team red (Jupp, Sepp) attacks the yellow
# goal, team blue (two more of the twins) the blue one. Every robot runs the same code: the robot
# files of demos/match/ differ only in the goal they score in. Each has the team layer above its
# robot agent (behaviors/team/); the game controller, a world agent, runs the match (rules:
# docs/rules.md).
# `jupp run demos/match_2v2.yaml --rrd out/match.rrd`
extends: ../robots/jupp.yaml
description: a 2 vs 2 match of two halves with a game controller
world:
  ball: {pos: 0 0 m}
  robots:   # start positions: on the own half's side line, as robots walk onto the field
    - {name: jupp, file: match/red_jupp.yaml, pos: -1.0 -1.9 m, yaw: 90 deg}
    - {name: sepp, file: match/red_sepp.yaml, pos: -2.0 -1.9 m, yaw: 90 deg}
    - {name: jupp_b, file: match/blue_jupp.yaml, pos: 1.0 1.9 m, yaw: -90 deg}
    - {name: sepp_b, file: match/blue_sepp.yaml, pos: 2.0 1.9 m, yaw: -90 deg}
  teams:
    red:
      color: [0.8, 0.15, 0.15, 1.0]
      attacks: yellow
      robots: [{name: jupp, role: striker}, {name: sepp, role: goalkeeper}]
      network: {rate: 5 Hz, latency: 100 ms, loss: 10 %}
    blue:
      color: [0.15, 0.3, 0.9, 1.0]
      attacks: blue
      robots: [{name: jupp_b, role: striker}, {name: sepp_b, role: goalkeeper}]
      network: {rate: 5 Hz, latency: 100 ms, loss: 10 %}
world_agents:
  game_controller:
    kind: game_controller
    rate_hz: 25
    params: {half_s: 180, ready_s: 30}
run:
  duration_s: 370   # two halves of 3 minutes and the first ready and set
