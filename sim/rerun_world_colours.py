"""Colours of the robots in the 3D view: one per body part, the core in the robot's team colour.

The MJCF gives every link the same dark grey, so in the viewer a walking robot was a dark blob
whose legs could not be told apart. Here each robot's bodies are coloured by body part, found
from the kinematic tree alone (no robot names or YAML):

- a *limb* is a chain (every body has at most one child) of at least two bodies hanging from a
  body with several children: Jupp's legs from the pelvis, its arms from the trunk; the head (one
  body) stays with the core;
- a limb is *left* or *right* by the side its first body is on in the robot's own frame at the
  model's reference pose (REP-103: +y is left), a *leg* if it starts below the robot's root
  body, else an arm;
- everything else (pelvis, trunk, head) is the *core*, drawn in the robot's core colour: the
  per-team hook (``core_rgb``, keyed by the robot's name prefix, ``jupp`` for ``jupp/pelvis``),
  so teams of identical robots are told apart by their trunks while the limbs keep their
  left/right code.

Left is warm, right is cool (chosen: port/starboard-like, and distinct from the orange ball,
the green carpet and the yellow and blue goals); arms are lighter than the legs of their side.
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

RGB = tuple[int, int, int]
CORE_RGB: RGB = (205, 208, 216)
PART_RGB: dict[str, RGB] = {
    "left leg": (205, 85, 55),
    "left arm": (240, 150, 115),
    "right leg": (45, 115, 200),
    "right arm": (115, 175, 240),
}


def _prefix(model: mujoco.MjModel, b: int) -> str:
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or ""
    return name.split("/", 1)[0] if "/" in name else name


def body_parts(model: mujoco.MjModel) -> dict[int, tuple[str, str]]:
    """Every body of a free-moving multi-body tree -> (robot prefix, part): ``core``,
    ``left leg``, ``right arm``, ...; single free bodies (the ball) are not robots."""
    d = mujoco.MjData(model)  # private: the reference pose, never the simulation's state
    mujoco.mj_kinematics(model, d)
    children: dict[int, list[int]] = {}
    for b in range(1, model.nbody):
        children.setdefault(int(model.body_parentid[b]), []).append(b)
    out: dict[int, tuple[str, str]] = {}
    roots = [b for b in children.get(0, []) if model.body_weldid[b] != 0 and children.get(b)]
    for root in roots:
        robot = _prefix(model, root)
        rot = d.xmat[root].reshape(3, 3)
        stack = [root]
        subtree = []
        while stack:
            b = stack.pop()
            subtree.append(b)
            stack.extend(children.get(b, []))
        for b in subtree:
            out[b] = (robot, "core")
        for b in subtree:
            kids = children.get(b, [])
            if len(kids) < 2:
                continue
            for k in kids:
                chain = [k]
                while len(children.get(chain[-1], [])) == 1:
                    chain.append(children[chain[-1]][0])
                if len(chain) < 2 or children.get(chain[-1]):
                    continue  # a single body (a head) or a branching subtree: core
                rel = rot.T @ (d.xpos[k] - d.xpos[root])
                if abs(rel[1]) < 1e-3:
                    continue
                side = "left" if rel[1] > 0 else "right"
                limb = "leg" if rel[2] < 0 else "arm"
                for c in chain:
                    out[c] = (robot, f"{side} {limb}")
    return out


def geom_colours(model: mujoco.MjModel, core_rgb: Mapping[str, RGB] | None = None
                 ) -> dict[int, list[int]]:
    """RGBA (0-255) of every geom on a robot body, by body part (see the module docstring)."""
    parts = body_parts(model)
    core_rgb = dict(core_rgb or {})
    out: dict[int, list[int]] = {}
    for g in range(model.ngeom):
        b = int(model.geom_bodyid[g])
        if b not in parts:
            continue
        robot, part = parts[b]
        rgb = core_rgb.get(robot, CORE_RGB) if part == "core" else PART_RGB[part]
        alpha = round(float(np.clip(model.geom_rgba[g][3], 0.0, 1.0)) * 255)
        out[g] = [*rgb, alpha]
    return out
