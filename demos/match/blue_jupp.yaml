# A match robot of the blue team: red_jupp.yaml scoring in the blue goal instead (the same code;
# only the goal percept's side differs, as world.teams says for the team).
extends: red_jupp.yaml
agents:
  jupp:
    sensors:
      goal: {params: {attacks: blue}}
world:
  teams:
    red: !delete
    blue:
      color: [0.15, 0.3, 0.9, 1.0]
      attacks: blue
      robots: [{name: jupp, role: striker}]
