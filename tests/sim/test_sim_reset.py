"""``reset(seed)`` repeats a fresh run bit for bit: ``Session.reset`` and ``Runtime.reset``.

A fresh run is compared with one that ran, was reset to another seed and ran, then was reset to
the first seed and ran again, by a hash of everything a run is made of: the physics state
(MjData qpos, qvel, act, ctrl, time), every agent's sensors and actuators, every behavior's
activation state and the event log of every runtime. State that survives a reset (the sensor
frame's pre-reset readings while a signal's first sample is still in its latency, for one) shows
up as a differing part, named in the failure. Seeded, simulated time only.
"""

from __future__ import annotations

import hashlib
from typing import Any

import numpy as np
import pytest
from simtest_helpers import ROOT

from sim.session import Session


def _digest(obj: Any, h: Any) -> None:
    if isinstance(obj, np.ndarray):
        h.update(f"{obj.dtype}{obj.shape}".encode())
        if obj.dtype == object:
            h.update(repr(obj.tolist()).encode())
        else:
            h.update(np.ascontiguousarray(obj).tobytes())
    elif isinstance(obj, dict):
        for k in sorted(obj, key=str):
            h.update(str(k).encode())
            _digest(obj[k], h)
    elif isinstance(obj, (list, tuple)):
        h.update(f"[{len(obj)}".encode())
        for x in obj:
            _digest(x, h)
    elif isinstance(obj, float):
        h.update(np.float64(obj).tobytes())  # every bit, not repr's shortest decimal
    else:
        h.update(repr(obj).encode())


def state_hashes(s: Session) -> dict[str, str]:
    """Part name -> sha256 of that part of the session's state."""
    d = s.sim.world.data
    parts: dict[str, Any] = {"mj.qpos": d.qpos, "mj.qvel": d.qvel, "mj.act": d.act,
                             "mj.ctrl": d.ctrl, "mj.time": float(d.time)}
    for rt in s.all_runtimes:
        parts[f"{rt.roots}.events"] = [(e.t_s, e.level, e.source, e.text) for e in rt.events]
        for name, a in rt.agents.items():
            parts[f"{rt.roots}/{name}.sensors"] = {k: np.asarray(v) for k, v in a.sensors.items()}
            parts[f"{rt.roots}/{name}.actuators"] = {
                k: np.asarray(v) for k, v in a.actuators.items()}
        for ly in rt.layers:
            for b in ly.behaviors:
                parts[f"{rt.roots}/{ly.agent.name}/{b.name}.activation"] = (
                    b.activation_raw, b.a, b.running, b.executed)
    out = {}
    for k, v in parts.items():
        h = hashlib.sha256()
        _digest(v, h)
        out[k] = h.hexdigest()
    return out


def _differing(a: dict[str, str], b: dict[str, str]) -> list[str]:
    assert a.keys() == b.keys()
    return [k for k in a if a[k] != b[k]]


@pytest.mark.parametrize(("demo", "duration_s"), [("striker", 2.0), ("get_up", 2.5)])
def test_session_reset_repeats_a_fresh_run(demo, duration_s):
    path = ROOT / "demos" / f"{demo}.yaml"
    fresh = Session(path, seed=3)
    assert fresh.world_runtime is not None  # the world agents take part in the comparison
    fresh.run(duration_s)
    want = state_hashes(fresh)

    s = Session(path, seed=3)
    s.run(0.7 * duration_s)
    s.reset(11)  # another seed in between: nothing of it may stay either
    s.run(0.5 * duration_s)
    other = state_hashes(s)
    s.reset(3)
    s.run(duration_s)
    got = state_hashes(s)
    assert _differing(want, got) == []
    # the comparison can fail: the run with the other seed differs in physics and sensors
    assert {"mj.qpos", "mj.qvel"} <= set(_differing(want, other))


def test_runtime_reset_repeats_a_fresh_run():
    """A robot runtime alone (no world agents): Runtime.reset resets its backend's world."""
    path = ROOT / "demos" / "omni_walk.yaml"
    fresh = Session(path, seed=5)
    assert fresh.world_runtime is None
    fresh.runtimes[0].run(1.5)
    want = state_hashes(fresh)

    s = Session(path, seed=5)
    rt = s.runtimes[0]
    rt.run(1.0)
    rt.reset(6)
    rt.run(0.5)
    rt.reset(5)
    rt.run(1.5)
    assert _differing(want, state_hashes(s)) == []
