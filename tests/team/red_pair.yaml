# Two robots of one team on a lossy, slow network: the ball lies in their own half, nearer the
# goalkeeper, so the roles must change hands (tests/team/test_team_play.py).
extends: ../../robots/jupp.yaml
world:
  ball: {pos: -1.4 0.6 m}
  robots:
    - {name: jupp, file: ../../demos/match/red_jupp.yaml, pos: 1.0 0 m, yaw: 180 deg}
    - {name: sepp, file: ../../demos/match/red_sepp.yaml, pos: -2.5 0 m}
  teams:
    red:
      color: [0.8, 0.15, 0.15, 1.0]
      attacks: yellow
      robots: [{name: jupp, role: striker}, {name: sepp, role: goalkeeper}]
      network: {rate: 5 Hz, latency: 300 ms, loss: 50 %}
run: {duration_s: 40}
