"""``MujocoBackend``: the framework's :class:`framework.backend.Backend` on a MuJoCo world.

Two objects, because several robots share one physics world:

- :class:`MujocoWorld` owns the model, the data, the servo bank of every robot and the physics
  clock. ``advance_to(t)`` steps physics in whole steps up to ``round(t / dt)`` (an integer step
  counter, so simulated time never drifts), running the servo controllers and sampling the
  sensors on their own periods in between, with ``mujoco.mj_step(..., nstep=k)`` for the stretches
  without an event. It is idempotent: asking for a time already reached does nothing, so every
  robot's runner may call it.
- :class:`MujocoBackend` is one robot's view: ``joint_names`` in the robot's order, its slice of
  the servo targets, its sensors, its :class:`framework.backend.SensorFrame`.

Event order at a physics step boundary ``s``: sensors due at ``s`` sample, then the servos due
at ``s`` compute their duty from the positions at ``s`` (so a target written at scheduler time
``t`` acts from the first servo tick at or after ``t``, as on the real robot), then physics
steps to the next event.

``frame.truth`` (tests and analysis only, never for control): ``base_pos`` (m), ``base_quat``
(w, x, y, z), ``base_rpy`` (rad), ``base_vel`` (m/s), ``com`` (m), ``foot_force`` (N, normal force
per foot, left/right), ``ball_pos``, ``ball_vel``, ``joint_pos`` (exact positions). The arrays are
preallocated and updated in place by ``read()``.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from framework.backend import Backend, SensorFrame
from sim.model import BuiltWorld, RobotLayout
from sim.sensors import Camera, SampledSignal, steps_for, wrap_angle
from sim.servo import ServoBank


class SimulationError(RuntimeError):
    """The physics diverged (MuJoCo flagged a bad state and would silently reset it)."""


_BAD_NAMES = ("mjWARN_BADQACC", "mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADCTRL")
_BAD = tuple(int(getattr(mujoco.mjtWarning, n)) for n in _BAD_NAMES)


def quat_to_rpy(q: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (rad, x-y-z intrinsic as z-y-x extrinsic) from a (w, x, y, z) quaternion."""
    w, x, y, z = q
    out[0] = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    out[1] = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    out[2] = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return out


class Truth(dict):
    """Ground truth of one robot, computed when a key is read (``frame.truth``).

    A dict of preallocated arrays; reading a key (``truth["base_pos"]``, ``.get``) refreshes that
    array from the physics state first, so a controller that never looks at the truth pays
    nothing for it, while tests and the recorder always see the current values. The arrays are
    updated in place: a kept reference shows the value of its last refresh.
    """

    def __init__(self, refresh: dict[str, object]):
        super().__init__()
        self._refresh = refresh

    def __getitem__(self, key: str):
        fn = self._refresh.get(key)
        if fn is not None:
            fn()  # type: ignore[operator]
        return super().__getitem__(key)

    def get(self, key: str, default=None):
        if key not in self:
            return default
        return self[key]

    def values(self):  # type: ignore[override]
        return [self[k] for k in self]

    def items(self):  # type: ignore[override]
        return [(k, self[k]) for k in self]


class _RobotSensors:
    """The sampled sensors of one robot (buffers, noise generators, camera)."""

    def __init__(self, lay: RobotLayout, rate: float, seed_seq: np.random.SeedSequence):
        s = lay.section.sensors
        n = len(lay.joint_names)
        rngs = [np.random.default_rng(ss) for ss in seed_seq.spawn(5)]
        self.rng_joint, self.rng_acc, self.rng_gyro, self.rng_comp, rng_cam = rngs
        self.spec = s
        def signal(dim: int, spec) -> SampledSignal:
            return SampledSignal(dim, steps_for(spec.rate, rate), round(spec.latency * rate))

        self.joints = signal(2 * n, s.joints)
        self.acc = signal(3, s.accelerometer)
        self.gyro = signal(3, s.gyro)
        self.compass = signal(1, s.compass)
        self.camera = Camera(s.camera, rate, rng_cam)
        self.acc_available = np.array([a in s.accelerometer.axes for a in "xyz"])
        self.gyro_range = np.array(s.gyro.range)
        self.neg_gyro_range = -self.gyro_range
        self.noise_n = np.zeros(n)
        self.noise_3 = np.zeros(3)
        self.periods = [self.joints.period, self.acc.period, self.gyro.period,
                        self.compass.period, self.camera.period]
        # steps (mod the periods' lcm) at which any of this robot's sensors samples
        self.lcm = math.lcm(*self.periods)  # bounded by MujocoWorld's event-table check
        table = np.zeros(min(self.lcm, 1 << 16), dtype=bool)
        for p in self.periods:
            table[::p] = True
        self.due_table = table.tolist()
        self.n = n

    def reset(self) -> None:
        for sig in (self.joints, self.acc, self.gyro, self.compass):
            sig.reset()
        self.camera.reset()


