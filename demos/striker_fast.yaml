# Striker with the tuned gait (robots/jupp_fast.yaml, `jupp tune gait`): the same demo as
# demos/striker.yaml, and the walking skills that cover distance (search, approach, staying in the
# field) command the faster envelope. Near the ball (circling, positioning, kicking) the skills
# keep the default speeds: there precision matters more than speed. `jupp bench gaits` compares
# the two on the same seeds. `jupp run demos/striker_fast.yaml`
extends: [../robots/jupp_fast.yaml, ../behaviors/robot/soccer_layer.yaml]
description: the striker demo with the gait tuned for speed
world_agents:  # beside the robot, not in its tree: the referee acts on the world
  referee:
    kind: scenario
    rate_hz: 25
    params: {ball_box: [[-2.0, -1.5], [2.4, 1.5]]}
agents:
  jupp:
    behaviors:
      # chosen: the default skill speeds (behaviors/robot/soccer.py WalkParams) scaled by the
      # tuned gait's limits over the default's, as commanded walking velocities psi l sin(a_max)
      # (forward x1.9, sideways x1.55); turning x1.5, below both gaits' turning limits
      search_ball:
        params: {forward_mps: 0.27, backward_mps: 0.09, sideways_mps: 0.062, turn_rps: 0.6}
      approach_ball:
        params: {forward_mps: 0.27, backward_mps: 0.09, sideways_mps: 0.062, turn_rps: 0.6}
      stay_in_field:
        params: {forward_mps: 0.27, backward_mps: 0.09, sideways_mps: 0.062, turn_rps: 0.6}
run:
  duration_s: 120
