# demos/sequence.yaml, pushed over from behind during its first step: get_up inhibits the
# sequence, which resumes the walk with the active time it had (tests/soccer/test_sequence.py)
extends: ../../demos/sequence.yaml
world_agents:
  referee:
    rate_hz: 83.333333333333
    params:
      pushes: [[2.5, 40.0, 0.0, 0.0, 0.15, jupp]]  # t s, force N (x y z), duration s, robot
