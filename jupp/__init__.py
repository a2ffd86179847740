"""jupp: hierarchical reactive control of humanoid robots (application package: CLI and wiring).

The robot-agnostic core lives in ``framework``; robot agents in ``agents``; behaviors in
``behaviors``; the MuJoCo world in ``sim``; benchmarks in ``benchmarks``.
"""

__version__ = "0.1.0"
