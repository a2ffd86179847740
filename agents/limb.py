"""What the limb agent kinds (leg, arm, trunk) share: the joint-target actuator and child matching.

A body-part agent hands each of its joint agents a target through one per-child actuator,
``JOINT_TARGET`` (rad, one row per joint child). The joint agents read their row as
``config[JOINT_TARGET]`` (agents/joint.py); only children that read it have a row
(``Agent.slots``), so the trunk's actuator has one row, its trunk joint's. Children are matched
to a kind's joint roles by name suffix, so a robot file may name them ``left_knee`` or
``l_knee`` and order them freely.
"""

from __future__ import annotations

import numpy as np

from framework import Agent

#: name of the per-child actuator a body part writes and its joint agents read
JOINT_TARGET = "joint_target"


def match_children(agent: Agent, roles: tuple[str, ...]) -> np.ndarray:
    """Row of ``JOINT_TARGET`` for each role (by child name suffix); a clear error names what
    is missing."""
    slots = agent.slots(JOINT_TARGET)
    names = list(slots)
    rows = []
    for role in roles:
        hits = [i for i, n in enumerate(names) if n == role or n.endswith("_" + role)]
        if len(hits) != 1:
            found = "none" if not hits else ", ".join(names[i] for i in hits)
            raise ValueError(
                f"agent {agent.path!r} ({agent.kind_name}) needs exactly one child joint named "
                f"'*_{role}'; found {found} among children {names}"
            )
        rows.append(slots[names[hits[0]]])
    return np.array(rows, dtype=np.int64)
