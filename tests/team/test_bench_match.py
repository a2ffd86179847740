"""``jupp bench match``: short seeded matches through the rollout runner give the same results
with one worker and with two, and every figure the bench prints comes out of them."""

from __future__ import annotations

import json

from benchmarks import match


def test_results_do_not_depend_on_the_number_of_workers():
    one = match.tournament(2, 1, half_s=2.0, seed0=3)
    two = match.tournament(2, 2, half_s=2.0, seed0=3)

    def strip(t):
        return [{k: v for k, v in r.items() if k != "cpu_s"} for r in t["rows"]]

    assert strip(one) == strip(two)
    row = one["rows"][0]
    assert row["sim_s"] == 1.0 + 2 * 2.0 + 0.1
    assert {r["name"] for r in row["robots"]} == {"jupp", "sepp", "jupp_b", "sepp_b"}
    team = [r for r in row["robots"] if r["team"] == "red"]
    assert all(r["role_s"] is not None for r in team)  # the team layer's robots have roles
    assert all(r["role_s"] is None for r in row["robots"] if r["team"] == "blue")
    assert one["wins"] + one["draws"] + one["losses"] == 2


def test_the_json_output_is_pure_json(capsys):
    assert match.main(["--json", "--matches", "1", "--workers", "1", "--half-s", "3"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["matches"] == 1 and "win_rate" in out and "keeper_own_goals" in out
