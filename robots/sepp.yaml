# Sepp, Jupp's twin (paper, section VI: "Jupp, its twin Sepp, and its larger sibling Max ... Both
# 60cm robots used the same omnidirectional gait"). The same design as robots/jupp.yaml, which this
# file extends: body, servos, sensors, gait constants and agent hierarchy are Jupp's (its root agent
# keeps the name `jupp`: the hierarchy's name, not the robot's). Only the name and the body colour
# differ; a match paints each robot in its team's colour anyway (world.teams, sim/world_teams.py).
# Nothing in the code knows about Sepp.
extends: jupp.yaml

robot:
  name: sepp
  color: [0.30, 0.26, 0.20, 1.0]   # chosen: a warmer grey, to tell the twins apart outside a match

world:
  robots:
    - name: sepp
      pos: 0 0 m
      yaw: 0 deg
