"""Behaviors, sensors and aggregators, one sub-package per layer of the hierarchy (registered on
import via the ``jupp.plugins`` entry point).

* ``behaviors.body``: the body-part layer (trunk and limbs at 83.3 Hz): the omnidirectional gait
  engine and its limb followers, ``stand``, whole-body motions (kicks, getting up).
* ``behaviors.robot``: the robot layer (41.7 Hz): percepts (ball, pose, odometry, fall state),
  ``fall_guard`` and the soccer skills, plus ``soccer_layer.yaml``, the composition fragment that
  declares them.
* ``behaviors.team``: the team layer above the robot (one copy per robot; roles, team network).
* ``behaviors.world``: world-level agents beside the robots (``scenario``: ball placement and
  pushes for demos, tests and benchmarks).
"""

from behaviors import body, robot, team, world  # noqa: F401  (registration side effects)
