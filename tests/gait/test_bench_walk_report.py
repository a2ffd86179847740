"""`jupp bench walk`'s report: figures formatted, the envelope's bracket shown, REP-103 signs
with the paper's rows compared by magnitude."""

from __future__ import annotations

import itertools
import json
import math

import pytest

from benchmarks.walk import CONVENTIONS, _row, print_report
from benchmarks.walk_sim import Measured


def _report() -> dict:
    row = {"row": "forward", "a": [0.0, 0.25, 0.0], "falls": 0, "forward_cm_s": 13.5,
           "forward_cm_step": 8.6, "left_cm_s": 0.0, "left_cm_step": 0.0, "turn_ccw_deg_s": 0.1,
           "turn_ccw_deg_step": 0.1, "roll_rms_deg": 1.5, "pitch_rms_deg": 3.1}
    return {
        "robot": "robots/jupp.yaml", "psi": 1.573, "leg_length_m": 0.1 + 0.18,
        "row_duration_s": 12.0, "seed": 0, "rows": [row], "conventions": CONVENTIONS,
        "envelope_duration_s": 8.0, "envelope_steps": 2,
        "envelope": [{"direction": "right", "a_max": [0.075, 0.0, 0.0],
                      "a_fell": [0.15, 0.0, 0.0], "left_cm_s": -4.7},
                     {"direction": "turn cw", "a_max": [0.0, 0.0, 0.6], "a_fell": None}],
        "transitions": {"commands": 16, "duration_s": 30.0, "seed": 0, "falls": 0,
                        "fall_times_s": [], "roll_rms_deg": 0.8, "pitch_rms_deg": 2.1},
        "second_robot": {**row, "robot": "robots/max.yaml", "psi": 1.4,
                         "leg_length_m": 0.32670000000000005},
        "wall_s": 47.0,
    }


def test_report_formats_floats_and_the_envelope_bracket(capsys):
    print_report(_report())
    out = capsys.readouterr().out
    assert "leg length 0.28 m" in out and "(psi 1.4, l 0.3267 m)" in out
    assert "0000" not in out and " ," not in out
    assert "0 falls; roll RMS 0.80 deg" in out
    assert "right       a = (0.075, 0.000, 0.000), fell at (0.150, 0.000, 0.000)" in out
    assert "left -4.7 cm/s" in out  # stepping right is a negative left speed
    assert "fell at none up to the search cap" in out and "2 bisection steps" in out
    r = _report()
    r["transitions"].update(falls=2, fall_times_s=[12.5, 30.25])
    print_report(r)
    assert "2 falls at 12.5 s, 30.25 s; roll RMS" in capsys.readouterr().out


def test_report_names_its_signs_and_compares_with_the_paper_by_magnitude(capsys):
    print_report(_report())
    out = capsys.readouterr().out
    assert "speeds REP-103 (forward, left, ccw)" in out and "left cm/s" in out
    assert "ccw deg/s" in out and "right cm/s" not in out and " cw deg/s" not in out
    assert "|measured| / paper" in out and "paper (compared by magnitude)" in out
    assert "by magnitude" in CONVENTIONS["paper"] and "REP-103" in CONVENTIONS["speeds"]


@pytest.mark.parametrize(("ref", "left", "ccw", "key", "value"), [
    # the paper's sideways row steps right (a_r = 0.0625): 3.4 cm/s to the right
    ("sideways", -0.034, 0.0, "left_cm_s", -3.4),
    # the paper's turning row turns clockwise (a_y = 0.25): 22.3 deg/s clockwise
    ("turning", 0.0, -math.radians(22.3), "turn_ccw_deg_s", -22.3),
])
def test_paper_rows_in_rep103_signs_compare_by_magnitude(ref, left, ccw, key, value):
    a = {"sideways": (0.0625, 0.0, 0.0), "turning": (0.0, 0.0, 0.25)}[ref]
    m = Measured(a, 60.0, False, None, 0.0, left, ccw, 0.01, 0.03, 1.573)
    d = json.loads(json.dumps(_row(ref, m, ref)))
    assert d[key] == pytest.approx(value)
    expected = {"sideways": 3.4 / 3.8, "turning": 22.3 / 23.6}[ref]
    assert d["speed_ratio"] == pytest.approx(expected)
    assert d["within_20pct"]
    flipped = Measured(a, 60.0, False, None, 0.0, -left, -ccw, 0.01, 0.03, 1.573)
    assert _row(ref, flipped, ref)["speed_ratio"] == pytest.approx(expected)


def test_transition_commands_are_abrupt_and_go_beyond_the_envelope():
    from benchmarks.walk import BEYOND, HOLD_S, JUPP, transition_schedule
    from benchmarks.walk_sim import WalkRig

    rig = WalkRig(JUPP)
    c = rig.constants
    sched = transition_schedule(3, 600.0, rig)
    times = [t for t, _ in sched]
    holds = [b - a for a, b in itertools.pairwise(times)]
    assert HOLD_S[0] <= min(holds) < 0.5 and 2.5 < max(holds) <= HOLD_S[1]
    cmds = [a for _, a in sched]
    assert sum(a == (0.0, 0.0, 0.0) for a in cmds) > 10  # stops
    reversals = sum(b == tuple(-x for x in a) and any(a)
                    for a, b in itertools.pairwise(cmds))
    assert reversals > 10

    def diamond(a):
        p = c.a_p_max if a[1] >= 0 else -c.a_p_min
        return abs(a[0]) / c.a_r_max + abs(a[1]) / p + abs(a[2]) / c.a_y_max

    norms = [diamond(a) for a in cmds]
    # beyond the envelope (the gait clamps them), by up to BEYOND; a reversal of a backward
    # command is measured against the smaller forward bound
    bound = BEYOND[1] * max(c.a_p_max, -c.a_p_min) / min(c.a_p_max, -c.a_p_min)
    assert sum(n > 1.05 for n in norms) > 20 and max(norms) <= bound + 1e-9
    assert transition_schedule(3, 600.0, rig) == sched  # seeded


def test_a_report_of_some_sections_prints_only_those(capsys):
    r = _report()
    for k in ("rows", "envelope", "second_robot"):
        del r[k]
    print_report(r)
    out = capsys.readouterr().out
    assert "paper rows" not in out and "sustained envelope" not in out
    assert "16 abrupt random commands" in out and "(seed 0): 0 falls" in out


def test_only_transitions_runs_that_section_on_the_seed_given(capsys):
    from benchmarks.walk import main

    assert main(["--quick", "--only", "transitions", "--seed", "7", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["sections"] == ["transitions"] and "rows" not in r and "limits" not in r
    assert r["transitions"]["seed"] == 7 and r["transitions"]["duration_s"] == 30.0
    assert r["summary"]["row_falls"] == 0 and r["summary"]["transition_falls"] is not None
