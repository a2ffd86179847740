"""Digital position servos (Futaba S9152, DS 8811, SES640) as a batched, discrete-time model.

What a hobby digital servo does, and how each part is modelled:

- **Position controller at ~300 Hz** (the servo's own microcontroller; paper, section V). Every
  control period the servo reads its potentiometer and sets the motor duty
  ``u = clip(Kp * e - Kd * qdot, -1, 1)``, ``e = target - position`` minus a dead band.
  ``Kp = 1 / full_duty_error``: the error at which the servo drives full duty (a few degrees on
  digital servos, which is what makes them stiff). ``Kd = Kp * derivative_time``. The duty is
  held (zero-order hold) until the next control tick; MuJoCo steps ``nstep`` times in between.
- **Torque limit**: motor torque ``u * stall_torque`` (datasheet stall torque). The actuator's
  force range in the MuJoCo model (sim/model.py) states the same limit as physics, so that no
  control written by anything else can exceed the motor either; with the duty clipped to
  [-1, 1] it never binds here. The joint *range* is not a servo matter: the joint agents clip
  their targets to it (agents/joint.py), the MuJoCo joint stop limits the motion.
- **Speed limit from back-EMF**: a DC motor's torque falls linearly with speed,
  ``tau = stall * (u - qdot / no_load_speed)``. The ``- stall / no_load_speed * qdot`` part is a
  viscous term that exists continuously (it is electrical, not part of the digital loop), so it
  is the joint's damping in the MuJoCo model, integrated implicitly and stable at any stiffness.
  At full duty the joint therefore saturates at the datasheet no-load speed; under load slower.
  When a servo is relaxed the H-bridge is open: no drive torque and no back-EMF braking, so the
  damping of relaxed joints is set to zero (only gear friction remains).
- **Backlash** (optional, per servo type): the gear play is a play operator between the output
  shaft and the controller's position: within +-backlash/2 the output moves without the
  controller noticing, so the output can wobble freely by the play.
- **Duty reported** as Jupp's microcontrollers estimate it from the potentiometer signal: the
  held duty ``u`` in -1..1 (noise is added by the sensor model).

All servos of all robots in a world are one :class:`ServoBank`: one numpy expression per control
tick, no Python loop over joints, no allocation per tick (buffers preallocated, ``out=``).
Servo types with different control rates form groups, each updated on its own period.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from framework.ufuncs import clip_ufunc
from sim.model import BuiltWorld


@dataclass
class _Group:
    """Servos sharing one control period (in physics steps)."""

    period_steps: int
    idx: np.ndarray  # indices into the bank's arrays


class ServoBank:
    """Every servo of a built world, in the order robot 0's joints, robot 1's joints, ...

    ``offsets[r]`` is where robot r's joints start; :class:`sim.backend.MujocoBackend` views its
    slice of ``target``, ``relaxed`` and ``duty``.
    """

    def __init__(self, built: BuiltWorld):
        model = built.model
        self.model = model
        rate = built.physics.rate
        qadr, dadr, act, stall, kp, kd, dead, play, emf, period = ([] for _ in range(10))
        self.offsets: list[int] = []
        for lay in built.robots:
            self.offsets.append(len(qadr))
            for i, jname in enumerate(lay.joint_names):
                st = lay.section.servo_types[lay.servo_types[i]]
                qadr.append(lay.qpos_adr[i])
                dadr.append(lay.dof_adr[i])
                act.append(lay.actuator_ids[i])
                stall.append(st.stall_torque)
                kp.append(1.0 / st.full_duty_error)
                kd.append(st.derivative_time / st.full_duty_error)
                dead.append(st.deadband)
                play.append(st.backlash / 2)
                emf.append(st.stall_torque / st.no_load_speed)
                steps = rate / st.control_rate
                if abs(steps - round(steps)) > 1e-6 or round(steps) < 1:
                    raise ValueError(
                        f"servo type {lay.servo_types[i]!r} of joint {jname!r}: control rate "
                        f"{st.control_rate:g} Hz must divide the physics rate {rate:g} Hz "
                        "(run.physics.rate) into whole steps"
                    )
                period.append(round(steps))
        self.n = len(qadr)
        self.qpos_adr = np.array(qadr, np.int64)
        self.dof_adr = np.array(dadr, np.int64)
        self.act_id = np.array(act, np.int64)
        self.stall_nominal = np.array(stall)
        self.stall = self.stall_nominal.copy()  # a weak-servo fault scales it (sim/faults.py)
        self.kp = np.array(kp)
        self.kd = np.array(kd)
        self.deadband = np.array(dead)
        self.half_play = np.array(play)
        self.back_emf = np.array(emf)
        self.has_play = bool(np.any(self.half_play > 0))
        self.has_deadband = bool(np.any(self.deadband > 0))
        self.any_relaxed = False
        # actuators of one world are usually 0..n-1 in order: write ctrl through a slice view
        first = int(self.act_id[0]) if len(act) else 0
        contiguous = len(act) > 0 and np.array_equal(
            self.act_id, np.arange(first, first + len(act)))
        self._ctrl_slice = slice(first, first + len(act)) if contiguous else None
        period_a = np.array(period, np.int64)
        self.groups = [_Group(int(p), np.flatnonzero(period_a == p)) for p in np.unique(period_a)]
        self.single_group = len(self.groups) == 1
        self.target = np.zeros(self.n)
        self.relaxed = np.zeros(self.n, dtype=bool)
        # injected faults (sim/faults.py): relaxed = what the backend asked for | limp; a
        # stuck servo's target is its position at the fault's onset
        self.requested = np.zeros(self.n, dtype=bool)
        self.limp = np.zeros(self.n, dtype=bool)
        self.stuck = np.zeros(self.n, dtype=bool)
        self.stuck_pos = np.zeros(self.n)
        self.duty = np.zeros(self.n)
        self.motor_pos = np.zeros(self.n)  # controller-side position (differs by the play)
        self._q = np.zeros(self.n)
        self._tmp = np.zeros(self.n)
        self._one = np.ones(self.n)
        self._neg_one = -self._one
        self._neg_deadband = -self.deadband
        # stacked operands, so that one ufunc call does what two would on n-vectors:
        # (q - play/2, q + play/2) from one take of q twice, and (kp e, -kd v) from one
        # multiply; a + (-b) is a - b exactly, so the results are the same bits
        n = self.n
        self._qpos_adr2 = np.concatenate([self.qpos_adr, self.qpos_adr])
        self._play_pm = np.concatenate([-self.half_play, self.half_play])
        self._qq = np.zeros(2 * n)
        self._qq_lo, self._qq_hi = self._qq[:n], self._qq[n:]
        self._gains = np.concatenate([self.kp, -self.kd])
        self._ev = np.zeros(2 * n)
        self._ev_e, self._ev_v = self._ev[:n], self._ev[n:]
        self._ev2 = np.zeros(2 * n)
        self._ev2_p, self._ev2_d = self._ev2[:n], self._ev2[n:]
        self._data: mujoco.MjData | None = None
        self._qpos = self._qvel = self._ctrl = np.zeros(0)
        self._fast = None

    def _bind(self, data: mujoco.MjData) -> None:
        """Keep views of ``data``'s arrays: each ``data.qpos`` access builds a new array object."""
        self._data = data
        self._qpos, self._qvel = data.qpos, data.qvel
        self._ctrl = data.ctrl[self._ctrl_slice] if self._ctrl_slice is not None else data.ctrl
        self._fast = (self._make_fast() if self.has_play and self.has_deadband
                      and self.single_group and self._ctrl_slice is not None else None)

    def _make_fast(self):
        """``update`` for the usual bank (play, dead band, one control rate, ctrl as a slice)
        while no servo is relaxed: the same ufunc calls in the same order, with every operand
        bound once here instead of looked up as an attribute at 300 Hz."""
        take_v, take_q = self._qvel.take, self._qpos.take
        dof_adr, qadr2, play_pm, qq = self.dof_adr, self._qpos_adr2, self._play_pm, self._qq
        motor, lo, hi, target, e = self.motor_pos, self._qq_lo, self._qq_hi, self.target, self._ev_e
        ev_v, tmp, ndb, db = self._ev_v, self._tmp, self._neg_deadband, self.deadband
        gains, ev, ev2, ev2_p, ev2_d = self._gains, self._ev, self._ev2, self._ev2_p, self._ev2_d
        duty, neg_one, one = self.duty, self._neg_one, self._one
        stall, ctrl = self.stall, self._ctrl
        add, sub, mul, clip = np.add, np.subtract, np.multiply, clip_ufunc

        def fast() -> None:
            take_v(dof_adr, out=ev_v)
            take_q(qadr2, out=qq)
            add(qq, play_pm, qq)
            clip(motor, lo, hi, motor)
            sub(target, motor, e)
            clip(e, ndb, db, tmp)
            sub(e, tmp, e)
            mul(gains, ev, ev2)  # (kp e, -kd v)
            add(ev2_p, ev2_d, tmp)  # kp e - kd v
            clip(tmp, neg_one, one, duty)
            mul(duty, stall, ctrl)

        return fast

    def reset(self, data: mujoco.MjData, targets: np.ndarray) -> None:
        """Targets = given pose, duty 0, all servos powered; back-EMF damping restored."""
        self.target[...] = targets
        self.relaxed[...] = False
        self.requested[...] = False
        self.limp[...] = False
        self.stuck[...] = False
        self.stall[...] = self.stall_nominal
        self.duty[...] = 0.0
        data.qpos.take(self.qpos_adr, out=self.motor_pos)
        self.model.dof_damping[self.dof_adr] = self.back_emf
        self.any_relaxed = False

    def apply_relaxed(self) -> None:
        """Propagate ``relaxed`` to the model: no back-EMF braking on an open H-bridge."""
        self.model.dof_damping[self.dof_adr] = np.where(self.relaxed, 0.0, self.back_emf)
        self.any_relaxed = bool(self.relaxed.any())

    def next_update(self, step: int) -> int:
        """The first physics step >= ``step`` at which some servo group runs its controller."""
        return min(-(-step // g.period_steps) * g.period_steps for g in self.groups)

    def fast_update(self, data: mujoco.MjData) -> Callable[[], None] | None:
        """:meth:`update` as a call without arguments, valid while no servo's relaxed state
        changes (the stepping loop of one ``advance_to``), or None where only the general
        :meth:`update` applies (a servo relaxed, several control rates)."""
        if data is not self._data:
            self._bind(data)
        return self._fast if not self.any_relaxed else None

    def update(self, data: mujoco.MjData, step: int) -> None:
        """Run the controllers due at physics step ``step`` and write the held torques."""
        if data is not self._data:
            self._bind(data)
        if self._fast is not None and not self.any_relaxed:
            self._fast()
            return
        e, tmp = self._ev_e, self._tmp
        self._qvel.take(self.dof_adr, out=self._ev_v)
        if self.has_play:
            # play operator: the controller's position follows the output only beyond the play
            # (clip = max with the lower bound, then min with the upper one)
            qq = self._qq
            self._qpos.take(self._qpos_adr2, out=qq)
            np.add(qq, self._play_pm, qq)
            clip_ufunc(self.motor_pos, self._qq_lo, self._qq_hi, self.motor_pos)
            np.subtract(self.target, self.motor_pos, e)
        else:
            self._qpos.take(self.qpos_adr, out=self._q)
            np.subtract(self.target, self._q, e)
        if self.has_deadband:
            # no reaction to errors smaller than the band: e - clip(e, -band, band) is
            # sign(e) (|e| - band) outside it, bit for bit (rounding is symmetric), and 0 inside
            clip_ufunc(e, self._neg_deadband, self.deadband, tmp)
            np.subtract(e, tmp, e)
        np.multiply(self._gains, self._ev, self._ev2)  # (kp e, -kd v)
        np.add(self._ev2_p, self._ev2_d, tmp)  # kp e - kd v
        duty = self.duty
        whole = self.single_group and not self.any_relaxed
        clip_ufunc(tmp, self._neg_one, self._one, out=duty if whole else tmp)
        if not whole:
            if self.any_relaxed:
                tmp[self.relaxed] = 0.0
            if self.single_group:
                duty[...] = tmp
            else:
                for g in self.groups:
                    if step % g.period_steps == 0:
                        duty[g.idx] = tmp[g.idx]
        if self._ctrl_slice is not None:
            np.multiply(duty, self.stall, self._ctrl)
        else:
            np.multiply(duty, self.stall, tmp)
            self._ctrl[self.act_id] = tmp
