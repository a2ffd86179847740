# `jupp bench match`: the team layer (team red: Jupp and Sepp of demos/match/, attacking the yellow
# goal) against a baseline team of the same robots without a team layer (team blue:
# baseline_jupp.yaml, baseline_sepp.yaml, attacking the blue goal). Two halves of 3 minutes.
extends: ../../demos/match_2v2.yaml
world:
  robots:
    - {name: jupp, file: ../../demos/match/red_jupp.yaml, pos: -1.0 -1.9 m, yaw: 90 deg}
    - {name: sepp, file: ../../demos/match/red_sepp.yaml, pos: -2.0 -1.9 m, yaw: 90 deg}
    - {name: jupp_b, file: baseline_jupp.yaml, pos: 1.0 1.9 m, yaw: -90 deg}
    - {name: sepp_b, file: baseline_sepp.yaml, pos: 2.0 1.9 m, yaw: -90 deg}
