"""Composition files: extends with deep-merge overrides, !include, !delete, plugins, sections."""

from __future__ import annotations

import sys
import textwrap
from types import SimpleNamespace

import pytest
from fw_helpers import runtime, write
from pydantic import BaseModel, ConfigDict

from framework import ConfigError, register_section, registry
from framework.composition import load_composition

BASE = """
description: base robot
run: {duration_s: 5, seed: 1}
agents:
  robot:
    kind: t_node
    period_s: 0.024
    params: {signal: const, value: 1.0}
    behaviors:
      walk: {type: t_const, params: {a: 1.0, value: 1.0}}
      search: {type: t_const, params: {a: 0.5, value: 2.0}}
    children:
      leg: {kind: t_node, period_s: 0.012, params: {signal: ramp}}
      arm: {kind: t_node, period_s: 0.012}
"""


def test_extends_deep_merges_overrides(tmp_path):
    write(tmp_path, "robots/base.yaml", BASE)
    demo = write(tmp_path, "demos/demo.yaml", """
        extends: ../robots/base.yaml
        description: a demo
        run: {duration_s: 20}
        agents:
          robot:
            params: {value: 3.0}
            behaviors:
              walk: {params: {value: 4.0}}
              search: {enabled: false}
            children:
              arm: !delete
    """)
    comp = load_composition(demo, entry_points=False)
    assert comp.decl.description == "a demo"
    assert comp.run.duration_s == 20 and comp.run.seed == 1  # merged, not replaced
    robot = comp.agents["robot"]
    assert robot.params == {"signal": "const", "value": 3.0}
    assert robot.behaviors["walk"].params == {"a": 1.0, "value": 4.0}
    assert robot.behaviors["walk"].type == "t_const"
    assert robot.behaviors["search"].enabled is False
    assert list(robot.children) == ["leg"]
    rt = runtime(comp)
    assert [b.name for b in rt.agents["robot"].layer.behaviors] == ["walk"]
    assert "arm" not in rt.agents
    rt.step()
    assert rt.agents["robot"].actuators["out"] == 4.0


def test_marks_point_at_the_file_that_set_the_value(tmp_path):
    write(tmp_path, "base.yaml", BASE)
    demo = write(tmp_path, "demo.yaml", """
        extends: base.yaml
        agents:
          robot:
            behaviors:
              walk: {params: {value: fast}}
    """)
    with pytest.raises(ConfigError) as ei:
        load_composition(demo, entry_points=False)
    (issue,) = ei.value.issues
    assert issue.file.endswith("demo.yaml") and issue.line == 6
    assert issue.path == ("agents", "robot", "behaviors", "walk", "params", "value")
    demo2 = write(tmp_path, "demo2.yaml", """
        extends: base.yaml
        agents: {robot: {children: {leg: {kind: t_nod}}}}
    """)
    with pytest.raises(ConfigError) as ei:
        load_composition(demo2, entry_points=False)
    assert ei.value.issues[0].suggestion == "t_node"
    assert ei.value.issues[0].file.endswith("demo2.yaml")
    # an error in an inherited value points into the base file
    write(tmp_path, "base_bad.yaml", BASE.replace("period_s: 0.012, params: {signal: ramp}",
                                                  "period_s: -1, params: {signal: ramp}"))
    demo3 = write(tmp_path, "demo3.yaml", "extends: base_bad.yaml\n")
    with pytest.raises(ConfigError) as ei:
        load_composition(demo3, entry_points=False)
    assert ei.value.issues[0].file.endswith("base_bad.yaml") and ei.value.issues[0].line == 13


def test_lists_replace_and_multiple_bases_merge_in_order(tmp_path):
    write(tmp_path, "a.yaml", "plugins: [json]\nrun: {seed: 1, duration_s: 2}\n")
    write(tmp_path, "b.yaml", "plugins: [textwrap]\nrun: {seed: 2}\n")
    c = write(tmp_path, "c.yaml", "extends: [a.yaml, b.yaml]\n")
    comp = load_composition(c, entry_points=False)
    assert comp.decl.plugins == ["textwrap"]
    assert comp.run.seed == 2 and comp.run.duration_s == 2


def test_include_inserts_a_subtree(tmp_path):
    write(tmp_path, "parts/leg.yaml", """
        kind: t_node
        period_s: 0.012
        behaviors: {walk: {type: t_const, params: {value: 7.0}}}
    """)
    c = write(tmp_path, "c.yaml", """
        agents:
          robot:
            kind: t_node
            period_s: 0.024
            children:
              leg_left: !include parts/leg.yaml
              leg_right: !include parts/leg.yaml
    """)
    comp = load_composition(c, entry_points=False)
    rt = runtime(comp)
    rt.step()
    assert rt.agents["leg_right"].actuators["out"] == 7.0
    bad = write(tmp_path, "parts/bad.yaml", "kind: t_node\nperiod_s: 0.01\nparams: {valu: 1}\n")
    c2 = write(tmp_path, "c2.yaml", "agents:\n  r: !include parts/bad.yaml\n")
    with pytest.raises(ConfigError) as ei:
        load_composition(c2, entry_points=False)
    issue = ei.value.issues[0]
    assert issue.file.endswith("bad.yaml") and issue.line == 3 and issue.suggestion == "value"
    del bad


