# Striker (quick-start demo): the ball lies at a random position (seeded); the robot finds it,
# walks to it, positions itself and kicks (dribbles when far from the goal).
# `jupp run demos/striker.yaml --rrd out/striker.rrd`
extends: [../robots/jupp.yaml, ../behaviors/soccer_layer.yaml]
description: find the ball anywhere on the field and score into the yellow goal
agents:
  jupp:
    behaviors:
      dribble: {enabled: true, params: {min_goal_m: 1.8}}
      kick: {params: {max_goal_m: 2.2}}
    children:
      referee:
        kind: scenario
        rate_hz: 25
        params: {ball_box: [[-2.0, -1.5], [2.4, 1.5]]}
run:
  duration_s: 120
