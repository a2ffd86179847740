"""The servo model (sim/servo.py) against its parameters: step response, torque and speed limits,
the discrete 300 Hz loop, dead band and backlash, relaxing.

The robot hangs on a test stand (``fixed: true``) so that a joint can be stepped without the
robot falling. The thigh yaw joint turns about a vertical axis, so gravity does not load it and
its step response is the servo's own: full duty (stall torque) while the error exceeds
``full_duty_error``, the speed rising to the no-load speed with the time constant
``tau = I / (stall / no_load_speed)`` set by the joint's inertia (links + armature) and the
back-EMF damping, then a stop within dead band + play.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from simtest_helpers import make_world, robot_section


@pytest.fixture()
def stand():
    world, (b,) = make_world([{"name": "r", "fixed": True}], ball=False)
    return world, b


def _dof(world, b, joint):
    i = b.joint_names.index(joint)
    return i, int(world.built.robots[0].qpos_adr[i]), int(world.built.robots[0].dof_adr[i])


def test_step_response_matches_servo_parameters(stand):
    world, b = stand
    sec = robot_section()
    servo = sec.servo_types["DS8811"]
    i, qa, da = _dof(world, b, "left_thigh_yaw")
    m, d = world.model, world.data
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    inertia = M[da, da]  # links below the joint + armature
    c = servo.stall_torque / servo.no_load_speed  # back-EMF damping
    v_inf = (servo.stall_torque - servo.friction) / c
    tau = inertia / c
    q = np.zeros(19)
    q[i] = 0.6
    b.write_joint_targets(q)
    t0 = world.time_s
    pos, vel, ctrl, times = [], [], [], []
    for k in range(1, 451):  # 0.5 s, every physics step
        world.advance_to(t0 + k / 900)
        pos.append(d.qpos[qa])
        vel.append(d.qvel[da])
        ctrl.append(d.ctrl[b.layout.actuator_ids[i]])
        times.append(world.time_s - t0)
    pos, vel, ctrl, times = map(np.array, (pos, vel, ctrl, times))
    # speed limit: the no-load speed of the datasheet (minus gear friction), not exceeded
    assert vel.max() == pytest.approx(v_inf, rel=0.05)
    assert vel.max() <= servo.no_load_speed * 1.001
    # torque limit: full duty gives the stall torque while far from the target
    assert np.abs(ctrl).max() == pytest.approx(servo.stall_torque)
    # the saturated phase follows theta(t) = v_inf (t - tau (1 - exp(-t / tau)))
    k = int(np.searchsorted(times, 0.04))
    t = times[k] - 1 / 300  # the first servo tick after the write is up to 3.3 ms later
    predicted = v_inf * (t - tau * (1 - math.exp(-t / tau)))
    assert pos[k] == pytest.approx(predicted, rel=0.12)
    # rise: 90 % of the step in about 0.54 / v_inf (+ tau + one control period)
    t90 = times[np.argmax(pos >= 0.9 * 0.6)]
    assert t90 == pytest.approx(0.54 / v_inf + tau + 1 / 300, rel=0.15)
    # settles within dead band + half the play (+ friction / stiffness)
    stiffness = servo.stall_torque / servo.full_duty_error
    allowed = servo.deadband + servo.backlash / 2 + servo.friction / stiffness + math.radians(0.05)
    assert abs(pos[-1] - 0.6) < allowed
    assert abs(vel[-1]) < 0.05


def test_control_loop_is_discrete_at_300_hz(stand):
    world, b = stand
    i, _, _ = _dof(world, b, "left_knee")
    q = np.zeros(19)
    q[i] = -0.8
    b.write_joint_targets(q)
    act = b.layout.actuator_ids[i]
    ctrl, steps = [], []
    for _ in range(90):
        world.advance_to(world.time_s + 1 / 900)
        ctrl.append(world.data.ctrl[act])
        steps.append(world.step)
    ctrl = np.array(ctrl)
    changes = [s for s, c0, c1 in zip(steps[1:], ctrl[:-1], ctrl[1:], strict=True) if c0 != c1]
    assert changes, "the servo never updated"
    assert all(s % 3 == 0 for s in changes)  # only on 300 Hz ticks (900 Hz physics)


def test_torque_never_exceeds_stall_and_duty_is_reported(stand):
    world, b = stand
    q = np.zeros(19)
    q[:] = np.clip(2.0, b.joint_min, b.joint_max)  # far targets everywhere: saturate
    b.write_joint_targets(q)
    stall = np.array([robot_section().servo_types[s].stall_torque for s in b.layout.servo_types])
    for _ in range(20):
        world.advance_to(world.time_s + 1 / 300)
        assert np.all(np.abs(world.data.ctrl[b.layout.actuator_ids]) <= stall + 1e-12)
    assert np.all(np.abs(b.duty) <= 1.0)
    f = b.read()
    assert np.all(np.abs(f.joint_duty) <= 1.0)
    assert f.joint_duty[b.joint_names.index("left_hip_pitch")] == pytest.approx(1.0, abs=0.2)


def test_dead_band_and_backlash(stand):
    world, b = stand
    sv = world.servos
    i, qa, _ = _dof(world, b, "left_thigh_yaw")
    servo = robot_section().servo_types["DS8811"]
    d = world.data
    inside = servo.deadband + servo.backlash / 2 - math.radians(0.02)
    d.qpos[qa] = inside  # output moved within play + dead band: the controller does not react
    sv.update(d, 0)
    assert sv.duty[i] == 0.0
    d.qpos[qa] = inside + math.radians(0.5)  # beyond: it pushes back (negative duty)
    sv.update(d, 3)
    assert sv.duty[i] < 0.0
    # the play operator: after being dragged to +0.5 deg the controller side lags by half the play
    assert sv.motor_pos[i] == pytest.approx(d.qpos[qa] - servo.backlash / 2)


def test_relaxed_joint_has_no_torque_and_falls(stand):
    world, b = stand
    i, qa, da = _dof(world, b, "left_elbow")
    q = np.zeros(19)
    q[i] = 1.4  # forearm raised forward, held against gravity
    b.write_joint_targets(q)
    world.advance_to(world.time_s + 1.0)
    assert world.data.qpos[qa] == pytest.approx(1.4, abs=0.05)
    mask = np.zeros(19, dtype=bool)
    mask[i] = True
    b.set_relaxed(mask)
    world.advance_to(world.time_s + 1.0)
    assert world.data.ctrl[b.layout.actuator_ids[i]] == 0.0
    assert world.model.dof_damping[da] == 0.0  # no back-EMF braking on an open H-bridge
    assert world.data.qpos[qa] < 0.3  # the forearm swung down
    b.set_relaxed(np.zeros(19, dtype=bool))
    world.advance_to(world.time_s + 1.0)
    assert world.data.qpos[qa] == pytest.approx(1.4, abs=0.05)  # powered again: back on target


def test_bound_update_equals_the_general_update():
    # Jupp's bank (play, dead band, one rate) runs a pre-bound copy of the controller while
    # nothing is relaxed; the general code path must give the same bits, relaxing included
    worlds = [make_world(ball=False)[0] for _ in range(2)]
    assert worlds[0].servos._fast is not None
    worlds[1].servos._make_fast = lambda: None  # type: ignore[method-assign]
    worlds[1].servos._fast = None
    rng = np.random.default_rng(3)
    for k in range(1, 300):
        if k % 30 == 1:
            target = rng.normal(0.0, 0.3, worlds[0].servos.n)
            relaxed = rng.random(worlds[0].servos.n) < (0.2 if k > 150 else 0.0)
            for w in worlds:
                w.servos.target[:] = target
                w.servos.relaxed[:] = relaxed
                w.servos.apply_relaxed()
        for w in worlds:
            w.advance_to(k / 300)
        assert np.array_equal(worlds[0].data.ctrl, worlds[1].data.ctrl), k
        assert np.array_equal(worlds[0].data.qpos, worlds[1].data.qpos), k
    assert worlds[0].servos.any_relaxed