def test_yaml_anchors_and_merge_keys(tmp_path):
    c = write(tmp_path, "c.yaml", """
        templates:
          joint: &joint {kind: t_node, rate_hz: 180}
        agents:
          robot:
            kind: t_node
            period_s: 0.024
            children:
              a: *joint
              b: {<<: *joint, params: {value: 2.0}}
    """)
    comp = load_composition(c, entry_points=False)
    b = comp.agents["robot"].children["b"]
    assert b.kind == "t_node" and b.rate_hz == 180 and b.params == {"value": 2.0}
    c.write_text(c.read_text().replace("templates:", "templats:"))
    with pytest.raises(ConfigError, match="did you mean 'templates'"):
        load_composition(c, entry_points=False)


def test_plugins_by_dotted_path_register_behaviors(tmp_path, monkeypatch):
    pkg = tmp_path / "userpkg_h1"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "mine.py").write_text(textwrap.dedent("""
        from framework import Behavior, register_behavior

        @register_behavior("user_wave_h1")
        class Wave(Behavior):
            writes = ("out",)
            def execute(self):
                self.write("out", 42.0)
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    c = write(tmp_path, "c.yaml", """
        plugins: [userpkg_h1.mine]
        agents:
          robot:
            kind: t_node
            period_s: 0.01
            behaviors: {w: {type: user_wave_h1}}
    """)
    try:
        rt = runtime(load_composition(c, entry_points=False))
        rt.step()
        assert rt.agents["robot"].actuators["out"] == 42.0
    finally:
        registry.BEHAVIORS.remove("user_wave_h1")
        sys.modules.pop("userpkg_h1.mine", None)
        registry._loaded_plugins.discard("userpkg_h1.mine")
    bad = write(tmp_path, "bad.yaml", "plugins: [userpkg_h1.missing]\n")
    with pytest.raises(ConfigError) as ei:
        load_composition(bad, entry_points=False)
    assert ei.value.issues[0].path == ("plugins", 0) and ei.value.issues[0].line == 1
    assert "userpkg_h1.missing" in ei.value.issues[0].found


def test_entry_point_plugins_are_imported(tmp_path, monkeypatch):
    pkg = tmp_path / "eppkg_h1.py"
    pkg.write_text(textwrap.dedent("""
        from framework import Behavior, register_behavior

        @register_behavior("ep_behavior_h1")
        class EP(Behavior):
            pass
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    import importlib

    ep = SimpleNamespace(name="eppkg", value="eppkg_h1",
                         load=lambda: importlib.import_module("eppkg_h1"))
    calls = []

    def fake_entry_points(group):
        calls.append(group)
        return [ep]

    monkeypatch.setattr(registry.importlib.metadata, "entry_points", fake_entry_points)
    try:
        c = write(tmp_path, "c.yaml", """
            agents: {r: {kind: t_node, period_s: 0.01, behaviors: {x: {type: ep_behavior_h1}}}}
        """)
        load_composition(c)
        assert calls == ["jupp.plugins"]
        assert "ep_behavior_h1" in registry.BEHAVIORS
    finally:
        registry.BEHAVIORS.remove("ep_behavior_h1")
        registry._loaded_plugins.discard("eppkg_h1")
        sys.modules.pop("eppkg_h1", None)


class _World(BaseModel):
    model_config = ConfigDict(extra="forbid")
    field_length_m: float
    ball_mass_kg: float = 0.45


class _Physics(BaseModel):
    model_config = ConfigDict(extra="forbid")
    timestep_s: float = 0.002


class _OtherPhysics(BaseModel):
    model_config = ConfigDict(extra="forbid")


@pytest.mark.parametrize("preregistered", [False, True])
def test_registered_sections_are_validated_and_unknown_keys_rejected(tmp_path, preregistered):
    # sim/ registers the real run.physics when an earlier test loaded the entry points: the
    # test sets it aside and puts it back (preregistered=True simulates that order)
    had = registry.SECTIONS._items.get("run.physics")
    if preregistered and had is None:
        registry.SECTIONS.add("run.physics", _OtherPhysics)
    before = registry.SECTIONS._items.get("run.physics")
    try:
        _sections_check(tmp_path)
    finally:
        assert registry.SECTIONS._items.get("run.physics") is before
        if preregistered and had is None:
            registry.SECTIONS.remove("run.physics")


def _sections_check(tmp_path):
    saved = registry.SECTIONS._items.pop("run.physics", None)
    register_section("t_world", _World)
    register_section("run.physics", _Physics)
    try:
        c = write(tmp_path, "c.yaml", """
            t_world: {field_length_m: 6.0}
            run: {physics: {timestep_s: 0.001}}
        """)
        comp = load_composition(c, entry_points=False)
        assert comp.section("t_world").field_length_m == 6.0
        assert comp.section("run.physics").timestep_s == 0.001
        bad = write(tmp_path, "bad.yaml", """
            t_world: {field_length_m: 6.0, bal_mass_kg: 1}
            t_wrld: {}
        """)
        with pytest.raises(ConfigError) as ei:
            load_composition(bad, entry_points=False)
        texts = [str(i) for i in ei.value.issues]
        assert any("t_wrld" in t and "did you mean 't_world'" in t for t in texts)
        assert any("t_world.bal_mass_kg" in t and "did you mean 'ball_mass_kg'" in t
                   and "bad.yaml:2" in t for t in texts)
        registry.SECTIONS.remove("run.physics")
        with pytest.raises(ConfigError, match=r"run\.physics: expected no physics options"):
            load_composition(c, entry_points=False)
    finally:
        registry.SECTIONS.remove("t_world")
        registry.SECTIONS.remove("run.physics")
        if saved is not None:
            registry.SECTIONS.add("run.physics", saved)


def test_extends_chain_and_disabled_subtree(tmp_path):
    write(tmp_path, "a.yaml", BASE)
    write(tmp_path, "b.yaml", """
        extends: a.yaml
        agents: {robot: {behaviors: {walk: {params: {value: 5.0}}}}}
    """)
    c = write(tmp_path, "c.yaml", """
        extends: b.yaml
        agents:
          robot:
            behaviors:
              search: !delete
            children: {leg: {enabled: false}}
    """)
    comp = load_composition(c, entry_points=False)
    rt = runtime(comp)
    assert list(rt.agents) == ["robot", "arm"]
    assert [b.name for b in rt.agents["robot"].layer.behaviors] == ["walk"]
    rt.step()
    assert rt.agents["robot"].actuators["out"] == 5.0


def test_registry_rejects_conflicting_names_and_wrong_types():
    from framework import Agent, Behavior, register_agent_kind, register_behavior

    @register_behavior("t_unique_h1")
    class A(Behavior):
        pass

    try:
        register_behavior("t_unique_h1")(A)  # the same class again (re-import): fine
        with pytest.raises(ValueError, match="already registered"):
            @register_behavior("t_unique_h1")
            class B(Behavior):
                pass
        with pytest.raises(TypeError, match="Behavior subclass"):
            register_behavior("t_not_a_behavior")(int)
        with pytest.raises(TypeError, match="Agent subclass"):
            register_agent_kind("t_not_an_agent")(Behavior)
        assert issubclass(registry.AGENT_KINDS.get("t_node"), Agent)
    finally:
        registry.BEHAVIORS.remove("t_unique_h1")


def test_plugin_next_to_the_composition_is_found_and_a_missing_one_gets_a_hint(
    tmp_path, monkeypatch
):
    d = tmp_path / "team"
    d.mkdir()
    (d / "near_h1.py").write_text(textwrap.dedent("""
        from framework import Behavior, register_behavior

        @register_behavior("near_wave_h1")
        class Wave(Behavior):
            writes = ("out",)
            def execute(self):
                self.write("out", 7.0)
    """))
    monkeypatch.setattr(sys, "path", list(sys.path))  # the loader appends the file's directory
    monkeypatch.chdir(tmp_path)  # not the composition's directory
    c = write(d, "c.yaml", """
        plugins: [near_h1]
        agents:
          robot: {kind: t_node, period_s: 0.01, behaviors: {w: {type: near_wave_h1}}}
    """)
    try:
        rt = runtime(load_composition(c, entry_points=False))
        rt.step()
        assert rt.agents["robot"].actuators["out"] == 7.0
        assert sys.path[-1] == str(d)  # appended: never shadows an installed module
    finally:
        registry.BEHAVIORS.remove("near_wave_h1")
        sys.modules.pop("near_h1", None)
        registry._loaded_plugins.discard("near_h1")
    bad = write(d, "bad.yaml", "plugins: [far_away_h1]\n")
    with pytest.raises(ConfigError) as ei:
        load_composition(bad, entry_points=False)
    msg = str(ei.value.issues[0])
    assert "No module named 'far_away_h1'" in msg
    assert "imported from sys.path (PYTHONPATH" in msg and str(d) in msg


def test_missing_file_and_directory_are_one_line_errors(tmp_path):
    for target, found in ((tmp_path / "nope.yaml", "no such file"), (tmp_path, "a directory")):
        with pytest.raises(ConfigError) as ei:
            load_composition(target, entry_points=False)
        (issue,) = ei.value.issues
        assert issue.found == found and "Errno" not in str(issue) and "\n" not in str(issue)


def test_yaml_syntax_error_has_line_and_column(tmp_path):
    c = write(tmp_path, "c.yaml", "agents:\n  r: {kind: t_node, period_s: 0.01\n  x: 1\n")
    with pytest.raises(ConfigError) as ei:
        load_composition(c, entry_points=False)
    (issue,) = ei.value.issues
    # the unclosed `{` is the mistake; where the parser gave up (line 3) is the note
    assert (issue.line, issue.column) == (2, 6)
    assert str(issue).startswith(f"{c}:2:6: ")
    assert "not closed" in issue.found and "line 3, column 4" in issue.note


def test_alias_bomb_is_refused_fast(tmp_path):
    lines = ["templates:", "  l0: &l0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):  # 10**9 nodes once expanded
        lines.append(f"  l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 10)}]")
    c = write(tmp_path, "bomb.yaml", "\n".join(lines) + "\n")
    with pytest.raises(ConfigError) as ei:  # expanding it would take hours: refused up front
        load_composition(c, entry_points=False)
    (issue,) = ei.value.issues
    assert issue.line == 10 and "*l7 alone expands to 111,111,111" in issue.found
    # below the bound, aliases still expand normally
    ok = write(tmp_path, "ok.yaml", "\n".join(lines[:5]) + "\n")
    assert len(load_composition(ok, entry_points=False).data["templates"]["l3"]) == 10


def test_registered_checks_run_in_check_build_and_collect_issues(tmp_path):
    from framework.build import check_build, run_checks
    from framework.errors import ConfigError as CE

    calls = []

    def returns_issues(comp):
        calls.append("a")
        if "bad" in comp.agents:
            return [comp.source.issue(("agents", "bad", "kind"), "a good agent", "a bad one")]
        return None

    def raises(comp):
        calls.append("b")
        if "bad" in comp.agents:
            raise CE([comp.source.issue(("agents", "bad"), "no bad agent", "'bad'")])

    registry.register_check(returns_issues)
    registry.register_check(returns_issues)  # a second registration is a no-op
    registry.register_check(raises)
    try:
        good = load_composition(
            write(tmp_path, "g.yaml", "agents: {ok: {kind: t_node, period_s: 0.01}}\n"),
            entry_points=False,
        )
        check_build(good)
        assert calls == ["a", "b"]
        bad = load_composition(
            write(tmp_path, "b.yaml", "agents:\n  bad: {kind: t_node, period_s: 0.01}\n"),
            entry_points=False,
        )
        with pytest.raises(ConfigError) as ei:
            check_build(bad)
        assert [(i.line, i.expected) for i in ei.value.issues] == [
            (2, "a good agent"),
            (2, "no bad agent"),
        ]
        with pytest.raises(ConfigError):
            run_checks(bad)
    finally:
        registry.CHECKS.remove(returns_issues)
        registry.CHECKS.remove(raises)


def test_params_may_opt_in_to_inf(tmp_path):
    from framework import Behavior, BehaviorParams, register_behavior

    class Open(BehaviorParams):
        model_config = ConfigDict(extra="forbid", allow_inf_nan=True)
        reach_m: float = 1.0

    @register_behavior("t_open_h1")
    class OpenB(Behavior):
        Params = Open

    try:
        c = write(tmp_path, "c.yaml", """
            agents:
              r:
                kind: t_node
                period_s: 0.01
                behaviors: {b: {type: t_open_h1, params: {reach_m: .inf}}}
        """)
        rt = runtime(load_composition(c, entry_points=False))
        assert rt.layers[0].behaviors[0].params.reach_m == float("inf")
    finally:
        registry.BEHAVIORS.remove("t_open_h1")


def test_rate_override_over_a_base_hints_at_delete(tmp_path):
    write(tmp_path, "base.yaml", "agents:\n  r: {kind: t_node, period_s: 0.01}\n")
    c = write(tmp_path, "c.yaml", "extends: base.yaml\nagents:\n  r: {rate_hz: 50}\n")
    with pytest.raises(ConfigError) as ei:
        load_composition(c, entry_points=False)
    (issue,) = ei.value.issues
    assert (issue.file, issue.line) == (str(c), 3)
    assert issue.found == "both (rate_hz 50 and period_s 0.01)" and "!delete" in issue.note
    text = "extends: base.yaml\nagents:\n  r:\n    rate_hz: 50\n    period_s: !delete\n"
    fixed = write(tmp_path, "d.yaml", text)
    assert load_composition(fixed, entry_points=False).agents["r"].rate_hz == 50
