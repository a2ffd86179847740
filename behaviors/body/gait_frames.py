"""``jupp plot walk``: the Fig. 6-8 equivalents, the walking robot as image sequences.

The paper shows its gait as photo sequences of Jupp walking forward (Fig. 6), to the side
(Fig. 7) and turning (Fig. 8). Here the same three walks run in the MuJoCo simulation through
the whole framework (robot file -> runtime -> gait -> legs -> joints -> servos), commanded with
the paper's amplitudes a_Robot as ``jupp bench walk`` commands them
(:class:`benchmarks.walk_sim.WalkRig`), and are rendered offscreen with ``mujoco.Renderer``.

Two passes, so the camera can frame the whole walk: the run stores the joint state ``qpos`` at
every frame time (a copy of a few dozen floats), then every frame is rendered from its stored
state with one fixed camera looking at the middle of the robot's path, from where the motion
shows best (the side for forward walking, the front for sideways walking, above the front for
turning). A fixed camera, not a tracking one: the ground's lines move under a tracking camera,
and the robot's own displacement is what the figures show.

Outputs per case: ``figN_<case>_frames.png``, eight frames over two gait cycles in a 4 x 2 grid
labelled with their simulated time, and ``figN_<case>.gif``, the same walk animated (Pillow).
Everything is deterministic: the run is seeded and MuJoCo's rendering of a state is fixed.

Rendering needs an OpenGL context without a display: ``MUJOCO_GL=egl`` (or ``osmesa``) must be
set before mujoco is imported; :func:`choose_gl` sets it when unset (``jupp plot`` calls it first).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: (file stem, title, a_Robot in the paper's signs, camera azimuth deg, elevation deg)
WALKS: tuple[tuple[str, str, tuple[float, float, float], float, float], ...] = (
    ("fig6_forward", "Fig. 6: walking forward", (0.0, 0.25, 0.0), -90.0, -18.0),
    ("fig7_sideways", "Fig. 7: walking to the side", (0.0625, 0.0, 0.0), 180.0, -18.0),
    ("fig8_turning", "Fig. 8: turning on the spot", (0.0, 0.0, 0.25), 150.0, -40.0),
)


@dataclass(frozen=True)
class FrameSpec:
    """When and how big (chosen: the gait has started after 2 s, ramp and fade-in included;
    eight stills over two cycles show four steps; 12.5 fps is smooth enough for a walk)."""

    warmup_s: float = 2.0
    stills: int = 8
    still_px: tuple[int, int] = (360, 300)
    gif_s: float = 4.0
    gif_fps: float = 12.5
    gif_px: tuple[int, int] = (320, 240)


def choose_gl() -> str:
    """Set ``MUJOCO_GL`` for offscreen rendering if unset: EGL (a GPU or Mesa's EGL), which
    works on this project's machines; OSMesa is the user's choice via the variable."""
    return os.environ.setdefault("MUJOCO_GL", "egl")


def _walk_states(robot_file: Path, a: tuple[float, float, float], times: np.ndarray,
                 seed: int) -> tuple[object, np.ndarray, np.ndarray]:
    """Run the walk; (model, qpos at each time ``[n, nq]``, pelvis position ``[n, 3]``)."""
    from benchmarks.walk_sim import BODY_PART_DT, WalkRig
    from framework.runtime import Runtime
    from sim.backend import MujocoBackend, MujocoWorld
    from sim.loader import build_from_composition

    rig = WalkRig(robot_file)
    world = MujocoWorld(build_from_composition(rig.composition), seed=seed)
    backend = MujocoBackend(world, 0, truth_contacts=False)
    rt = Runtime(rig.composition, backend, seed=seed, on_error="raise")
    robot = next(ag for ag in rt.agents.values() if ag.kind_name == "robot")
    robot.actuators["walk"][:] = rig.velocity(a)
    robot.actuators["gait_enable"] = True
    truth = backend.frame.truth
    qpos = np.empty((len(times), world.model.nq))
    base = np.empty((len(times), 3))
    k = 0
    steps = [round(float(x) / BODY_PART_DT) for x in times]
    for step in range(steps[-1] + 1):
        while k < len(steps) and steps[k] == step:
            qpos[k] = world.data.qpos
            base[k] = truth["base_pos"]
            k += 1
        rt.run(BODY_PART_DT)
    rt.close()
    return world.model, qpos, base


def _render(model, qpos: np.ndarray, base: np.ndarray, size: tuple[int, int], azimuth: float,
            elevation: float) -> list[np.ndarray]:
    import mujoco

    from sim.rerun_world_colours import geom_colours

    data = mujoco.MjData(model)
    # the viewer's body-part colours (left warm, right cool) and a brighter headlight than
    # MuJoCo's default, on this model only (the walk is over; nothing simulates it any more)
    for g, rgba in geom_colours(model).items():
        model.geom_rgba[g] = np.asarray(rgba, dtype=float) / 255.0
    model.vis.headlight.ambient[:] = 0.45
    model.vis.headlight.diffuse[:] = 0.65
    w, h = size
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, w)
    model.vis.global_.offheight = max(model.vis.global_.offheight, h)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    lo, hi = base.min(axis=0), base.max(axis=0)
    cam.lookat[:] = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.28]
    # far enough for the 0.6 m robot (45 deg vertical field of view: 0.83 m visible per m of
    # distance) and the whole path (chosen margins)
    span = float(np.max(hi[:2] - lo[:2]))
    cam.distance = 1.3 + 1.1 * span
    cam.azimuth, cam.elevation = azimuth, elevation
    frames = []
    with mujoco.Renderer(model, height=h, width=w) as renderer:
        for q in qpos:
            data.qpos[:] = q
            mujoco.mj_kinematics(model, data)
            renderer.update_scene(data, camera=cam)
            frames.append(renderer.render().copy())
    return frames


def _sheet(frames: list[np.ndarray], times: np.ndarray, title: str):
    from PIL import Image, ImageDraw

    h, w = frames[0].shape[:2]
    cols = 4
    rows = math.ceil(len(frames) / cols)
    top = 28
    sheet = Image.new("RGB", (cols * w, top + rows * h), "white")
    draw = ImageDraw.Draw(sheet)
    draw.text((8, 8), title, fill="black")
    for i, (f, t) in enumerate(zip(frames, times, strict=True)):
        x, y = (i % cols) * w, top + (i // cols) * h
        sheet.paste(Image.fromarray(f), (x, y))
        draw.text((x + 6, y + 6), f"t = {t:.2f} s", fill="white")
    return sheet


def render_walk(stem: str, title: str, a: tuple[float, float, float], azimuth: float,
                elevation: float, robot_file: Path, out_dir: Path, seed: int = 0,
                spec: FrameSpec = FrameSpec()) -> list[Path]:
    """The frame sheet and the GIF of one walk; returns the paths written."""
    from PIL import Image

    from behaviors.body.gait_plot import constants_from_robot_file

    c, _ = constants_from_robot_file(robot_file)
    cycle = 2.0 / c.psi
    stills = spec.warmup_s + np.arange(spec.stills) * (2.0 * cycle / spec.stills)
    gif = spec.warmup_s + np.arange(round(spec.gif_s * spec.gif_fps)) / spec.gif_fps
    times = np.unique(np.round(np.concatenate([stills, gif]), 6))
    model, qpos, base = _walk_states(robot_file, a, times, seed)
    index = {round(float(t), 6): i for i, t in enumerate(times)}
    pick = [index[round(float(t), 6)] for t in stills]
    pick_gif = [index[round(float(t), 6)] for t in gif]
    ar, ap, ay = a
    label = f"{title}, a_Robot = ({ar:g}, {ap:g}, {ay:g}), simulated (MuJoCo)"
    frames = _render(model, qpos[pick], base, spec.still_px, azimuth, elevation)
    out_dir.mkdir(parents=True, exist_ok=True)
    sheet_path = out_dir / f"{stem}_frames.png"
    _sheet(frames, stills, label).save(sheet_path, optimize=True)
    anim = _render(model, qpos[pick_gif], base, spec.gif_px, azimuth, elevation)
    gif_path = out_dir / f"{stem}.gif"
    images = [Image.fromarray(f).quantize(colors=64, method=Image.Quantize.MEDIANCUT)
              for f in anim]
    images[0].save(gif_path, save_all=True, append_images=images[1:], loop=0,
                   duration=round(1000 / spec.gif_fps), optimize=True)
    return [sheet_path, gif_path]
