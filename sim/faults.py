"""Fault injection: the composition's ``faults:`` (sim/fault_schema.py) applied to the world.

Where each fault acts, and why there:

- **Sensor faults** change what :meth:`sim.backend.MujocoBackend.read` delivers, after the
  sensor models (noise, saturation, latency) did their part: the fault is in the sensor or its
  wire, not in the physics. While a fault on a signal is active the backend re-copies that
  signal at every read (its cache would otherwise keep a modified value and bias it twice), then
  :meth:`RobotFaults.apply` changes the frame. ``dropout`` also keeps the sample's time stamp
  (``SensorFrame.*_t_s``: nothing new arrived); ``freeze`` repeats the values under fresh stamps
  (a stuck converter still sends packets); ``latency`` raises the signal's delivery delay for
  the fault's duration, so stamps lag by it (the delay buffers are sized for it at reset).
- **Servo faults** act on the servo bank: ``stuck`` replaces the joint's target by the position
  at the onset (a jammed gear holds where it is), ``limp`` opens its H-bridge (relaxed, whatever
  the joint agent asks), ``weak`` scales its stall torque.

Onsets and ends are checked once per ``advance_to`` (every scheduler instant), at the first
instant at or after the fault's time: deterministic, and free when no fault is due. Noise
faults draw from their own generator, spawned from the run's seed and the fault's position in
the file, so a run with faults repeats bit for bit and adding a fault changes no sensor noise.
Each onset and end is written to the robot runtime's event log (source ``sim/faults``; the
session attaches the logs), so the recording shows when the fault started.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from framework.backend import DETECTION_KINDS, Detection, SensorFrame
from sim.fault_schema import FaultSpec

# signal index of each sensor in MujocoBackend's read cache
SIGNALS = {"joints": 0, "accelerometer": 1, "gyro": 2, "compass": 3, "camera": 4}


@dataclass
class Fault:
    """One fault of one robot, with its run-time state."""

    name: str
    spec: FaultSpec
    robot: int
    start_step: int
    stop_step: float  # inf: to the end
    idx: np.ndarray | None = None  # joints: affected joint indices; servo: its bank index
    seq: int = 0  # position in the file (noise generator)
    active: bool = False
    held: object = None  # freeze / dropout: the values at the onset
    held_t: float = math.nan  # dropout: the stamp at the onset
    rng: np.random.Generator | None = None
    saved: float = 0.0  # latency: the delay before; weak: the stall torque before
    done: bool = False  # ended (or started and ended within one advance) this episode


@dataclass
class RobotFaults:
    """The sensor faults of one robot currently active (applied by its backend's read)."""

    active: list[Fault] = field(default_factory=list)
    signals: set[int] = field(default_factory=set)  # signal indices with an active fault

    def apply(self, f: SensorFrame) -> None:
        """Change the freshly read frame ``f`` by every active sensor fault."""
        for fl in self.active:
            _apply(fl, f)


def _apply(fl: Fault, f: SensorFrame) -> None:
    sp, k = fl.spec, fl.spec.kind
    s = sp.sensor
    if s == "camera":
        _apply_camera(fl, f)
        return
    if k == "latency":
        return  # the delivery delay itself is the fault
    if s == "joints":
        idx = fl.idx
        arrays = (f.joint_pos_rad, f.joint_duty)
        if k == "nan":
            for a in arrays:
                a[idx] = math.nan
        elif k in ("freeze", "dropout"):
            if fl.held is None:
                fl.held, fl.held_t = tuple(a[idx].copy() for a in arrays), f.joints_t_s
            for a, h in zip(arrays, fl.held, strict=True):  # type: ignore[arg-type]
                a[idx] = h
            if k == "dropout":
                f.joints_t_s = fl.held_t
        elif k == "bias":
            f.joint_pos_rad[idx] += sp.value
        else:  # noise
            f.joint_pos_rad[idx] += sp.std * fl.rng.standard_normal(len(idx))  # type: ignore[union-attr]
        return
    if s == "compass":
        if k == "nan":
            f.compass_rad = math.nan
        elif k in ("freeze", "dropout"):
            if fl.held is None:
                fl.held, fl.held_t = f.compass_rad, f.compass_t_s
            f.compass_rad = fl.held  # type: ignore[assignment]
            if k == "dropout":
                f.compass_t_s = fl.held_t
        elif k == "bias":
            f.compass_rad += sp.value  # type: ignore[operator]
        else:
            f.compass_rad += sp.std * float(fl.rng.standard_normal())  # type: ignore[union-attr,operator]
        return
    a, stamp = (f.accel_mps2, "accel_t_s") if s == "accelerometer" else (f.gyro_rps, "gyro_t_s")
    if k == "nan":
        a[:] = math.nan
    elif k in ("freeze", "dropout"):
        if fl.held is None:
            fl.held, fl.held_t = a.copy(), getattr(f, stamp)
        a[:] = fl.held
        if k == "dropout":
            setattr(f, stamp, fl.held_t)
    elif k == "bias":
        a += sp.value
    else:
        a += sp.std * fl.rng.standard_normal(3)  # type: ignore[union-attr]


def _apply_camera(fl: Fault, f: SensorFrame) -> None:
    sp, k = fl.spec, fl.spec.kind
    if k == "latency":
        return
    if k == "blind":
        f.detections = []
        f.camera_blank = True
        f.horizon_rad[:] = math.nan
    elif k in ("freeze", "dropout"):
        if fl.held is None:
            fl.held, fl.held_t = (list(f.detections), f.horizon_rad.copy()), f.camera_t_s
        f.detections = fl.held[0]  # type: ignore[index]
        f.horizon_rad[:] = fl.held[1]  # type: ignore[index]
        if k == "dropout":
            f.camera_t_s = fl.held_t
    elif k == "nan":
        # vision's output for every object kind reads NaN, as does the horizon
        f.detections = [Detection(kind=k, angle_rad=math.nan, distance_m=math.nan,
                                  t_s=f.camera_t_s) for k in DETECTION_KINDS]
        f.horizon_rad[:] = math.nan
    else:  # bias, noise: on the bearings
        rng = fl.rng
        f.detections = [
            replace(d, angle_rad=d.angle_rad + (sp.value if k == "bias"
                                                else sp.std * float(rng.standard_normal())))  # type: ignore[union-attr,operator]
            for d in f.detections]


class FaultSchedule:
    """Every fault of a world: onsets and ends, servo faults, the per-robot sensor fault lists.

    ``world`` is the :class:`sim.physics.MujocoWorld`; :meth:`reset` re-arms every fault (a reset
    run repeats a fresh one). ``events[r]`` is robot r's event log (None: not logged)."""

    def __init__(self, world, faults: dict[str, FaultSpec]):
        self.world = world
        built = world.built
        names = [lay.instance for lay in built.robots]
        self.specs = []
        for seq, (name, sp) in enumerate(faults.items()):
            r = names.index(sp.robot) if sp.robot is not None else 0
            lay = built.robots[r]
            joint = sp.servo or sp.joint
            idx = None
            if joint is not None:
                idx = np.array([lay.joint_names.index(joint)], np.int64)
            elif sp.sensor == "joints":
                idx = np.arange(len(lay.joint_names))
            self.specs.append((name, sp, r, idx, seq))
        self.robots = [RobotFaults() for _ in built.robots]
        self.events: list = [None] * len(built.robots)
        self.faults: list[Fault] = []
        self.next_step = math.inf

    def extra_latency_steps(self, robot: int) -> dict[str, int]:
        """Per sensor, the largest latency spike of this robot (delay buffers are sized for it)."""
        out: dict[str, int] = {}
        for _, sp, r, _, _ in self.specs:
            if r == robot and sp.kind == "latency":
                n = round(sp.delay_s * self.world.rate)  # type: ignore[operator]
                out[sp.sensor] = max(out.get(sp.sensor, 0), n)  # type: ignore[index]
        return out

    def reset(self, seed: int) -> None:
        rate = self.world.rate
        ss = np.random.SeedSequence([seed, 0xFA17])
        children = ss.spawn(max(1, len(self.specs)))
        self.faults = [
            Fault(name, sp, r, round(sp.start_s * rate),
                  math.inf if math.isinf(sp.stop_s) else round(sp.stop_s * rate),
                  idx=idx, seq=seq, rng=np.random.default_rng(children[seq]))
            for name, sp, r, idx, seq in self.specs]
        for rf in self.robots:
            rf.active.clear()
            rf.signals.clear()
        self._plan()

    def _plan(self) -> None:
        nxt = math.inf
        for fl in self.faults:
            if fl.active:
                nxt = min(nxt, fl.stop_step)
            elif not fl.done:
                nxt = min(nxt, fl.start_step)
        self.next_step = nxt

    def update(self, step: int) -> None:
        """Start and end the faults due at or before ``step`` (when ``step >= next_step``)."""
        for fl in self.faults:
            if not fl.active and not fl.done and step >= fl.start_step:
                if step < fl.stop_step:
                    self._start(fl)
                else:
                    fl.done = True  # started and ended within one advance: never active
            elif fl.active and step >= fl.stop_step:
                self._stop(fl)
        self._plan()

    def _log(self, fl: Fault, text: str) -> None:
        ev = self.events[fl.robot]
        if ev is not None:
            ev.add(self.world.time_s, "warning", "sim/faults", text)

    def _start(self, fl: Fault) -> None:
        fl.active = True
        sp, w = fl.spec, self.world
        sv = w.servos
        off = sv.offsets[fl.robot]
        if sp.servo is not None:
            i = off + int(fl.idx[0])  # type: ignore[index]
            if sp.kind == "stuck":
                sv.stuck[i] = True
                sv.stuck_pos[i] = w.data.qpos[sv.qpos_adr[i]]
                sv.target[i] = sv.stuck_pos[i]
            elif sp.kind == "limp":
                sv.limp[i] = True
                sv.relaxed[i] = True
                sv.apply_relaxed()
            else:
                fl.saved = float(sv.stall[i])
                sv.stall[i] *= sp.scale  # type: ignore[operator]
        else:
            if sp.kind == "latency":
                sig = w.sensors[fl.robot].signal(sp.sensor)
                fl.saved = sig.latency
                sig.latency += round(sp.delay_s * w.rate)  # type: ignore[operator]
            rf = self.robots[fl.robot]
            rf.active.append(fl)
            rf.signals.add(SIGNALS[sp.sensor])  # type: ignore[index]
        what = {"bias": f" {sp.value}", "noise": f" std {sp.std}",
                "latency": f" +{sp.delay_s} s", "weak": f" x{sp.scale}"}.get(sp.kind, "")
        self._log(fl, f"fault {fl.name!r} started: {sp.target} {sp.kind}{what}"
                      + ("" if math.isinf(fl.stop_step) else
                         f" until t = {fl.stop_step / w.rate:.3f} s"))

    def _stop(self, fl: Fault) -> None:
        fl.active = False
        fl.done = True
        sp, w = fl.spec, self.world
        sv = w.servos
        if sp.servo is not None:
            i = sv.offsets[fl.robot] + int(fl.idx[0])  # type: ignore[index]
            if sp.kind == "stuck":
                sv.stuck[i] = False
            elif sp.kind == "limp":
                sv.limp[i] = False
                sv.relaxed[i] = sv.requested[i]
                sv.apply_relaxed()
            else:
                sv.stall[i] = fl.saved
        else:
            if sp.kind == "latency":
                w.sensors[fl.robot].signal(sp.sensor).latency = int(fl.saved)
            rf = self.robots[fl.robot]
            rf.active.remove(fl)
            rf.signals = {SIGNALS[o.spec.sensor] for o in rf.active}  # type: ignore[index]
        fl.held = None
        self._log(fl, f"fault {fl.name!r} ended: {sp.target} {sp.kind}")