class MujocoWorld:
    """The physics world shared by every robot in it (see module docstring)."""

    def __init__(self, built: BuiltWorld, seed: int = 0):
        self.built = built
        self.model = built.model
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        self.rate = built.physics.rate
        self.servos = ServoBank(built)
        self.step = 0
        self._north = built.world.magnetic_north
        self._seed = seed
        self.sensors: list[_RobotSensors] = []
        self._pushes: list[tuple[int, int, np.ndarray]] = []  # (end step, body id, force)
        self._cam_objects: list[list[tuple[str, np.ndarray]]] = []
        self.reset(seed)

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
        self.sensors = [_RobotSensors(lay, self.rate, ss)
                        for lay, ss in zip(self.built.robots, root.spawn(len(self.built.robots)),
                                           strict=True)]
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

    def advance_to(self, t_s: float) -> None:
        """Step physics to the step nearest ``t_s`` (never backwards)."""
        target = round(t_s * self.rate)
        m, d = self.model, self.data
        cycle, nxt_tab, servo_due, sense_due = (
            self._cycle, self._next, self._servo_due, self._sense_due)
        step = self.step
        while step < target:
            nxt = step + nxt_tab[step % cycle]
            if self._pushes:
                nxt = min(nxt, min(end for end, _, _ in self._pushes))
            n = min(nxt, target) - step
            mujoco.mj_step(m, d, nstep=n)
            step += n
            self.step = step
            if self._pushes:
                self._expire_pushes()
            r = step % cycle
            if sense_due[r]:
                self._sample(step)
            if servo_due[r]:
                self.servos.update(d, step)
        if any(d.warning[w].number for w in _BAD):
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
        d = self.data
        for r, (lay, s) in enumerate(zip(self.built.robots, self.sensors, strict=True)):
            if not s.due_table[step % s.lcm]:
                continue
            spec = s.spec
            if s.joints.due(step):
                row = s.joints.slot(step)
                n = s.n
                pos = row[:n]
                d.qpos.take(lay.qpos_adr, out=pos)
                js = spec.joints
                nb = s.noise_n
                if js.noise > 0:
                    s.rng_joint.standard_normal(out=nb)
                    nb *= js.noise
                    pos += nb
                if js.resolution > 0:
                    pos /= js.resolution
                    np.round(pos, out=pos)
                    pos *= js.resolution
                off = self.servos.offsets[r]
                duty = row[n:]
                duty[:] = self.servos.duty[off:off + n]
                if js.duty_noise > 0:
                    s.rng_joint.standard_normal(out=nb)
                    nb *= js.duty_noise
                    duty += nb
                np.minimum(duty, 1.0, out=duty)
                np.maximum(duty, -1.0, out=duty)
            if s.acc.due(step):
                row = s.acc.slot(step)
                row[:] = d.sensordata[lay.accel_adr:lay.accel_adr + 3]
                a = spec.accelerometer
                s.rng_acc.standard_normal(out=s.noise_3)
                s.noise_3 *= a.noise
                row += s.noise_3
                np.minimum(row, a.range, out=row)
                np.maximum(row, -a.range, out=row)
            if s.gyro.due(step):
                row = s.gyro.slot(step)
                row[:] = d.sensordata[lay.gyro_adr:lay.gyro_adr + 3]
                s.rng_gyro.standard_normal(out=s.noise_3)
                s.noise_3 *= spec.gyro.noise
                row += s.noise_3
                np.minimum(row, s.gyro_range, out=row)
                np.maximum(row, s.neg_gyro_range, out=row)
            if s.compass.due(step):
                row = s.compass.slot(step)
                R = d.xmat[lay.compass_body_id]
                heading = math.atan2(R[3], R[0])  # forward axis (column x) in the plane
                row[0] = wrap_angle(heading - self._north
                                    + spec.compass.noise * float(s.rng_comp.standard_normal()))
            if step % s.camera.period == 0:
                R = d.xmat[lay.root_body_id]
                heading = math.atan2(R[3], R[0])
                s.camera.capture(step, self.dt, d.site_xpos[lay.camera_site_id],
                                 d.site_xmat[lay.camera_site_id], heading, self._cam_objects[r])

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


