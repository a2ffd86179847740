"""`jupp bench push`'s report: one row per (gait, direction) with open loop and feedback side
by side, the ratio against the 2x target, REP-103 directions named; JSON stays parseable."""

from __future__ import annotations

import json

from benchmarks.push import DIRECTIONS_DEG, GAITS, compare, print_report


def _bisection(survived: float, fell: float | None) -> dict:
    return {"survived_ns": survived, "fell_ns": fell}


def _report() -> dict:
    rows = [compare(g, d, _bisection(0.5, 0.625), _bisection(1.25, 1.375))
            for g in GAITS for d in DIRECTIONS_DEG]
    rows[1] = compare("standing", 45, _bisection(0.75, 0.875), _bisection(0.75, 0.875))
    rows[2] = compare("standing", 90, _bisection(0.0, 0.125), _bisection(0.25, 0.375))
    return {"robot": "robots/jupp.yaml", "push_s": 0.1, "impulse_max_ns": 4.0, "seeds": [11, 12],
            "steps": 5, "rows": rows, "cpu_s": 321.0,
            "summary": {"rows": len(rows), "target_met": sum(r["target_met"] for r in rows),
                        "mean_ratio": 2.3}}


def test_rows_compare_open_loop_and_feedback():
    r = compare("forward", 0, _bisection(0.5, 0.625), _bisection(1.0, 1.125))
    assert r["ratio"] == 2.0 and r["target_met"]
    assert (r["open_loop_ns"], r["feedback_ns"], r["feedback_fell_ns"]) == (0.5, 1.0, 1.125)
    assert not compare("forward", 0, _bisection(0.5, 0.625), _bisection(0.875, 1.0))["target_met"]
    # open loop fell to the smallest probe: feedback that survives anything is a gain, none
    # is no change
    unbounded = compare("x", 0, _bisection(0.0, 0.125), _bisection(0.25, 0.375))
    assert unbounded["ratio"] is None and unbounded["target_met"]
    assert compare("x", 0, _bisection(0.0, 0.125), _bisection(0.0, 0.125))["ratio"] == 1.0


def test_report_has_one_row_per_gait_and_direction(capsys):
    r = _report()
    print_report(r)
    out = capsys.readouterr().out
    lines = [ln for ln in out.splitlines() if ln.split()[:1] and ln.split()[0] in GAITS]
    assert len(lines) == len(GAITS) * len(DIRECTIONS_DEG) == 24
    assert lines[0].split() == ["standing", "0", "0.500", "1.250", "2.50"]
    assert lines[1].split() == ["standing", "45", "0.750", "0.750", "1.00", "<", "2x"]
    assert lines[2].split()[-1] == "inf"
    assert "0 = forward, i.e. pushed from behind, 90 = to the robot's left" in out
    assert f"in {r['summary']['target_met']} of 24" in out and "0-4 N s" in out


def test_report_rows_survive_json():
    r = _report()
    back = json.loads(json.dumps(r, default=float, allow_nan=False))  # pure JSON: no inf
    assert back["rows"][0]["gait"] == "standing" and back["rows"][0]["target_met"]
    assert {d["direction_deg"] for d in back["rows"]} == set(range(0, 360, 45))
