"""One walking experiment through the framework: robot file -> Runtime -> MujocoBackend.

Used by ``jupp bench walk`` and the gait scenario tests. A run builds the composition of a robot
file with a few overrides (written as a small YAML file that ``extends:`` it, so the real
composition mechanism is exercised): a world without ball and goals within reach (60 s of
walking covers 9 m), and optionally other gait params. A run is specified by the paper's
amplitudes a_Robot = (a_r, a_p, a_y) (the paper's signs: a_r > 0 steps right, a_y > 0 turns
clockwise), because the paper states its results that way; the rig turns them into the robot
agent's ``walk`` actuator, REP-103 (forward, left, ccw), that commands them. No robot-layer
behavior writes it in these runs, so the value set here is held, exactly as if a skill had
written it.

Measurements use ground truth (``frame.truth``), sampled at every body-part tick: the base
position and heading give forward / left speed in the robot's own frame and the ccw turning rate,
over whole gait cycles after the start-up (ramp and fade-in), so the lateral sway averages out.
A fall is a trunk roll or pitch beyond 45 degrees or the pelvis below 60 % of its start height.
"""

from __future__ import annotations

import json
import math
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from behaviors.body.gait import GaitParams, split_params
from behaviors.body.gait_config import find_gait_params
from behaviors.body.gait_engine import paper_to_rep103
from behaviors.body.gait_equations import GaitConstants, velocity_of

FALL_TILT_RAD = math.radians(45.0)
BODY_PART_DT = 0.012


@dataclass
class Measured:
    """What one run measured: SI, REP-103 (speeds in the robot frame, + = forward / left / ccw);
    ``a`` is the commanded a_Robot in the paper's signs."""

    a: tuple[float, float, float]
    duration_s: float
    fell: bool
    t_fall_s: float | None
    forward_mps: float
    left_mps: float
    ccw_rps: float
    roll_rms_rad: float
    pitch_rms_rad: float
    psi: float

    @property
    def forward_step_m(self) -> float:
        return self.forward_mps / self.psi

    @property
    def left_step_m(self) -> float:
        return self.left_mps / self.psi

    @property
    def ccw_step_rad(self) -> float:
        return self.ccw_rps / self.psi


def _gait_path(agents: dict[str, Any], prefix: tuple[str, ...] = ()) -> tuple[str, ...] | None:
    for name, decl in agents.items():
        if not isinstance(decl, dict):
            continue
        for bname, b in (decl.get("behaviors") or {}).items():
            if isinstance(b, dict) and b.get("type") == "gait":
                return (*prefix, name, "behaviors", bname)
        found = _gait_path(decl.get("children") or {}, (*prefix, name, "children"))
        if found is not None:
            return found
    return None


