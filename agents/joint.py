"""The ``joint`` agent kind: Jupp's joint layer, all joints of a robot in one batched group.

On Jupp, the main computer sends servo targets every 12 ms; the HCS12 microcontrollers
"generate intermediate targets at 180 Hz. This yields smooth joint movements" (paper, IV). The
joint agents are those microcontrollers' part of the hierarchy: one agent per joint, ticking
at 180 Hz, batched into one :class:`framework.AgentGroup` so that all joints of the robot tick in
one numpy call.

Per tick (act phase, :meth:`Joints.actuate`):

1. **New target segment.** The body-part parent writes ``joint_target`` (per-child actuator, see
   agents/limb.py) on its own ticks ``t_k = k * P`` (P = 12 ms). When the parent has ticked since
   our last tick, a new interpolation segment starts from the joint's current output.
2. **Interpolation.** The output moves linearly from the segment start to the new target so that
   it arrives one joint tick before the next parent target is due:
   ``alpha = min(1, (t - t_k + dt) / P)`` -- the first 180 Hz tick after a new target already makes
   one step, as the microcontroller does when a target arrives between its ticks.
3. **Limits.** Speed: the step per tick is clipped to ``max_speed * dt`` (default: the servo's
   no-load speed from the robot file, via the backend's ``joint_limits()``). Range: clipped to the
   joint's limits.
4. **Relax.** A joint is relaxed (servo torque off) when the parent's optional per-child
   actuator ``joint_relax`` (bool) or this layer's ``relax`` actuator says so; the backend is only
   told when the mask changes.
5. **Write** all targets to the backend in its joint order (``write_joint_targets``).

Monitoring (sense phase, :meth:`Joints.sense`): per joint the measured position, velocity (finite
difference of the measurement), the target sent, the tracking error (target - position), the
measured motor duty, and a ``saturated`` flag (|duty| >= ``saturation_duty`` for longer than
``monitor_time_s``). A saturated servo, a tracking error above ``max_error_rad`` for longer than
``monitor_time_s`` and a non-finite measurement are logged as warning events once per episode,
never propagated: a non-finite reading holds the previous value. Per joint ``valid`` and
``age_s`` report the measurement's checks (agents/health.py: non-finite, stale, frozen,
implausible step; params ``max_age_s``, ``frozen_s``, ``max_step_rad``).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from agents.health import RowsHealth
from agents.limb import JOINT_TARGET
from framework import (
    Actuator,
    AgentGroup,
    AgentParams,
    Read,
    Sensor,
    ValueSpec,
    register_agent_kind,
)
from framework.params import unit
from framework.ufuncs import clip_ufunc, count_nonzero

RELAX = "joint_relax"  # optional per-child bool actuator of the body-part parent


class _JointBus:
    """The full target and relax vectors of one backend, shared by all joint groups of a build.

    The backend takes whole vectors (``write_joint_targets``, ``set_relaxed``) while joints of
    different rates form different groups (joints of one rate form one group whatever their
    depth, framework/build.py). Each group updates only its own entries here and writes the
    shared vectors, so one group's write never resets another group's joints to stale values.
    One bus per run: ``Runtime.resource`` (a rebuild starts a new one).
    """

    def __init__(self, backend):
        n = len(backend.joint_names)
        self.targets = np.zeros(n)
        self.targets[...] = backend.joint_targets()  # the servos' current targets
        self.relax = np.zeros(n, dtype=bool)


def _bus(group: AgentGroup) -> _JointBus:
    """The bus of this group's backend for the current run."""
    return group.runtime.resource(_JointBus, lambda: _JointBus(group.backend))


def _decl_paths(agents, path=("agents",)) -> dict[str, tuple]:
    """Agent name -> key path of its YAML declaration (names are unique in the tree)."""
    out: dict[str, tuple] = {}
    for name, decl in agents.items():
        p = (*path, name)
        out[name] = p
        out.update(_decl_paths(decl.children, (*p, "children")))
    return out


