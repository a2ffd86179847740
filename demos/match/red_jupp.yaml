# A match robot of the red team (demos/match_2v2.yaml): Jupp with the soccer
# layer and the team layer above it, scoring in the yellow goal (the default of the soccer layer's
# `goal` percept). A match takes only its robot and agents; run alone, the file is a team of one
# (it plays striker by itself).
extends: [../../robots/jupp.yaml, ../../behaviors/robot/soccer_layer.yaml,
          ../../behaviors/team/team_layer.yaml]
world:
  teams:
    red:
      color: [0.8, 0.15, 0.15, 1.0]
      attacks: yellow
      robots: [{name: jupp, role: striker}]
