"""Nothing recorded is lost: blocks that fill mid-run, the tail at the end, a reset, a failure.

The recorder buffers rows in blocks and sends a block when it is full; what is buffered when
the run stops is sent by ``detach``. These tests read the .rrd back and compare it with the
framework's own snapshots (``LayerView.record()`` at every instant, taken by an observer
registered before the recorder), for runs that end in each way a run can end: normally after
several full blocks, by a ``Runtime.reset`` (the recorder refuses the rebuilt runtime, and
sends what it holds before it says so), and by an exception out of ``Runtime.run`` (the caller
detaches in ``finally``).
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from inspect_kinds import JOINTS, write_composition
from inspect_rrd import at, read_recording

from framework import KinematicBackend
from framework.composition import load_composition
from framework.recording import Recorder, close_recording, open_recording
from framework.recording.paths import t_ns
from framework.runtime import Runtime

ROBOT = "agents/bot/sensors/time"  # clock_s of the robot layer: its own tick time
LIMB = "agents/bot/limb_a/actuators/angle"
JOINT = "agents/bot/limb_b/ti_joints/pos_rad"


class _FailingBackend(KinematicBackend):
    """Kinematics that break down at ``fail_s`` (as diverged physics would)."""

    def __init__(self, joints: tuple[str, ...], fail_s: float) -> None:
        super().__init__(joints)
        self.fail_s = fail_s

    def advance_to(self, t_s: float) -> None:
        if t_s >= self.fail_s:
            raise FloatingPointError(f"the backend failed at t={t_s:.3f} s")
        super().advance_to(t_s)


def _start(tmp_path: Path, backend: KinematicBackend, detail: str = "full") -> tuple:
    comp = load_composition(write_composition(tmp_path), entry_points=False)
    rt = Runtime(comp, backend, on_error="raise")
    snaps: dict[tuple[str, int], dict] = {}
    ups = rt.scheduler.units_per_s

    def keep(inst) -> None:
        tn = t_ns(Fraction(inst.tick, ups))
        for v in inst.layers:
            snaps[(v.path, tn)] = v.record()

    rt.add_observer(keep)
    rec = rr.RecordingStream("jupp_test_tail")
    recorder = Recorder(rt, rec, detail=detail)
    path = tmp_path / f"tail_{detail}.rrd"
    open_recording(rec, recorder.blueprint, rrd=path)
    recorder.attach()
    return rt, rec, recorder, snaps, path


def _check_every_tick(rec: dict, snaps: dict) -> dict[str, int]:
    """Every snapshot of three layers is in the file at its time with its values; returns the
    last time (ns) of each entity."""
    last = {}
    for entity, layer, pick in (
        (ROBOT, "bot", lambda s: [float(s["sensors"]["clock_s"])]),
        (LIMB, "bot/limb_a", lambda s: [float(x) for x in s["actuators"]["angle"]]),
        (JOINT, "ti_joint_group", lambda s: [float(x) for x in s["sensors"]["pos_rad"][3:]]),
    ):
        series = rec[entity]["Scalars:scalars"]
        times = sorted(tn for (p, tn) in snaps if p == layer)
        assert [int(t) for t in series[0]] == times, entity  # every tick, none twice
        for tn in times:
            assert at(series, tn) == pick(snaps[(layer, tn)]), (entity, tn)
        last[entity] = times[-1]
    return last


def test_blocks_filled_mid_run_and_the_tail_are_all_in_the_file(tmp_path):
    rt, rec, recorder, snaps, path = _start(tmp_path, KinematicBackend(JOINTS))
    rt.run(20.0)
    assert recorder.rows_logged() > 0 and recorder._units[0].block.rows_sent > 0  # a block
    rt.run(3.01)  # full blocks of 20 s went out during the run, the rest is the tail
    recorder.detach()
    close_recording(rec)
    last = _check_every_tick(read_recording(path), snaps)
    assert last[ROBOT] == t_ns(Fraction(24 * 958, 1000))  # 22.992 s: the robot's last tick


def test_a_reset_sends_what_was_recorded_before_it(tmp_path):
    rt, rec, _, snaps, path = _start(tmp_path, KinematicBackend(JOINTS), "default")
    rt.run(0.5)
    rt.reset(1)
    with pytest.raises(RuntimeError, match="rebuilt"):
        rt.step()
    close_recording(rec)  # no detach: the refusal itself sent what the recorder held
    got = read_recording(path)
    # default detail: the robot layer's every 2nd tick, the limbs' every 3rd; the last sampled
    # tick of each before the reset (0.48 s, 0.468 s) is in the file with the value it had
    for entity, layer, tick in ((ROBOT, "bot", Fraction(48 * 10, 1000)),
                                (LIMB, "bot/limb_a", Fraction(36 * 13, 1000))):
        series = got[entity]["Scalars:scalars"]
        assert int(series[0][-1]) == t_ns(tick), entity
        snap = snaps[(layer, t_ns(tick))]
        want = ([float(snap["sensors"]["clock_s"])] if layer == "bot"
                else [float(x) for x in snap["actuators"]["angle"]])
        assert series[1][-1] == want, entity


def test_a_run_that_fails_keeps_every_instant_before_the_failure(tmp_path):
    rt, rec, recorder, snaps, path = _start(tmp_path, _FailingBackend(JOINTS, fail_s=0.7))
    try:
        with pytest.raises(FloatingPointError):
            rt.run(2.0)
    finally:
        recorder.detach()
        close_recording(rec)
    got = read_recording(path)
    last = _check_every_tick(got, snaps)
    # the joint group's last instant before 0.7 s: tick 125 of 180 Hz (0.6944 s)
    assert last[JOINT] == t_ns(Fraction(125, 180))
    assert np.all(np.asarray(got["log"]["TextLog:text"][0]) < t_ns(Fraction(7, 10)))