class JointParams(AgentParams):
    """Per joint: the backend joint it drives, optional overrides of the limits."""

    joint: str = Field(description="the backend joint this agent drives, e.g. left_knee")
    min_rad: float | None = Field(
        None, ge=-math.pi, le=math.pi,
        description="lower position limit; default: the robot file's joint range")
    max_rad: float | None = Field(
        None, ge=-math.pi, le=math.pi,
        description="upper position limit; default: the robot file's joint range")
    max_speed_rad_s: float | None = Field(
        None, gt=0.0, le=100.0, **unit("rad/s"),
        description="speed limit of the interpolated target; default: the servo's no-load speed")
    max_error_rad: float = Field(
        0.25, gt=0.0, le=math.pi,
        description="a tracking error beyond this is logged as a fault (chosen)")
    saturation_duty: float = Field(
        0.95, gt=0.0, le=1.0, **unit("1"),
        description="|duty| at or above this counts as saturated (chosen)")
    monitor_time_s: float = Field(
        0.25, gt=0.0, le=60.0,
        description="how long a tracking or saturation fault must last before it is logged")
    # measurement checks (agents/health.py), chosen for the 180 Hz boards: a sample older than
    # max_age_s (6 ms latency + a 5.6 ms period + margin) is stale; position and duty
    # bit-identical for frozen_s (18 samples; the duty estimate is noisy) is frozen; a position
    # step above max_step_rad per sample (walking: 0.04 rad) is implausible
    max_age_s: float = Field(
        0.03, gt=0.0, le=10.0,
        description="a measurement older than this is stale (6 ms latency + a 5.6 ms period + "
                    "margin)")
    frozen_s: float = Field(
        0.1, gt=0.0, le=60.0,
        description="position and duty bit-identical this long is a frozen sensor (18 samples)")
    max_step_rad: float = Field(
        0.15, gt=0.0, le=2 * math.pi,
        description="a position step above this per sample is implausible (walking: 0.04 rad)")


