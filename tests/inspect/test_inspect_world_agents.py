"""The world agents in a ``jupp run`` recording and summary: their own subtree
``world/agents/<name>`` (not inside the robot's ``agents/jupp/...``), their events in the same
text log, one summary line. A seeded 1 s run of a referee beside the full robot hierarchy."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from inspect_rrd import read_recording

from jupp.run import main as run_main

ROOT = Path(__file__).resolve().parents[2]


def test_world_agents_are_recorded_beside_the_robot(tmp_path, capsys):
    comp = tmp_path / "referee.yaml"
    comp.write_text(
        f"extends: {ROOT / 'robots' / 'jupp.yaml'}\n"
        "world_agents:\n  referee:\n    kind: scenario\n    rate_hz: 25\n"
        "    params: {ball_box: [[-2.0, -1.5], [2.4, 1.5]],\n"
        "             pushes: [[0.5, 10.0, 0.0, 0.0, 0.1]]}\n")
    rrd = tmp_path / "run.rrd"
    assert run_main([str(comp), "--duration", "1", "--seed", "3", "--rrd", str(rrd)]) == 0
    out = capsys.readouterr().out
    assert "world agents: referee (scenario, 25 Hz); 1 info events (last: referee: push " in out
    r = read_recording(rrd)
    assert not [k for k in r if "referee" in k and not k.startswith("world/agents/")]
    t, rows = r["world/agents/referee/sensors"]["Scalars:scalars"]
    assert r["world/agents/referee/sensors"]["SeriesLines:names"][1] == [
        ["pushes_done", "ball_start[0]", "ball_start[1]"]]
    np.testing.assert_array_equal(t, np.arange(25) * 40_000_000)  # every own tick, 25 Hz
    rng = np.random.default_rng([3, 7919, 0])  # the seeded draw of behaviors/world/scenario.py
    ball = [rng.uniform(-2.0, 2.4), rng.uniform(-1.5, 1.5)]
    assert all(row[1:] == ball for row in rows)
    # due at 0.5 s: applied at the first own tick at or after it, 0.52 s (tick 13)
    assert [row[0] for row in rows] == [0.0] * 13 + [1.0] * 12
    texts = [x[0] for x in r["log"]["TextLog:text"][1]]
    assert "referee: push [10.0, 0.0, 0.0] N for 0.1 s" in texts
