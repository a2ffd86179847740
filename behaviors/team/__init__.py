"""The team layer: the level above the robot agents (2 vs 2 play).

layer.py (agent kind ``team``
and its sensor functions ``team_ball`` and ``time_to_ball``), roles.py (``assign_roles``: roles
by time to reach the ball), positioning.py (``play_position``: the robot-layer skill of the
roles that do not chase the ball), and team_layer.yaml (the fragment a match robot extends).
The network itself is simulated in sim/team_network.py.
"""

from behaviors.team import layer, positioning, roles  # noqa: F401  (registration)
