# The team layer, merged over a robot with the soccer layer (robots/jupp.yaml or robots/sepp.yaml
# and behaviors/robot/soccer_layer.yaml): the agent `team` above the robot agent `jupp`
# (`adopts`, framework/adoption.py), its abstract sensors (own percepts from the robot layer below
# and the teammates' messages: behaviors/team/layer.py), the role assignment (roles.py) and, in
# the robot layer, the skill of the roles that do not chase the ball (positioning.py).
# The robot must be in a team of world.teams (its backend then has the team network).
agents:
  team:
    kind: team
    period_s: 0.096               # chosen: every fourth robot tick (10.4 Hz), faster than the network
    adopts: [jupp]
    sensors:
      ball: {aggregate: last, source: jupp.ball}
      pose: {aggregate: last, source: jupp.pose}
      fallen: {aggregate: last, source: jupp.fallen}
      team_ball: {function: team_ball, inputs: [ball, pose, mates]}
      time_to_ball_s: {function: time_to_ball, inputs: [pose, team_ball, fallen]}
    behaviors:
      assign_roles: {type: assign_roles}
  jupp:
    behaviors:
      get_up:
        inhibits: [kick, stay_in_field, avoid_robots, search_ball, approach_ball, circle_ball,
                   position_for_kick, dribble, play_position]
      # a goalkeeper or defender leaves the ball to the striker: it inhibits every striker skill
      play_position:
        type: play_position
        inhibits: [kick, stay_in_field, search_ball, approach_ball, circle_ball,
                   position_for_kick, dribble]
