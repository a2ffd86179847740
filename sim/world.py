"""The soccer world in MjSpec: carpet, field lines, two coloured goals, the ball.

Frame: x along the field toward the yellow goal, y to the left, z up, origin at the centre
spot. The carpet is one plane with soft, damped contact (``solref`` time constant and damping
ratio from the world section) and high friction, so feet sink a few millimetres like on carpet;
lines are visual only (they do not collide and cost nothing in the contact search). Goals are
posts, crossbar and a back wall, in the goal colour; the ball is a free sphere with rolling
friction (MuJoCo's condim 6: sliding, torsional and rolling), so a kicked ball slows down on
the carpet as a real one does instead of rolling forever.
"""

from __future__ import annotations

import mujoco
import numpy as np

from sim.world_schema import WorldSection

LINE_RGBA = [0.95, 0.95, 0.95, 1.0]


def _visual(body: mujoco.MjsBody, name: str, size: list[float], pos: list[float]) -> None:
    g = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=size, pos=pos, rgba=LINE_RGBA)
    g.contype = 0
    g.conaffinity = 0
    g.group = 1


def add_world(spec: mujoco.MjSpec, world: WorldSection) -> dict[str, np.ndarray]:
    """Add carpet, lines, goals and ball to ``spec``; return the goal centres (ground, mouth)."""
    f = world.field
    wb = spec.worldbody
    half_l = f.length / 2 + f.border
    half_w = f.width / 2 + f.border
    carpet = wb.add_geom(
        name="carpet", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[half_l, half_w, 0.05],
        rgba=f.carpet.color,
    )
    carpet.friction = [f.carpet.friction, 0.005, 0.0001]
    carpet.solref = [f.carpet.contact_time_constant, f.carpet.contact_damping_ratio]
    carpet.solimp = [0.9, 0.97, 0.002, 0.5, 2.0]
    wb.add_light(name="sun", pos=[0, 0, 4], dir=[0, 0, -1])

    lw = f.line_width / 2
    h = 0.0005  # a hair above the carpet so the renderer shows them
    L, W = f.length / 2, f.width / 2
    # The lines live in a static body of their own: MuJoCo prunes a body whose geoms all have
    # contype = conaffinity = 0 from the collision search, while in the world body (which holds
    # the carpet) each line geom would be checked against every robot geom at every step.
    lines = wb.add_body(name="field_lines")
    _visual(lines, "line_side_left", [L, lw, h], [0, W, h])
    _visual(lines, "line_side_right", [L, lw, h], [0, -W, h])
    _visual(lines, "line_goal_yellow", [lw, W, h], [L, 0, h])
    _visual(lines, "line_goal_blue", [lw, W, h], [-L, 0, h])
    _visual(lines, "line_center", [lw, W, h], [0, 0, h])
    r = f.center_circle_diameter / 2
    for k in range(24):  # the centre circle as short chords
        a = 2 * np.pi * (k + 0.5) / 24
        seg = lines.add_geom(
            name=f"line_circle_{k}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[lw, np.pi * r / 24, h], pos=[r * np.cos(a), r * np.sin(a), h],
            euler=[0, 0, a], rgba=LINE_RGBA,
        )
        seg.contype = 0
        seg.conaffinity = 0
        seg.group = 1

    g = world.goals
    centres: dict[str, np.ndarray] = {}
    pr = g.post_diameter / 2
    for colour, sign in (("yellow", 1.0), ("blue", -1.0)):
        rgba = g.colors[colour]
        x0 = sign * (f.length / 2 + pr)
        body = wb.add_body(name=f"goal_{colour}", pos=[x0, 0, 0])
        for side, y in (("left", g.width / 2 + pr), ("right", -(g.width / 2 + pr))):
            body.add_geom(
                name=f"goal_{colour}_post_{side}", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[pr, g.height / 2, 0], pos=[0, y, g.height / 2], rgba=rgba,
            )
        body.add_geom(
            name=f"goal_{colour}_crossbar", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[pr, g.width / 2 + 2 * pr, 0], pos=[0, 0, g.height + pr],
            euler=[np.pi / 2, 0, 0], rgba=rgba,
        )
        body.add_geom(
            name=f"goal_{colour}_back", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.01, g.width / 2, g.wall_height / 2],
            pos=[sign * g.depth, 0, g.wall_height / 2], rgba=rgba,
        )
        for side, y in (("left", g.width / 2), ("right", -g.width / 2)):
            body.add_geom(
                name=f"goal_{colour}_side_{side}", type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[g.depth / 2, 0.01, g.wall_height / 2],
                pos=[sign * g.depth / 2, y, g.wall_height / 2], rgba=rgba,
            )
        centres[colour] = np.array([sign * f.length / 2, 0.0, 0.0])

    b = world.ball
    if b is not None:
        ball = wb.add_body(name="ball", pos=[b.pos[0], b.pos[1], b.radius])
        ball.add_freejoint(name="ball")
        geom = ball.add_geom(
            name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[b.radius, 0, 0], mass=b.mass,
            rgba=b.color,
        )
        # hollow ball: a thin shell has inertia 2/3 m r^2, not the solid sphere's 2/5
        geom.typeinertia = mujoco.mjtGeomInertia.mjINERTIA_SHELL
        geom.condim = 6
        geom.friction = [b.sliding_friction, 0.005, b.rolling_friction]
        geom.priority = 1  # the ball's friction wins against the carpet's
    return centres
