# Striker (quick-start demo): the ball lies at a random position (seeded); the robot finds it,
# walks to it, positions itself behind it and kicks it toward the yellow goal, again and again
# until it scores. (Dribbling is slower than kicking with this gait: demos/dribble.yaml.)
# `jupp run demos/striker.yaml --rrd out/striker.rrd`
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: find the ball anywhere on the field and score into the yellow goal
world_agents:  # beside the robot, not in its tree: the referee acts on the world
  referee:
    kind: scenario
    rate_hz: 25
    params: {ball_box: [[-2.0, -1.5], [2.4, 1.5]]}
run:
  duration_s: 120
