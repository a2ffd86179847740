"""Record a short run, read the .rrd back, compare with the framework's own snapshots.

The run uses the small three-layer hierarchy of ``inspect_kinds`` on a KinematicBackend (no
physics), so it is fast and fully deterministic. A second observer, registered before the
recorder, keeps ``LayerView.record()`` copies of every layer at every instant: those snapshots
are the reference the file must reproduce at the same simulated times.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
import rerun as rr
from inspect_kinds import JOINTS, write_composition
from inspect_rrd import at, blueprint_strings, latest_at, read_recording

from framework import KinematicBackend
from framework.composition import load_composition
from framework.recording import Recorder, close_recording, open_recording
from framework.recording.paths import t_ns
from framework.runtime import Runtime

DURATION_S = 1.2
MEMBER_PATH = {
    "ja1": "bot/limb_a/ja1", "ja2": "bot/limb_a/ja2", "ja3": "bot/limb_a/ja3",
    "jb1": "bot/limb_b/jb1", "jb2": "bot/limb_b/jb2",
}


def _flat(values: dict, names: list[str]) -> list[float]:
    out: list[float] = []
    for n in names:
        out += [float(x) for x in np.asarray(values[n], dtype=float).reshape(-1)]
    return out


def _record(tmp_path, detail: str):
    comp = load_composition(write_composition(tmp_path), entry_points=False)
    rt = Runtime(comp, KinematicBackend(JOINTS), on_error="raise", timing=True)
    snaps: dict[tuple[str, int], dict] = {}
    ups = rt.scheduler.units_per_s

    def keep(inst) -> None:
        tn = t_ns(Fraction(inst.tick, ups))
        for v in inst.layers:
            snaps[(v.path, tn)] = v.record()

    rt.add_observer(keep)
    rec = rr.RecordingStream("jupp_test_recording")
    recorder = Recorder(rt, rec, detail=detail)
    path = tmp_path / f"run_{detail}.rrd"
    open_recording(rec, recorder.blueprint, rrd=path)
    recorder.attach()
    rt.run(DURATION_S)
    recorder.detach()
    close_recording(rec)
    return rt, recorder, snaps, read_recording(path), path


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    return _record(tmp_path_factory.mktemp("full"), "full")


@pytest.fixture(scope="module")
def default(tmp_path_factory):
    return _record(tmp_path_factory.mktemp("default"), "default")


# entities of one quantity family each (framework/recording/families.py), per agent
FAMILIES = {
    "bot": {"sensors/time": ["clock_s"], "sensors/value": ["grid"],
            "actuators/velocity": ["walk"], "actuators/state": ["mode"],
            "actuators/flag": ["enable"]},
    "bot/limb_a": {"sensors/angle": ["phase_rad"], "actuators/angle": ["angle"],
                   "actuators/value": ["extension"], "actuators_per_child/angle": ["target"]},
}
FAMILIES["bot/limb_b"] = FAMILIES["bot/limb_a"]
GROUP_VALUES = ("pos_rad", "err_rad", "limit")
LIMB_MEMBERS = {"bot/limb_a": ["ja1", "ja2", "ja3"], "bot/limb_b": ["jb1", "jb2"]}


def test_entity_paths(full):
    _, _, _, rec, _ = full
    expected = set()
    for a, fams in FAMILIES.items():
        expected |= {f"agents/{a}/{f}" for f in fams}
        expected |= {f"agents/{a}/activation", f"agents/{a}/activation_raw"}
    for limb in LIMB_MEMBERS:  # the joint group: one entity per value and limb, across joints
        expected |= {f"agents/{limb}/ti_joints/{v}" for v in (*GROUP_VALUES, "relax")}
    for m in MEMBER_PATH.values():
        expected |= {f"agents/{m}/activation", f"agents/{m}/activation_raw"}
    expected |= {"hierarchy", "log", "cost/robot", "cost/body_part",
                 "cost/joint", "cost/recording"}
    assert expected <= set(rec)
    assert not {p for p in rec if p.startswith("agents/")} - expected


def test_series_names(full):
    _, _, _, rec, _ = full
    names = lambda p: rec[p]["SeriesLines:names"][1][0]  # noqa: E731
    # one value per entity: its name is the plot's title, the legend names the components
    assert names("agents/bot/sensors/time") == ["clock_s"]
    assert names("agents/bot/sensors/value") == ["grid[0,0]", "grid[0,1]", "grid[1,0]",
                                                 "grid[1,1]"]
    assert names("agents/bot/actuators/velocity") == ["walk[0]", "walk[1]", "walk[2]"]
    assert names("agents/bot/actuators/flag") == ["enable"]
    assert names("agents/bot/limb_a/actuators/value") == ["extension [1]"]
    assert names("agents/bot/limb_a/actuators_per_child/angle") == ["ja1", "ja2", "ja3"]
    assert names("agents/bot/activation") == names("agents/bot/activation_raw") == ["rest",
                                                                                      "seek"]
    assert names("agents/bot/limb_b/ti_joints/pos_rad") == ["jb1", "jb2"]


def test_values_equal_snapshots_at_the_same_times(full):
    _, _, snaps, rec, _ = full
    checked = 0
    for (path, tn), snap in snaps.items():
        if path == "ti_joint_group":
            members = list(MEMBER_PATH)
            for limb, kids in LIMB_MEMBERS.items():
                for v in GROUP_VALUES:
                    got = at(rec[f"agents/{limb}/ti_joints/{v}"]["Scalars:scalars"], tn)
                    want = [float(snap["sensors"][v][members.index(k)]) for k in kids]
                    assert got == want, (limb, v, tn)
            for m in members:
                got = at(rec[f"agents/{MEMBER_PATH[m]}/activation"]["Scalars:scalars"], tn)
                assert got == [snap["behaviors"]["hold"][1]]
            checked += 1
            continue
        for fam, values in FAMILIES[path].items():
            store = snap["sensors"] if fam.startswith("sensors") else snap["actuators"]
            got = at(rec[f"agents/{path}/{fam}"]["Scalars:scalars"], tn)
            assert got == _flat(store, values), (path, fam, tn)
        behaviors = sorted(snap["behaviors"])  # the layer's order is topological: rest first
        raw = at(rec[f"agents/{path}/activation_raw"]["Scalars:scalars"], tn)
        final = at(rec[f"agents/{path}/activation"]["Scalars:scalars"], tn)
        assert raw == [snap["behaviors"][b][0] for b in behaviors]
        assert final == [snap["behaviors"][b][1] for b in behaviors]
        checked += 1
    # [0, 1.2) s: 216 joint-group, 100 + 100 limb and 50 robot ticks, every one compared
    assert checked == 216 + 100 + 100 + 50


def test_inhibition_is_visible_before_and_after(full):
    _, _, _, rec, _ = full
    raw = rec["agents/bot/activation_raw"]["Scalars:scalars"]
    final = rec["agents/bot/activation"]["Scalars:scalars"]
    t = t_ns(Fraction(24 * 25, 1000))  # 0.6 s: inside rest's window [0.5, 0.8)
    assert at(raw, t)[1] == pytest.approx(0.6 + 0.4 * math.sin(0.6))  # seek wants to run
    assert at(final, t) == [1.0, 0.0]  # rest active, seek fully inhibited


def test_text_log_and_graph(full):
    _, _, _, rec, _ = full
    ts, texts = rec["log"]["TextLog:text"]
    lines = {(int(t), s[0]) for t, s in zip(ts, texts, strict=True)}
    t_rest = t_ns(Fraction(21 * 24, 1000))  # first robot tick at or after 0.5 s
    assert (t_rest, "bot/rest: activated (a=1)") in lines
    assert (t_rest, "bot/seek: deactivated") in lines
    assert (t_rest, "bot/rest: resting") in lines
    levels = rec["log"]["TextLog:level"][1]
    assert {lv[0] for lv in levels} == {"INFO"}
    # graph: a node row at t = 0 and at every change of the active set
    g_ts, ids = rec["hierarchy"]["GraphNodes:node_ids"]
    assert "bot:seek" in ids[0] and "bot/limb_a/ja1:hold" in ids[0]
    change_times = [int(t) for t in g_ts]
    assert change_times[0] == 0
    assert t_rest in change_times
    assert t_ns(0.25) in change_times  # hold switches on
    edges = {(e["first"], e["second"]) for e in rec["hierarchy"]["GraphEdges:edges"][1][0]}
    assert {("bot", "bot/limb_a"), ("bot", "bot:seek")} <= edges
    # an inhibition runs through a red node of its own, never as a plain tree edge
    assert ("bot:rest", "bot:seek") not in edges
    mid = "bot:rest inhibits bot:seek"
    assert {("bot:rest", mid), (mid, "bot:seek")} <= edges
    _, colors = rec["hierarchy"]["GraphNodes:colors"]
    assert colors[0][ids[0].index(mid)] == 0xDC2828FF


def test_cost_series(full):
    _, _, _, rec, _ = full
    _ts, vals = rec["cost/joint"]["Scalars:scalars"]
    finite = [v[0] for v in vals if v[0] == v[0]]
    assert len(finite) >= 216  # full detail: every instant the joint layer ticked
    assert all(0 < v < 50 for v in finite)  # wall ms per tick


def test_blueprint_is_present_with_its_tabs(full):
    from framework.recording.blueprint import tab_names

    _, recorder, _, _, path = full
    tabs = tab_names(recorder.agents)
    assert tabs == ["overview", "robot", "ti_limbs", "ti_joints"]  # robot layer, body-part
    names = blueprint_strings(path, "ContainerBlueprint:display_name")  # kind, the group
    assert set(tabs) <= set(names)
    origins = blueprint_strings(path, "ViewBlueprint:space_origin")
    assert origins.count("world") == len(tabs)  # a 3D view beside the series in every tab
    for a, fams in FAMILIES.items():
        assert {f"agents/{a}/{f}" for f in fams if "per_child" not in f} <= set(origins)
    # the joints tab compares joints: one plot per value and limb
    assert {f"agents/{limb}/ti_joints/pos_rad" for limb in LIMB_MEMBERS} <= set(origins)
    assert "hierarchy" in origins and "cost" in origins


def test_default_detail_samples_whole_ticks(default, full):
    _, _, snaps, rec, _ = default
    # robot layer (41.7 Hz) every 2nd tick, limbs (83.3 Hz) every 3rd, joints (180 Hz) every
    # 12th; rows equal to both neighbours are left out, so the file's times are a subset of
    # that grid holding its first and last tick, and the value the viewer shows (latest-at) at
    # every tick of the grid is the snapshot's
    grids = {
        "agents/bot/sensors/time": ("bot", [Fraction(48 * k, 1000) for k in range(25)]),
        "agents/bot/limb_a/sensors/angle": ("bot/limb_a",
                                            [Fraction(36 * k, 1000) for k in range(34)]),
        "agents/bot/limb_a/ti_joints/pos_rad": ("ti_joint_group",
                                                [Fraction(12 * k, 180) for k in range(18)]),
    }
    for entity, (layer, grid) in grids.items():
        series = rec[entity]["Scalars:scalars"]
        grid_ns = [t_ns(t) for t in grid]
        logged = [int(t) for t in series[0]]
        assert set(logged) <= set(grid_ns) and logged[0] == grid_ns[0], entity
        assert logged[-1] == grid_ns[-1], entity
        for tn in grid_ns:
            snap = snaps[(layer, tn)]["sensors"]
            if layer == "ti_joint_group":
                want = [float(snap["pos_rad"][i]) for i in range(3)]  # ja1, ja2, ja3
            else:
                want = _flat(snap, [next(iter(snap))])
            assert latest_at(series, tn) == want, (entity, tn)
    # a constant series is sent as its first and last row only; `hold` switching on once at
    # 0.25 s: the ends of its two constant runs
    assert len(rec["agents/bot/limb_a/ti_joints/relax"]["Scalars:scalars"][0]) == 2
    hold = rec["agents/bot/limb_a/ja1/activation"]["Scalars:scalars"]
    assert [v[0] for v in hold[1]] == [0.0, 0.0, 1.0, 1.0]
    assert int(hold[0][2]) == t_ns(Fraction(48, 180))  # the first sampled tick after it
    # events are not decimated: the same text log as at full detail
    assert rec["log"]["TextLog:text"][1] == full[3]["log"]["TextLog:text"][1]
    # and the file is smaller
    assert default[4].stat().st_size < full[4].stat().st_size


def test_changed_rows_keeps_runs_ends_and_nan():
    from framework.recording.buffers import changed_rows

    v = np.array([[1, 0], [1, 0], [1, 0], [2, 0], [2, 0], [np.nan, 0], [np.nan, 0], [3, 1]])
    assert changed_rows(v).tolist() == [True, False, True, True, True, True, True, True]
    assert changed_rows(np.zeros((2, 3))).tolist() == [True, True]
    assert changed_rows(np.ones((5, 2, 2))).tolist() == [True, False, False, False, True]


def test_recording_is_deterministic(tmp_path, full):
    again = _record(tmp_path, "full")[3]
    for p in ("agents/bot/actuators/velocity", "agents/bot/limb_b/ti_joints/pos_rad",
              "hierarchy"):
        for comp, (ts, vals) in full[3][p].items():
            ts2, vals2 = again[p][comp]
            assert vals == vals2
            assert (ts is None and ts2 is None) or list(ts) == list(ts2)
