"""Unit tests of the recording's mechanisms: column blocks, detail strides, layers, names."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import rerun as rr
from inspect_kinds import JOINTS, write_composition
from inspect_rrd import read_recording

from framework import KinematicBackend
from framework.composition import load_composition
from framework.recording import Recorder
from framework.recording.buffers import ScalarBlock
from framework.recording.detail import Detail, policy
from framework.recording.layout import AgentInfo, _components, layer_of, layers
from framework.recording.paths import cost_path, t_ns
from framework.runtime import Runtime


def test_t_ns_is_exact_and_rounds_half_up():
    assert t_ns(Fraction(1, 180)) == 5_555_556
    assert t_ns(Fraction(12, 1000)) == 12_000_000
    assert t_ns(Fraction(1, 2_000_000_000)) == 1  # half a nanosecond rounds up
    assert t_ns(0.024) == 24_000_000


def test_block_flushes_when_full_and_shares_columns(tmp_path):
    path = tmp_path / "b.rrd"
    rec = rr.RecordingStream("jupp_test_block")
    rec.save(str(path))
    block = ScalarBlock(capacity=4)
    a = block.add("a", ["x", "y"])
    block.add("a_alias", ["x", "y"], share=a)
    block.add("b", ["z"])
    assert block.width == 3
    block.finalize()
    with pytest.raises(RuntimeError):
        block.add("c", ["w"])
    for k in range(10):
        row = block.row(k * 10)
        row[:] = (k, -k, 2 * k)
        if block.full:
            block.flush(rec)
    block.flush(rec)
    rec.flush()
    rec.disconnect()
    assert block.rows_sent == 10
    data = read_recording(path)
    ts, vals = data["a"]["Scalars:scalars"]
    assert list(ts) == [k * 10 for k in range(10)]
    assert vals == [[float(k), float(-k)] for k in range(10)]
    assert data["a_alias"]["Scalars:scalars"][1] == vals
    assert data["b"]["Scalars:scalars"][1] == [[2.0 * k] for k in range(10)]


def test_block_rejects_bad_declarations():
    with pytest.raises(ValueError):
        ScalarBlock(0)
    b = ScalarBlock(2)
    with pytest.raises(ValueError):
        b.add("empty", [])
    s = b.add("a", ["x"])
    with pytest.raises(ValueError):
        b.add("wrong", ["x", "y"], share=s)


def test_detail_strides():
    d, f = policy("default"), policy(Detail.FULL)
    assert d.agent_stride(Fraction(1, 180), "joint") == 12
    assert d.agent_stride(Fraction(12, 1000), "body part") == 3
    assert d.agent_stride(Fraction(24, 1000), "robot") == 2
    assert d.agent_stride(Fraction(1, 10), "robot") == 1  # slower than the cap: every tick
    assert d.agent_stride(Fraction(1, 15), "joint") == 1  # the compass: slower than the cap
    assert f.agent_stride(Fraction(1, 180), "joint") == 1
    assert d.world_period() == Fraction(1, 20) and f.world_period() is None
    assert d.drop_repeats and not f.drop_repeats
    with pytest.raises(ValueError, match="default, full"):
        policy("verbose")


def _info(chain, children=False):
    return AgentInfo(chain=tuple(chain), kind="k", period_s=Fraction(1, 100),
                     has_children=children)


def test_layers_are_roots_inner_nodes_and_leaves():
    robot = _info(["jupp"], True)
    trunk = _info(["jupp", "trunk"], True)
    leg = _info(["jupp", "trunk", "leg"], True)
    knee = _info(["jupp", "trunk", "leg", "knee"])
    imu = _info(["jupp", "trunk", "imu"])
    compass = _info(["jupp", "compass"])
    assert [layer_of(a) for a in (robot, trunk, leg, knee, imu, compass)] == [
        "robot", "body part", "body part", "joint", "joint", "joint"]
    grouped = layers([knee, leg, robot, trunk])
    assert list(grouped) == ["robot", "body part", "joint"]
    assert [a.name for a in grouped["body part"]] == ["leg", "trunk"]  # order given kept
    assert cost_path("body part") == "cost/body_part"


def test_series_names():
    assert _components("x", 1.0, None) == ("x",)
    assert _components("v", np.zeros(3), None) == ("v[0]", "v[1]", "v[2]")
    assert _components("m", np.zeros((2, 2)), None) == ("m[0,0]", "m[0,1]", "m[1,0]", "m[1,1]")
    assert _components("q", np.zeros(2), ["a", "b"]) == ("q[a]", "q[b]")
    assert _components("q", np.zeros((2, 2)), ["a", "b"]) == ("q[a,0]", "q[a,1]", "q[b,0]",
                                                              "q[b,1]")


def test_recorder_refuses_a_rebuilt_runtime(tmp_path):
    comp = load_composition(write_composition(tmp_path), entry_points=False)
    rt = Runtime(comp, KinematicBackend(JOINTS), on_error="raise")
    rec = rr.RecordingStream("jupp_test_reset")
    rec.save(str(tmp_path / "r.rrd"))
    Recorder(rt, rec).attach()
    rt.run(0.05)
    rt.reset(1)
    with pytest.raises(RuntimeError, match="rebuilt"):
        rt.step()
    rec.disconnect()
