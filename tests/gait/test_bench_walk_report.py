"""`jupp bench walk`'s printed report: figures formatted, the envelope's bracket shown."""

from __future__ import annotations

from benchmarks.walk import print_report


def _report() -> dict:
    row = {"row": "forward", "a": [0.0, 0.25, 0.0], "falls": 0, "forward_cm_s": 13.5,
           "forward_cm_step": 8.6, "right_cm_s": 0.0, "right_cm_step": 0.0, "turn_cw_deg_s": 0.1,
           "turn_cw_deg_step": 0.1, "roll_rms_deg": 1.5, "pitch_rms_deg": 3.1}
    return {
        "robot": "robots/jupp.yaml", "psi": 1.573, "leg_length_m": 0.1 + 0.18,
        "row_duration_s": 12.0, "seed": 0, "rows": [row],
        "envelope_duration_s": 8.0, "envelope_steps": 2,
        "envelope": [{"direction": "right", "a_max": [0.075, 0.0, 0.0],
                      "a_fell": [0.15, 0.0, 0.0], "right_cm_s": 4.7},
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
    assert "fell at none up to the search cap" in out and "2 bisection steps" in out
    r = _report()
    r["transitions"].update(falls=2, fall_times_s=[12.5, 30.25])
    print_report(r)
    assert "2 falls at 12.5 s, 30.25 s; roll RMS" in capsys.readouterr().out
