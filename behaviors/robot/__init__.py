"""The robot layer: percepts and skills of the whole robot at 41.7 Hz.

perception.py (registered aggregators and sensor functions, with the named fields of every
percept) over percepts.py (the filters as plain classes), fall.py (``fall_guard``), soccer.py
and soccer_ball.py (the skills) over soccer_geometry.py (egocentric geometry), avoidance.py
(``avoid_robots``: walking around other robots), sequence.py
(scripted steps over the skills, on framework/sequence.py), and soccer_layer.yaml (the
fragment the soccer demos extend).
"""

from behaviors.robot import (  # noqa: F401  (registration)
    avoidance,
    fall,
    perception,
    sequence,
    soccer,
    soccer_ball,
)