@register_agent_kind("joint")
class Joints(AgentGroup):
    """All joint agents of one rate: interpolation, limits, relax, monitoring."""

    Params = JointParams
    sensors_spec: ClassVar[dict] = {
        "pos_rad": Sensor(unit="rad", doc="measured joint position (potentiometer)"),
        "vel_rad_s": Sensor(unit="rad/s", doc="finite difference of the measured position"),
        "target_rad": Sensor(unit="rad", doc="servo target sent at this tick"),
        "error_rad": Sensor(unit="rad", doc="target - measured position"),
        "duty": Sensor(unit="1", doc="measured motor duty, -1..1"),
        "saturated": Sensor(dtype="bool", doc="|duty| above saturation_duty for monitor_time_s"),
        "valid": Sensor(dtype="bool", initial=True, doc="the measurement passes its checks"),
        "age_s": Sensor(unit="s", doc="age of the latest measurement"),
    }
    actuators_spec: ClassVar[dict] = {
        "relax": Actuator(dtype="bool", doc="True: this joint's servo is unpowered"),
    }
    config_reads: ClassVar[dict] = {
        JOINT_TARGET: ValueSpec(unit="rad"),
        RELAX: Read(dtype="bool", optional=True),  # gives this joint a row if the parent has it
    }

    def _check_joint_names(self, names) -> None:
        """A ``joint:`` the backend lacks is a composition error: file, line, closest name.

        (sim's composition check reports it at load already; this covers other backends.)"""
        from framework.errors import ConfigError, closest

        bad = [(m, p.joint) for m, p in zip(self.members, self.member_params, strict=True)
               if p.joint not in names]
        if not bad:
            return
        comp = self.runtime.composition
        paths = _decl_paths(comp.agents)
        listing = ", ".join(names)
        raise ConfigError([
            comp.source.issue((*paths.get(m.name, ("agents",)), "params", "joint"),
                              f"a joint of the backend ({listing})" if closest(j, names) is None
                              else "a joint of the backend", repr(j),
                              suggestion=closest(j, names))
            for m, j in bad])

    def setup(self) -> None:
        """Once before t = 0: backend indices, limits, parent timing, initial output."""
        names = self.backend.joint_names
        self._check_joint_names(names)
        n = self.n
        self.idx = np.array([names.index(p.joint) for p in self.member_params], np.int64)
        lo, hi, vmax = self.backend.joint_limits()
        self.q_min = np.array([p.min_rad if p.min_rad is not None else lo[i]
                               for p, i in zip(self.member_params, self.idx, strict=True)])
        self.q_max = np.array([p.max_rad if p.max_rad is not None else hi[i]
                               for p, i in zip(self.member_params, self.idx, strict=True)])
        self.v_max = np.array([p.max_speed_rad_s if p.max_speed_rad_s is not None else vmax[i]
                               for p, i in zip(self.member_params, self.idx, strict=True)])
        self.step_max = self.v_max * self.dt
        self._neg_step_max = -self.step_max
        self.max_error = np.array([p.max_error_rad for p in self.member_params])
        self.sat_duty = np.array([p.saturation_duty for p in self.member_params])
        self.monitor_ticks = np.array(
            [max(1, math.ceil(p.monitor_time_s / self.dt)) for p in self.member_params])
        # parents: their periods (exact) and optional relax actuators
        self._parents: list[tuple[object, np.ndarray, np.ndarray]] = []
        by_parent: dict[int, list[int]] = {}
        for i, m in enumerate(self.members):
            by_parent.setdefault(id(m.parent), []).append(i)
        self._parent_period = np.zeros(n)
        for rows in by_parent.values():
            parent = self.members[rows[0]].parent
            self._parent_period[rows] = float(parent.period_s)
            relax_rows = parent.slots(RELAX)  # empty: this parent relaxes no joint
            if relax_rows:
                child_rows = np.array([relax_rows[self.members[i].name] for i in rows])
                self._parents.append((parent.actuators[RELAX], np.array(rows), child_rows))
        self._periods = np.unique(self._parent_period)
        self._parent_relax = [arr for arr, _, _ in self._parents]
        self._seg_index = np.full(n, -1, np.int64)  # parent tick index of the current segment
        self._seg_t = np.zeros(n)
        self._start = np.zeros(n)
        self._out = np.zeros(n)
        self._goal = np.zeros(n)
        self._tmp = np.zeros(n)
        self._alpha_n = np.zeros(n)
        self._k = np.zeros(n, np.int64)
        self._relax = np.zeros(n, dtype=bool)
        self._bus = _bus(self)
        self._bus.targets.take(self.idx, out=self._out)  # start where the servos are aimed
        self._prev_pos = self._out.copy()  # the previous measurement, when one is non-finite
        # the two fault monitors run as one 2n vector per tick (saturation rows, then tracking
        # rows): |duty| >= sat_duty, and |error| > max_error written as >= the next float above
        # max_error (the same test for every finite value), with one counter array
        self._mon_abs = np.zeros(2 * n)
        self._mon_thresh = np.concatenate(
            [self.sat_duty, np.nextafter(self.max_error, np.inf)])
        self._mon_ticks = np.concatenate([self.monitor_ticks, self.monitor_ticks])
        self._mon_count = np.zeros(2 * n, np.int64)
        self._mon_flag = np.zeros(2 * n, dtype=bool)
        self._mon_active = np.ones(2 * n, dtype=bool)
        self._all_active = True  # no joint relaxed: the mask above would change nothing
        self._counting = False  # some fault counter is > 0
        self._sat_any = False  # some `saturated` flag is set
        self._mon_abs_duty, self._mon_abs_err = self._mon_abs[:n], self._mon_abs[n:]
        self._ones = np.ones(n)  # finiteness test: one dot product (NaN/inf propagate)
        self._dt_n = np.full(n, self.dt)  # vel = dpos / dt with an array operand (same result)
        # bus entries of this group as a fixed view when they are contiguous (the usual case)
        i0 = int(self.idx[0])
        self._bus_view = (self._bus.targets[i0:i0 + n]
                          if np.array_equal(self.idx, np.arange(i0, i0 + n)) else None)
        self._logged_sat = np.zeros(n, dtype=bool)
        self._logged_err = np.zeros(n, dtype=bool)
        self._logged_nan = False
        self._first = True
        self._flag = np.zeros(n, dtype=bool)
        self._active = self._mon_active[:n]  # True = powered (relaxed joints are not monitored)
        self._relax_prev = np.zeros(n, dtype=bool)
        self._logged_sat_any = False
        self._logged_err_any = False
        self._relaxed_any = False
        # one parent period for all members (the usual case): the segment logic runs on scalars
        self._single_period = float(self._periods[0]) if len(self._periods) == 1 else None
        self._single_units = self.parent_period_units  # exact parent period (scheduler units)
        self._seg_k = -1
        self._seg_t0 = 0.0
        mp = self.member_params
        s = self.sensors
        self._health = RowsHealth(self, list(self.member_names),
                                  np.array([p.max_age_s for p in mp]),
                                  np.array([p.frozen_s for p in mp]),
                                  np.array([p.max_step_rad for p in mp]),
                                  valid=s["valid"], age_s=s["age_s"])
        # the raw measurement (positions, duties): the frame's own rows when this group has
        # every backend joint in backend order (the usual case), else gathered into _hv
        self._hv = np.zeros((2, n))
        self._frame_rows = (self.frame.joint_rows
                            if np.array_equal(self.idx, np.arange(len(names))) else None)
        self._pos, self._vel, self._duty = s["pos_rad"], s["vel_rad_s"], s["duty"]
        self._target_s, self._error = s["target_rad"], s["error_rad"]
        self._own_relax = self.actuators["relax"]
        self._saturated = s["saturated"]
        self._flag_sat, self._flag_err = self._mon_flag[:n], self._mon_flag[n:]
        self._one_i = np.ones(2 * n, np.int64)
        # a group that has every backend joint (the usual case): one gather of positions and
        # duties from the frame's (2, n) rows, and one scatter of the targets into the bus
        nb = len(names)
        perm = n == nb and np.array_equal(np.sort(self.idx), np.arange(nb))
        self._frame_flat = self.frame.joint_rows.reshape(-1) if perm else None
        self._gather2 = np.concatenate([self.idx, self.idx + nb]) if perm else None
        self._hv_flat = self._hv.reshape(-1)
        self._scatter = np.argsort(self.idx) if perm and self._bus_view is None else None
        self._sched = self.runtime.scheduler  # tick: the exact instant (a reset builds anew)
        # (positions, duties) row views of the raw measurement's rows, made once
        rows = self._frame_rows if self._frame_rows is not None else self._hv
        self._meas_rows = (rows[0], rows[1])

    # -- sense: monitoring ---------------------------------------------------------------------
    def sense(self) -> None:
        """Sense phase of every 180 Hz tick: measured state and fault monitoring."""
        hv = self._frame_rows
        if hv is None:  # the raw measurement is gathered once, into the rows the check judges
            hv = self._hv
            if self._gather2 is not None:
                self._frame_flat.take(self._gather2, out=self._hv_flat)  # type: ignore[union-attr]
            else:
                self.frame.joint_pos_rad.take(self.idx, out=hv[0])
                self.frame.joint_duty.take(self.idx, out=hv[1])
        meas, duty = self._meas_rows
        pos, vel = self._pos, self._vel
        # the health check judges the rows (valid, age_s in place) and says whether all are
        # finite
        if self._health.update(self.t, self.frame.joints_t_s, hv):
            self._logged_nan = False
            if self._first:
                pos[...] = meas
                self._first = False
            # pos still holds the previous tick's measurement: no separate copy of it is kept
            np.subtract(meas, pos, vel)
            pos[...] = meas
        else:
            finite = np.isfinite(meas)  # (a non-finite duty alone holds no position)
            if finite.all():
                self._logged_nan = False
            elif not self._logged_nan:
                bad = [self.member_names[i] for i in np.flatnonzero(~finite)]
                self.log("warning", f"non-finite joint measurement held: {bad}")
                self._logged_nan = True
            prev = self._prev_pos
            prev[...] = pos
            np.copyto(pos, meas, where=finite)
            if self._first:
                prev[...] = pos
                self._first = False
            np.subtract(pos, prev, vel)
        np.divide(vel, self._dt_n, vel)
        self._duty[...] = duty
        np.subtract(self._target_s, pos, self._error)
        self._monitor(self.sensors)

    def _monitor(self, s: dict) -> None:
        # consecutive-tick counters of each fault (reset to 0 when the fault is absent)
        mabs, flag, c = self._mon_abs, self._mon_flag, self._mon_count
        np.abs(self._duty, self._mon_abs_duty)
        np.abs(self._error, self._mon_abs_err)
        np.greater_equal(mabs, self._mon_thresh, flag)
        if not self._all_active:
            flag &= self._mon_active
        if not (self._counting or count_nonzero(flag) or self._sat_any
                or self._logged_sat_any or self._logged_err_any):
            # no fault now, no counter running, nothing flagged or logged: the counters stay
            # 0 and every flag False, which is what the general path below would compute
            return
        np.add(c, self._one_i, c)
        np.multiply(c, flag, c)
        self._counting = bool(count_nonzero(c))
        np.greater_equal(c, self._mon_ticks, flag)  # flag = fault held long enough
        sat = self._saturated
        sat[...] = self._flag_sat
        self._sat_any = bool(count_nonzero(sat))
        if not (count_nonzero(flag) or self._logged_sat_any or self._logged_err_any):
            return
        err = self._flag_err
        if self._sat_any or self._logged_sat_any:
            for i in np.flatnonzero(sat > self._logged_sat):
                self.log("warning", f"servo saturated: {self.member_names[i]} duty "
                         f"{s['duty'][i]:+.2f} for {self.monitor_ticks[i] * self.dt:.2f} s")
            self._logged_sat[...] = sat
            self._logged_sat_any = self._sat_any
        if count_nonzero(err) or self._logged_err_any:
            for i in np.flatnonzero(err > self._logged_err):
                self.log("warning", f"tracking error: {self.member_names[i]} target "
                         f"{s['target_rad'][i]:+.3f} rad, measured {s['pos_rad'][i]:+.3f} rad")
            self._logged_err[...] = err
            self._logged_err_any = bool(count_nonzero(err))

    # -- act: interpolation, limits, relax, write ---------------------------------------------
    def actuate(self) -> None:
        """Act phase of every 180 Hz tick: interpolate the 12 ms targets, limit, write."""
        # The parent's target is read where it lies (no copy) unless a non-finite entry has to
        # be replaced; alpha multiplies as an array operand (a Python-float operand costs a
        # conversion per call). On the striker demo the act took 8.9 us per tick before, 8.6
        # after (CPU, one run)
        t = self.t
        goal = self._goal
        tgt = self.config[JOINT_TARGET]
        if not math.isfinite(tgt.dot(self._ones)):
            goal[...] = tgt
            bad = ~np.isfinite(goal)
            self.log("warning", "non-finite joint target ignored: "
                     f"{[self.member_names[i] for i in np.flatnonzero(bad)]}")
            goal[bad] = self._out[bad]
            tgt = goal
        P = self._single_period
        if P is not None:
            k = self._sched.tick // self._single_units  # the parent's latest tick, exact
            if k != self._seg_k:
                self._seg_k, self._seg_t0 = k, k * P
                self._start[...] = self._out
            # alpha = min(1, (t - t_k + dt) / P); out_des = start + alpha (goal - start)
            alpha = min(1.0, (t - self._seg_t0 + self.dt) / P)
            if alpha < 1.0:
                start, alpha_n = self._start, self._alpha_n
                np.subtract(tgt, start, goal)
                alpha_n.fill(alpha)
                np.multiply(goal, alpha_n, goal)
                np.add(goal, start, goal)
                tgt = goal
        else:  # members with parents of different rates: the same per member, as arrays
            k_arr = self._k
            np.floor_divide(self.tick_units, self.member_parent_period_units, k_arr)
            new = k_arr != self._seg_index
            if new.any():
                self._seg_index[new] = k_arr[new]
                self._seg_t[new] = k_arr[new] * self._parent_period[new]
                self._start[new] = self._out[new]
            alpha_arr = self._tmp
            np.subtract(t + self.dt, self._seg_t, alpha_arr)
            alpha_arr /= self._parent_period
            np.minimum(alpha_arr, 1.0, alpha_arr)
            np.subtract(tgt, self._start, goal)
            goal *= alpha_arr
            goal += self._start
            tgt = goal
        # speed limit per tick, then range: the only clip of the range on the way to the
        # servo (the backend takes targets as they are; the MuJoCo joint stop is physics)
        out = self._out
        np.subtract(tgt, out, goal)
        clip_ufunc(goal, self._neg_step_max, self.step_max, goal)
        np.add(out, goal, out)
        clip_ufunc(out, self.q_min, self.q_max, out)
        # relaxed joints follow their measured position (no jump when powered again)
        bus = self._bus
        own = self._own_relax
        relax_now = self._relaxed_any or count_nonzero(own)
        if not relax_now:
            for arr in self._parent_relax:
                if count_nonzero(arr):
                    relax_now = True
                    break
        if relax_now:
            # (nothing relaxed now or before: the block below would only recompute "none")
            relax = self._relax
            relax[...] = own
            for arr, rows, child_rows in self._parents:
                relax[rows] |= arr[child_rows]
            any_relaxed = bool(relax.any())
            if any_relaxed:
                np.copyto(self._out, self.sensors["pos_rad"], where=relax)
            if (any_relaxed or self._relaxed_any) and (relax != self._relax_prev).any():
                bus.relax[self.idx] = relax
                self.backend.set_relaxed(bus.relax)
                self._relax_prev[...] = relax
                np.logical_not(relax, self._active)
                self._mon_active[self.n:] = self._active
                self._all_active = not any_relaxed
            self._relaxed_any = any_relaxed
        self._target_s[...] = out
        if self._bus_view is not None:
            self._bus_view[...] = out
        elif self._scatter is not None:  # bus.targets[idx] = out, as one gather
            out.take(self._scatter, out=bus.targets)
        else:
            bus.targets[self.idx] = out
        self.backend.write_joint_targets(bus.targets)