class WalkRig:
    """Build-once description of a robot file plus overrides; ``run`` makes a fresh world."""

    def __init__(self, robot_file: str | Path, gait_overrides: dict[str, Any] | None = None,
                 extra: dict[str, Any] | None = None):
        from framework.composition import load_composition
        from framework.yamlio import load_yaml

        self.robot_file = Path(robot_file).resolve()
        data, _ = load_yaml(self.robot_file)
        path = _gait_path(data.get("agents") or {})
        if path is None:
            raise ValueError(f"{self.robot_file}: no behavior of type 'gait' in agents:")
        over: dict[str, Any] = {
            "world": {"field": {"length": "40 m", "width": "40 m"}, "ball": None},
        }
        if gait_overrides:
            node = over.setdefault("agents", {})
            for key in path:
                node = node.setdefault(key, {})
            node["params"] = dict(gait_overrides)
        if extra:
            _merge(over, extra)
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", prefix="jupp_walk_",
                                         delete=False) as fh:
            fh.write(f"extends: {json.dumps(str(self.robot_file))}\n")
            yaml.safe_dump(over, fh, sort_keys=False)
        self.path = Path(fh.name)
        try:
            self.composition = load_composition(self.path)
        finally:
            self.path.unlink()
        merged, _ = load_yaml(self.robot_file)
        params = find_gait_params(merged.get("agents") or {}) or {}
        params.update(gait_overrides or {})
        self.constants, self.ramp = split_params(GaitParams(**params), self.composition)

    def velocity(self, a: Sequence[float]) -> np.ndarray:
        """The ``walk`` command (forward m/s, left m/s, ccw rad/s) that asks for the paper's
        amplitudes ``a`` (inverse of eqs (3)-(4), then the paper's signs to REP-103)."""
        return paper_to_rep103(velocity_of(np.asarray(a, float), self.constants), np.zeros(3))

    def run(self, schedule: Callable[[float], Sequence[float]] | Sequence[float], duration_s: float,
            seed: int = 0, t_measure_s: float = 4.0, stop_on_fall: bool = True,
            control: Callable[[Any, float], None] | None = None) -> Measured:
        """Walk for ``duration_s``; ``schedule`` is a fixed a_Robot or a function of time.

        ``control(runtime, t)``, if given, runs before every body-part tick (tests use it to
        flip robot actuators such as ``gait_enable`` or to record values); the trajectory of the
        last run is kept in ``self.log`` (t, x, y, yaw, roll, pitch).
        """
        from framework.runtime import Runtime
        from sim.backend import MujocoBackend, MujocoWorld
        from sim.loader import build_from_composition

        built = build_from_composition(self.composition)
        world = MujocoWorld(built, seed=seed)
        backend = MujocoBackend(world, 0, truth_contacts=False)
        rt = Runtime(self.composition, backend, seed=seed, on_error="raise")
        robot = next(a for a in rt.agents.values() if a.kind_name == "robot")
        walk = robot.actuators["walk"]
        robot.actuators["gait_enable"] = True  # the rig walks (robot files stand by default)
        fixed = None if callable(schedule) else tuple(float(x) for x in schedule)
        truth = backend.frame.truth
        n = round(duration_s / BODY_PART_DT)
        log = np.zeros((n + 1, 6))  # t, x, y, yaw, roll, pitch
        z0 = float(truth["base_pos"][2])
        fell, t_fall, k_end = False, None, n
        a_now = fixed
        if fixed is not None:
            walk[:] = self.velocity(fixed)
        for k in range(n + 1):
            t = k * BODY_PART_DT
            if fixed is None:
                a_t = tuple(schedule(t))
                if a_t != a_now:
                    walk[:] = self.velocity(a_t)
                    a_now = a_t
            if control is not None:
                control(rt, t)
            rt.run(BODY_PART_DT)
            p, rpy = truth["base_pos"], truth["base_rpy"]
            log[k] = (t + BODY_PART_DT, p[0], p[1], rpy[2], rpy[0], rpy[1])
            if (abs(rpy[0]) > FALL_TILT_RAD or abs(rpy[1]) > FALL_TILT_RAD
                    or p[2] < 0.6 * z0):
                fell, t_fall, k_end = True, t + BODY_PART_DT, k
                if stop_on_fall:
                    break
        rt.close()
        log = log[: k_end + 1]
        self.log = log
        return self._measure(fixed or (math.nan,) * 3, log, duration_s, fell, t_fall,
                             t_measure_s)

    def _measure(self, a, log, duration_s, fell, t_fall, t0) -> Measured:
        psi = self.constants.psi
        cycle = 2.0 / psi
        t = log[:, 0]
        i0 = int(np.searchsorted(t, t0))
        cycles = int((t[-1] - t[i0]) / cycle) if i0 < len(t) - 1 else 0
        nan = math.nan
        if cycles < 1:
            return Measured(a, duration_s, fell, t_fall, nan, nan, nan, nan, nan, psi)
        i1 = min(int(np.searchsorted(t, t[i0] + cycles * cycle)), len(t) - 1)
        span = t[i1] - t[i0]
        yaw = np.unwrap(log[:, 3])
        dx, dy = np.diff(log[i0:i1 + 1, 1]), np.diff(log[i0:i1 + 1, 2])
        h = yaw[i0:i1]
        fwd = float(np.sum(dx * np.cos(h) + dy * np.sin(h)) / span)
        left = float(np.sum(-dx * np.sin(h) + dy * np.cos(h)) / span)
        ccw = float((yaw[i1] - yaw[i0]) / span)
        roll = float(np.sqrt(np.mean(log[i0:i1, 4] ** 2)))
        pitch = float(np.sqrt(np.mean(log[i0:i1, 5] ** 2)))
        return Measured(a, duration_s, fell, t_fall, fwd, left, ccw, roll, pitch, psi)


def _merge(dst: dict, src: dict) -> None:
    for k, v in src.items():
        if isinstance(v, dict) and isinstance(dst.get(k), dict):
            _merge(dst[k], v)
        else:
            dst[k] = v


def constants_of(rig: WalkRig) -> GaitConstants:
    return rig.constants
