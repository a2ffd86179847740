"""jupp list / describe / merged: what a newcomer reads before writing a composition."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from framework import registry
from framework.describe import behavior_home, describe
from jupp import cli

ROOT = Path(__file__).resolve().parents[2]
registry.load_entry_point_plugins()


def test_list_groups_behaviors_by_layer(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    layers: dict[str, list[str]] = {}
    block = out.split("behaviors, by the layer whose actuators they write:\n")[1].split("\n\n")[0]
    for line in block.splitlines():
        if not line.startswith("    "):
            label = line.strip().rstrip(":")
            layers[label] = []
        else:
            layers[label].append(line.split()[0])
    assert "gait" in layers["trunk layer"] and "stand" in layers["trunk layer"]
    assert "kick" in layers["robot layer"] and "leg_gait" in layers["leg or trunk layer"]
    for section in ("agent kinds", "aggregators", "sensor functions", "sections"):
        assert section in out
    assert max(len(line) for line in out.splitlines()) <= 100


def test_layer_of_a_behavior_follows_from_what_it_writes():
    assert behavior_home(registry.BEHAVIORS.get("gait")) == ["trunk"]
    assert behavior_home(registry.BEHAVIORS.get("kick")) == ["robot"]
    assert behavior_home(registry.BEHAVIORS.get("attitude_monitor")) == []


def test_describe_gait_lists_every_param_with_unit_and_description(capsys):
    assert cli.main(["describe", "gait"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("gait: behavior (behaviors.body.gait)")
    assert "layer: trunk" in out and "writes: leg_command" in out and "walk: (3,) float" in out
    names = list(registry.BEHAVIORS.get("gait").Params.model_fields)
    assert len(names) >= 40 and f"params ({len(names)}):" in out
    for name in names:
        assert f"    {name} " in out, name
    assert "psi                float, steps/s, [0.2, 5], default 1.573" in out
    assert "step frequency psi" in out
    assert max(len(line) for line in out.splitlines()) <= 100


@pytest.mark.parametrize("name", sorted(
    {n for reg in (registry.BEHAVIORS, registry.AGENT_KINDS, registry.AGGREGATORS,
                   registry.SENSOR_FUNCTIONS) for n in reg.names() if not n.startswith("t_")}))
def test_describe_works_for_every_registered_name(capsys, name):
    assert cli.main(["describe", name, "--json"]) == 0
    entries = json.loads(capsys.readouterr().out)
    assert entries and all(e["layer"] and "params" in e for e in entries)
    for e in entries:
        for row in e["params"]:
            assert row["description"] and row["range"], (name, row["name"])


def test_describe_an_unknown_name_suggests_the_closest(capsys):
    assert cli.main(["describe", "gaitt"]) == 1
    assert "did you mean 'gait'?" in capsys.readouterr().err


def test_describe_shows_reads_of_an_agent_kind_and_an_aggregator():
    (joint,) = describe("joint")
    assert joint["what"] == "agent kind" and "joint" in {r["name"] for r in joint["params"]}
    (ball,) = describe("ball_filter")
    assert ball["output"].startswith("(6,) float")


def test_merged_prints_the_merged_file_with_each_value_s_source(capsys):
    assert cli.main(["merged", str(ROOT / "demos" / "penalty.yaml")]) == 0
    out = capsys.readouterr().out
    from framework.yamlio import load_yaml

    data, _ = load_yaml(ROOT / "demos" / "penalty.yaml")
    assert yaml.safe_load(out) == data  # valid YAML, the same composition
    lines = out.splitlines()
    psi = next(line for line in lines if line.strip().startswith("psi:"))
    assert psi.rstrip().endswith(tuple(f"jupp.yaml:{n}" for n in range(1, 2000)))
    pos = next(line for line in lines if line.strip().startswith("pos: 1.2 0 m"))
    assert "demos/penalty.yaml:" in pos  # the demo's own override, with its line


def test_merged_reports_a_broken_file(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("extends: missing.yaml\n")
    assert cli.main(["merged", str(bad)]) == 1
    assert "bad.yaml:1" in capsys.readouterr().err
