"""Agent kinds for humanoids (registered on import; the ``jupp.plugins`` entry point loads this).

Body parts: ``robot`` (robot.py), ``trunk`` (trunk.py), ``leg`` (leg.py, leg interface eqs
(1)-(2) in leg_interface.py), ``arm`` (arm.py). Joint and sensor agents live beside them.
"""

from agents import arm, joint, leg, robot, sensors, trunk  # noqa: F401  (registration side effects)