class MujocoBackend(Backend):
    """One robot of a :class:`MujocoWorld` behind the framework's Backend interface."""

    def __init__(self, world: MujocoWorld, robot: int | str = 0, truth_contacts: bool = True):
        self.world = world
        if isinstance(robot, str):
            names = [lay.instance for lay in world.built.robots]
            if robot not in names:
                raise KeyError(f"no robot instance {robot!r} in the world, found {names}")
            robot = names.index(robot)
        self.index = robot
        self.layout = world.built.robots[robot]
        self.joint_names = self.layout.joint_names
        n = len(self.joint_names)
        self.frame = SensorFrame(n)
        self._off = world.servos.offsets[robot]
        self._sl = slice(self._off, self._off + n)
        self._target_view = world.servos.target[self._sl]
        self.truth_contacts = truth_contacts
        lo = world.model.jnt_range[[world.model.dof_jntid[a] for a in self.layout.dof_adr]]
        self.joint_min = lo[:, 0].copy()
        self.joint_max = lo[:, 1].copy()
        sec = self.layout.section
        self.joint_speed = np.array(
            [sec.servo_types[st].no_load_speed for st in self.layout.servo_types])
        self._force6 = np.zeros(6)
        refresh = {
            "base_pos": self._t_base, "base_quat": self._t_base, "base_rpy": self._t_base,
            "base_vel": self._t_base, "com": self._t_com, "joint_pos": self._t_joints,
            "ball_pos": self._t_ball, "ball_vel": self._t_ball, "foot_force": self._t_feet,
        }
        t = self.frame.truth = Truth(refresh)
        for key, size in (("base_pos", 3), ("base_quat", 4), ("base_rpy", 3), ("base_vel", 3),
                          ("com", 3), ("foot_force", 2), ("ball_pos", 3), ("ball_vel", 3)):
            dict.__setitem__(t, key, np.zeros(size))
        dict.__setitem__(t, "joint_pos", np.zeros(n))
        self.frame.accel_available[:] = world.sensors[robot].acc_available

    # -- Backend interface -------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """Reset the whole world (all robots) to t = 0 with ``seed``; runs before t = 0."""
        self.world.reset(seed)
        self.frame.accel_available[:] = self.world.sensors[self.index].acc_available
        self.read()

    def advance_to(self, t_s: float) -> None:
        """Step the shared world's physics to ``t_s`` (no-op if another robot already did)."""
        self.world.advance_to(t_s)

    def read(self) -> SensorFrame:
        """Delivered (delayed, noisy, saturated) measurements of this robot, plus truth."""
        w, f = self.world, self.frame
        s = w.sensors[self.index]
        step = w.step
        f.t_s = step * w.dt
        n = s.n
        row = s.joints.latest(step)
        if row is not None:
            f.joint_pos_rad[:] = row[:n]
            f.joint_duty[:] = row[n:]
        row = s.acc.latest(step)
        if row is not None:
            f.accel_mps2[:] = row
        row = s.gyro.latest(step)
        if row is not None:
            f.gyro_rps[:] = row
        row = s.compass.latest(step)
        if row is not None:
            f.compass_rad = float(row[0])
        dets = s.camera.deliver(step)
        if f.detections is not dets:
            f.detections = dets
        return f

    def write_joint_targets(self, q_rad: np.ndarray) -> None:
        """Servo targets (rad, joint order), clipped to the joint range.

        They act from the next servo control tick on. A non-finite target is refused (ValueError
        naming the joints): it would turn into a NaN torque and a diverged simulation."""
        if not np.isfinite(q_rad).all():
            bad = [self.joint_names[i] for i in np.flatnonzero(~np.isfinite(q_rad))]
            raise ValueError(f"non-finite joint targets for {bad}")
        out = self._target_view
        np.minimum(q_rad, self.joint_max, out=out)
        np.maximum(out, self.joint_min, out=out)

    def set_relaxed(self, mask: np.ndarray) -> None:
        """True = servo unpowered: no torque and no back-EMF braking."""
        sv = self.world.servos
        if not np.array_equal(sv.relaxed[self._sl], mask):
            sv.relaxed[self._sl] = mask
            sv.apply_relaxed()

    # -- extras (scenarios, tests) -------------------------------------------------------------
    def joint_limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(min rad, max rad, max speed rad/s) per joint: the robot file's ranges and the
        servos' no-load speeds; joint agents limit their targets with them."""
        return self.joint_min, self.joint_max, self.joint_speed

    @property
    def targets(self) -> np.ndarray:
        return self.world.servos.target[self._sl]

    @property
    def duty(self) -> np.ndarray:
        return self.world.servos.duty[self._sl]

    def push(self, force_n: np.ndarray, duration_s: float, segment: str | None = None) -> None:
        """Push this robot (world-frame force in N at a segment, default the root) for a while."""
        body = f"{self.layout.instance}/{segment}" if segment else self.layout.root_body
        self.world.push(body, force_n, duration_s)

    # -- ground truth, refreshed on access (see Truth) ----------------------------------------
    def _t_base(self) -> None:
        d, lay = self.world.data, self.layout
        t = self.frame.truth
        get = dict.__getitem__
        get(t, "base_pos")[:] = d.xpos[lay.root_body_id]
        q = get(t, "base_quat")
        q[:] = d.xquat[lay.root_body_id]
        quat_to_rpy(q, get(t, "base_rpy"))
        if lay.root_dof_adr >= 0:
            get(t, "base_vel")[:] = d.qvel[lay.root_dof_adr:lay.root_dof_adr + 3]

    def _t_com(self) -> None:
        dict.__getitem__(self.frame.truth, "com")[:] = self.world.data.subtree_com[
            self.layout.root_body_id]

    def _t_joints(self) -> None:
        np.take(self.world.data.qpos, self.layout.qpos_adr,
                out=dict.__getitem__(self.frame.truth, "joint_pos"))

    def _t_ball(self) -> None:
        b, d, t = self.world.built, self.world.data, self.frame.truth
        if b.ball_body_id >= 0:
            dict.__getitem__(t, "ball_pos")[:] = d.qpos[b.ball_qpos_adr:b.ball_qpos_adr + 3]
            dict.__getitem__(t, "ball_vel")[:] = d.qvel[b.ball_dof_adr:b.ball_dof_adr + 3]

    def _t_feet(self) -> None:
        w, d, lay = self.world, self.world.data, self.layout
        ff = dict.__getitem__(self.frame.truth, "foot_force")
        ff[:] = 0.0
        ncon = d.ncon
        if not ncon or not self.truth_contacts:
            return
        g1 = d.contact.geom1[:ncon]
        g2 = d.contact.geom2[:ncon]
        for k, side in enumerate(("left", "right")):
            gid = lay.foot_geom_ids.get(side, -1)
            if gid < 0:
                continue
            for c in np.flatnonzero((g1 == gid) | (g2 == gid)):
                mujoco.mj_contactForce(w.model, d, int(c), self._force6)
                ff[k] += self._force6[0]
