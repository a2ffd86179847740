"""``MujocoWorld``: the physics world that every robot in it shares, and its clock.

It owns the MuJoCo model and data, the servo bank of every robot (:mod:`sim.servo`), every
robot's sampled sensors (:mod:`sim.robot_sensors`), external pushes and the physics clock.
``advance_to(t)`` steps physics in whole steps up to ``round(t / dt)`` (an integer step counter,
so simulated time never drifts), running the servo controllers and sampling the sensors on their
own periods in between, with ``mujoco.mj_step(..., nstep=k)`` for the stretches without an event.
It is idempotent: asking for a time already reached does nothing, so every robot's runner may
call it. One robot's view of it, the framework's Backend, is :class:`sim.backend.MujocoBackend`.

Event order at a physics step boundary ``s``: sensors due at ``s`` sample, then the servos due
at ``s`` compute their duty from the positions at ``s`` (so a target written at scheduler time
``t`` acts from the first servo tick at or after ``t``, as on the real robot), then physics
steps to the next event.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim.fault_schema import FaultSpec
from sim.faults import FaultSchedule
from sim.model import BuiltWorld
from sim.robot_sensors import RobotSensors
from sim.servo import ServoBank


class SimulationError(RuntimeError):
    """The physics diverged (MuJoCo flagged a bad state and would silently reset it)."""


_BAD_NAMES = ("mjWARN_BADQACC", "mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADCTRL")
_BAD = tuple(int(getattr(mujoco.mjtWarning, n)) for n in _BAD_NAMES)
_NO_SENSORS = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)


class MujocoWorld:
    """The physics world shared by every robot in it (see module docstring)."""

    def __init__(self, built: BuiltWorld, seed: int = 0):
        self.built = built
        self.model = built.model
        self.data = mujoco.MjData(self.model)
        self._warn_number = self.data.warning.number  # live view of the warning counters
        self._opt = self.model.opt  # one wrapper object (each ``model.opt`` builds one)
        self.dt = float(self.model.opt.timestep)
        self.rate = built.physics.rate
        self.servos = ServoBank(built)
        self.step = 0
        self._north = built.world.magnetic_north
        self._seed = seed
        self.sensors: list[RobotSensors] = []
        self._pushes: list[tuple[int, int, np.ndarray]] = []  # (end step, body id, force)
        self._cam_objects: list[list[tuple[str, np.ndarray]]] = []
        self.faults: FaultSchedule | None = None
        self.reset(seed)

    def set_faults(self, faults: dict[str, FaultSpec]) -> None:
        """Inject the composition's ``faults:`` (sim/faults.py) from the next reset on."""
        self.faults = FaultSchedule(self, faults) if faults else None
        self.reset(self._seed)

    # -- setup -----------------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """Initial state: robots at their poses in the stand pose, servos powered, clock 0."""
        self._seed = seed
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)  # also clears the warning counters
        stand = np.zeros(self.servos.n)
        for r, lay in enumerate(self.built.robots):
            off = self.servos.offsets[r]
            for i, jname in enumerate(lay.joint_names):
                q = lay.section.stand_pose.get(jname, 0.0)
                stand[off + i] = q
                d.qpos[lay.qpos_adr[i]] = q
        mujoco.mj_forward(m, d)
        self.servos.reset(d, stand)
        root = np.random.SeedSequence(seed)
        fs = self.faults
        self.sensors = [RobotSensors(lay, self.rate, ss,
                                     fs.extra_latency_steps(r) if fs is not None else None)
                        for r, (lay, ss) in enumerate(zip(self.built.robots,
                                                          root.spawn(len(self.built.robots)),
                                                          strict=True))]
        if fs is not None:
            fs.reset(seed)
        self._periods = sorted({p for s in self.sensors for p in s.periods}
                               | {g.period_steps for g in self.servos.groups})
        self._build_event_table()
        self._pushes.clear()
        self.step = 0
        # camera object lists: per robot, (kind, position array view) of everything it can see
        self._cam_objects = []
        gc = self.built.goal_centers
        goal_h = self.built.world.goals.height / 2
        goals = [(f"goal_{c}", np.array([p[0], p[1], goal_h])) for c, p in sorted(gc.items())]
        for r, _lay in enumerate(self.built.robots):
            objs: list[tuple[str, np.ndarray]] = []
            if self.built.ball_body_id >= 0:
                objs.append(("ball", d.xpos[self.built.ball_body_id]))
            objs += goals
            for o, other in enumerate(self.built.robots):
                if o != r:
                    objs.append(("robot", d.xpos[other.root_body_id]))
            self._cam_objects.append(objs)
        duty, offs = self.servos.duty, self.servos.offsets
        self._sample_args = [(s.sample, duty[offs[r]:offs[r] + s.n], self._cam_objects[r])
                             for r, s in enumerate(self.sensors)]
        self._sample(0)
        self.servos.update(d, 0)

    # -- time ------------------------------------------------------------------------------
    def _build_event_table(self) -> None:
        """Event steps over one cycle of all periods: which steps sample, which run servos.

        ``_next[r]`` is the distance from step ``r`` (mod the cycle) to the next event step, so
        the stepping loop finds its next stop with one lookup instead of scanning periods.
        """
        cycle = math.lcm(*self._periods)
        if cycle > 1 << 16:
            raise ValueError(
                f"the servo and sensor periods {self._periods} (physics steps) repeat only every "
                f"{cycle} steps; choose sensor rates closer to divisors of run.physics.rate")
        servo = np.zeros(cycle, dtype=bool)
        for g in self.servos.groups:
            servo[::g.period_steps] = True
        sense = np.zeros(cycle, dtype=bool)
        for s in self.sensors:
            for p in s.periods:
                sense[::p] = True
        event = servo | sense
        steps = np.flatnonzero(event)
        nxt = np.empty(cycle, np.int64)
        for r in range(cycle):
            later = steps[steps > r]
            nxt[r] = (later[0] if len(later) else steps[0] + cycle) - r
        self._cycle = cycle
        self._next = nxt.tolist()
        self._servo_due = servo.tolist()
        self._sense_due = sense.tolist()
        # steps at which some robot samples MuJoCo's sensordata (accelerometer or gyros)
        reads = np.zeros(cycle, dtype=bool)
        for s in self.sensors:
            reads[::s.acc.period] = True
            reads[::s.gyro.period] = True
        self._reads_sensors = reads.tolist()

    def advance_to(self, t_s: float) -> None:
        """Step physics to the step nearest ``t_s`` (never backwards).

        MuJoCo's sensors (the accelerometer and gyros; the accelerometer needs the expensive
        post-constraint pass) are computed only in the physics step that ends at a step where
        they are sampled: with ``mjDSBL_SENSOR`` set for the others. No dynamics reads them, so
        the trajectory is bit for bit the one with sensors every step, and every sample reads
        what it read before (the values of the forward pass of the step before it). On the
        striker demo's world (servos, sensor models and a read at 180 Hz) the stepping took
        28.7 ms of CPU per simulated second with sensors in every step, 27.9 with this (one
        run, interleaved).
        """
        target = round(t_s * self.rate)
        step = self.step
        if step < target:
            m, d, dt, north = self.model, self.data, self.dt, self._north
            cycle, nxt_tab, servo_due, sense_due, reads = (
                self._cycle, self._next, self._servo_due, self._sense_due, self._reads_sensors)
            samplers, servo_update, mj_step = self._sample_args, self.servos.update, mujoco.mj_step
            fast = self.servos.fast_update(d)  # (relax changes between calls, not within)
            opt = self._opt
            on = opt.disableflags  # as the model has them (restored below)
            off = on | _NO_SENSORS
            flags = on
            try:
                while step < target:
                    ev = step + nxt_tab[step % cycle]  # the next event step
                    end = ev if ev < target else target
                    pushes = self._pushes
                    if pushes:  # a push ends at its own step (not an event of the table)
                        end = min(end, min(e for e, _, _ in pushes))
                    n = end - step
                    if reads[end % cycle]:  # a sample at ``end`` reads this step's sensors
                        if n > 1:
                            if flags != off:
                                opt.disableflags = flags = off
                            mj_step(m, d, nstep=n - 1)
                        if flags != on:
                            opt.disableflags = flags = on
                        mj_step(m, d, nstep=1)
                    else:
                        if flags != off:
                            opt.disableflags = flags = off
                        mj_step(m, d, nstep=n)
                    step = end
                    self.step = step
                    if pushes:
                        self._expire_pushes()
                    if end == ev:
                        r = step % cycle
                        if sense_due[r]:  # = self._sample(step), inlined
                            for sample, duty, objects in samplers:
                                sample(step, d, duty, dt, north, objects)
                        if servo_due[r]:
                            if fast is not None:
                                fast()
                            else:
                                servo_update(d, step)
            finally:
                if flags != on:
                    opt.disableflags = on
        faults = self.faults
        if faults is not None and step >= faults.next_step:
            faults.update(step)
        warn = self._warn_number
        for w in _BAD:  # numpy indexing of the counters' view; d.warning[w] builds an object
            if warn[w]:
                self._diverged()

    def _diverged(self) -> None:
        """MuJoCo met NaN/inf (and reset the state): never continue silently."""
        d = self.data
        what = ", ".join(f"{n[7:]} x{d.warning[w].number} (last at index {d.warning[w].lastinfo})"
                         for n, w in zip(_BAD_NAMES, _BAD, strict=True) if d.warning[w].number)
        raise SimulationError(
            f"physics diverged before t = {self.time_s:.4f} s: {what}. Typical causes: a NaN "
            "joint target, an extreme push, or a timestep too large for the servo stiffness.")

    @property
    def time_s(self) -> float:
        return self.step * self.dt

    # -- sensors ---------------------------------------------------------------------------
    def _sample(self, step: int) -> None:
        """Every robot's sensors due at ``step`` take their samples (see sim.robot_sensors)."""
        d, dt, north = self.data, self.dt, self._north
        for sample, duty, objects in self._sample_args:
            sample(step, d, duty, dt, north, objects)

    # -- external actions (scenarios, tests) ------------------------------------------------
    def push(self, body: str, force_n: np.ndarray, duration_s: float) -> None:
        """Apply a world-frame force (N) at a body's centre of mass for ``duration_s``."""
        bid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0:
            raise KeyError(f"no body {body!r} in the model")
        f = np.asarray(force_n, float)
        self.data.xfrc_applied[bid, :3] += f
        self._pushes.append((self.step + max(1, round(duration_s * self.rate)), bid, f))

    def _expire_pushes(self) -> None:
        keep = []
        for end, bid, f in self._pushes:
            if self.step >= end:
                self.data.xfrc_applied[bid, :3] -= f
            else:
                keep.append((end, bid, f))
        self._pushes = keep

    def set_ball(self, pos_m: np.ndarray, vel_mps: np.ndarray | None = None) -> None:
        """Place the ball (x, y on the carpet) with an optional planar velocity."""
        b = self.built
        if b.ball_body_id < 0:
            raise RuntimeError("this world has no ball")
        a, v = b.ball_qpos_adr, b.ball_dof_adr
        r = b.world.ball.radius  # type: ignore[union-attr]
        self.data.qpos[a:a + 7] = (pos_m[0], pos_m[1], r, 1.0, 0.0, 0.0, 0.0)
        self.data.qvel[v:v + 6] = 0.0
        if vel_mps is not None:
            self.data.qvel[v:v + 2] = vel_mps[:2]
            self.data.qvel[v + 3:v + 6] = (-vel_mps[1] / r, vel_mps[0] / r, 0.0)
        mujoco.mj_forward(self.model, self.data)
