"""Behaviors, sensors and aggregators (registered on import via the ``jupp.plugins`` entry point).

Gait: gait_equations.py (eqs (3)-(28), pure numpy), gait_engine.py (clock, ramp, fade),
gait.py (the trunk-layer ``gait`` and the limb followers ``leg_gait``/``arm_gait``), limbs.py
(which trunk child is the left leg: the ``legs``/``arms`` params and their check), stand.py,
fall.py (``fall_guard``: log a fall, stop the gait).
Soccer: perception.py (robot-layer percepts), soccer.py and soccer_ball.py (skills),
motions/ (kicks, get-ups), scenario.py (pushes and ball placement for demos and tests).
"""

from behaviors import (  # noqa: F401  (registration side effects)
    fall,
    gait,
    perception,
    scenario,
    soccer,
    soccer_ball,
    stand,
)
from behaviors.motions import whole_body  # noqa: F401  (kicks, get-ups)
