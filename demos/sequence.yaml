# Sequence: "walk 5 s forward, turn 90 deg, approach the ball, kick" in the reactive layer.
# The `sequence` behavior (behaviors/robot/sequence.py on framework/sequence.py) runs its steps
# in order: a step walks itself (`walk`: forward m/s, left m/s, ccw rad/s) or releases soccer
# skills (`release`), and ends after `for_s` of active time or when `until` holds (sensor
# predicates, `completed: <behavior>`); `timeout_s` bounds an `until` step. The skills a step
# releases act only in that step; get_up and stay_in_field act whenever they must, and a fall
# interrupts the sequence (get_up inhibits it), which resumes its step afterwards.
# The active step is the actuator `sequence_step` in the recording and "step k/n" in the log.
# `jupp run demos/sequence.yaml --rrd out/sequence.rrd`
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: walk 5 s forward, turn 90 deg left (by the compass), approach the ball, kick it
agents:
  jupp:
    actuators:
      sequence_step: {dtype: int, doc: "active step: 0 before the start, 1..n, n + 1 after the end"}
    behaviors:
      get_up:  # the soccer layer's list, plus the sequence: a fall interrupts it
        inhibits: [kick, stay_in_field, search_ball, approach_ball, circle_ball,
                   position_for_kick, dribble, sequence]
      sequence:
        type: sequence
        params:
          on_interrupt: resume  # after getting up: the step goes on with the time it had
          after: stop           # then stand still
          steps:
            - {name: walk_forward, walk: [0.14, 0.0, 0.0], for_s: 5}
            # 90 deg = 1.5708 rad of heading change (compass and goals, not odometry or time)
            - name: turn_left
              walk: [0.0, 0.0, 0.4]
              until: {sensor: heading_rad, change: true, wrap: true, above: 1.5708}
              timeout_s: 15
            - name: approach_ball
              release: [search_ball, approach_ball]
              until: [{sensor: ball_seen, equals: true}, {sensor: ball_distance_m, below: 0.6}]
              timeout_s: 60
            - name: kick
              release: [search_ball, approach_ball, circle_ball, position_for_kick, kick]
              # a kick that played its motion (6.3 s; one aborted because the ball left the
              # foot ends after 2.6 s: the skills try again) and left the ball away
              until: [{completed: kick, min_s: 4.0}, {sensor: ball_distance_m, above: 0.3}]
              timeout_s: 150  # positioning behind the ball took 24-106 s over 20 seeds
world_agents:  # the ball somewhere to the robot's left once it has walked and turned (seeded)
  referee:
    kind: scenario
    rate_hz: 25
    params: {ball_box: [[0.5, 0.9], [1.3, 1.3]]}
run:
  duration_s: 240
