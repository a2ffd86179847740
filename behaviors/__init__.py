"""Behaviors, sensors and aggregators (registered on import via the ``jupp.plugins`` entry point).

Gait: gait_equations.py (eqs (3)-(28), pure numpy), gait_engine.py (clock, ramp, fade),
gait.py (the trunk-layer ``gait`` and the limb followers ``leg_gait``/``arm_gait``), stand.py.
"""

from behaviors import gait, stand  # noqa: F401  (registration side effects)
