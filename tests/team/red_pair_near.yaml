# tests/team/red_pair.yaml with the ball near the goalkeeper's goal (0.4 m outside its 0.6 m
# goal area): the goalkeeper is then the nearer one by far, takes over as striker, and the
# former striker walks back to keep goal (tests/team/test_team_play.py).
extends: red_pair.yaml
world:
  ball: {pos: -2.0 0.5 m}
