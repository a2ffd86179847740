"""World-level agents: they act on the simulated world beside the robots, never inside a
robot's agent tree (declared under the composition's top-level ``world_agents:``).

scenario.py (``scenario``: seeded ball placement and pushes), game_controller.py
(``game_controller``: game states, goals, ball out, halves of a match).
"""

from behaviors.world import game_controller, scenario  # noqa: F401  (registration)
