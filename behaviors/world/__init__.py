"""World-level agents: they act on the simulated world beside the robots, never inside a
robot's agent tree (declared under the composition's top-level ``world_agents:``).

scenario.py (``scenario``: seeded ball placement and pushes).
"""

from behaviors.world import scenario  # noqa: F401  (registration side effects)
