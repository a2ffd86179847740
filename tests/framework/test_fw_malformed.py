"""Table-driven: malformed compositions, each with the exact error it must give.

Every row is a YAML text (plus any extra files), and the one issue it must produce: the line,
the key path, a fragment of what was expected, a fragment of what was found and, for a typo,
the suggested name. The check runs what ``jupp check`` runs: load (parse, plugins, schema,
semantics) and a build without a robot.
"""

from __future__ import annotations

import textwrap

import fw_helpers  # noqa: F401  (registers the t_* kinds and behaviors)
import pytest

from framework import ConfigError
from framework.build import check_build
from framework.composition import load_composition

HEAD = "agents:\n  r:\n    kind: t_node\n    period_s: 0.01\n"  # lines 1-4


def agent(extra: str) -> str:
    return HEAD + textwrap.indent(textwrap.dedent(extra).strip("\n"), "    ") + "\n"


BEH = "behaviors:\n"

CASES = [
    # id, yaml, extra files, line, key path, expected fragment, found fragment, suggestion
    ("yaml_syntax", "agents: {r: [1, 2\n", {}, 1, "<document>", "valid YAML", "not closed", None),
    ("tab_indent", "agents:\n\tr: 1\n", {}, 2, "<document>", "valid YAML", "", None),
    ("unsafe_tag", "agents: !!python/object:os.system {}\n", {}, 1, "agents",
     "safe YAML", "tag:yaml.org,2002:python/object:os.system", None),
    ("unsafe_scalar_tag", "description: !!python/name:os.system x\n", {}, 1, "<document>",
     "valid YAML", "", None),
    ("not_a_mapping", "- 1\n- 2\n", {}, 0, "<document>", "a mapping of top-level keys", "list",
     None),
    ("duplicate_key", HEAD + "    period_s: 0.02\n", {}, 5, "agents.r.period_s",
     "each key once", "duplicate", None),
    ("boolean_key", agent("behaviors:\n  x: {type: t_const, hysteresis: {on: 0.6}}"), {}, 6,
     "agents.r.behaviors.x.hysteresis.on", "string key", "boolean True", None),
    ("unknown_top_level", "agent: {}\n", {}, 1, "agent", "one of the top-level keys",
     "unknown key 'agent'", "agents"),
    ("unknown_agent_key", agent("rate: 100"), {}, 5, "agents.r.rate", "one of the keys",
     "unknown key 'rate'", "rate_hz"),
    ("missing_kind", "agents:\n  r: {period_s: 0.01}\n", {}, 2, "agents.r.kind",
     "required key 'kind'", "nothing", None),
    ("two_rates", agent("rate_hz: 100"), {}, 2, "agents.r", "exactly one of `rate_hz` or",
     "both (rate_hz 100 and period_s 0.01)", None),
    ("no_rate", "agents:\n  r: {kind: t_node}\n", {}, 2, "agents.r",
     "exactly one of `rate_hz` or", "neither", None),
    ("negative_rate", "agents:\n  r: {kind: t_node, rate_hz: -5}\n", {}, 2, "agents.r.rate_hz",
     "greater than or equal to", "-5", None),
    ("unknown_kind", "agents:\n  r: {kind: t_nod, rate_hz: 5}\n", {}, 2, "agents.r.kind",
     "a registered agent kind", "'t_nod'", "t_node"),
    ("kind_params_typo", agent("params: {signl: ramp}"), {}, 5, "agents.r.params.signl",
     "one of the keys", "unknown key 'signl'", "signal"),
    ("unknown_behavior", agent(BEH + "  x: {type: t_cnst}"), {}, 6, "agents.r.behaviors.x.type",
     "a registered behavior", "'t_cnst'", "t_const"),
    ("behavior_params_typo", agent(BEH + "  x: {type: t_const, params: {valeu: 1}}"), {}, 6,
     "agents.r.behaviors.x.params.valeu", "one of the keys", "unknown key 'valeu'", "value"),
    ("behavior_params_type", agent(BEH + "  x: {type: t_const, params: {value: fast}}"), {}, 6,
     "agents.r.behaviors.x.params.value", "a valid number", "'fast'", None),
    ("behavior_key_typo", agent(BEH + "  x: {type: t_const, inhibit: [y]}"), {}, 6,
     "agents.r.behaviors.x.inhibit", "one of the keys", "unknown key 'inhibit'", "inhibits"),
    ("inhibits_unknown", agent(BEH + "  walk: {type: t_const}\n  kick: {type: t_const, "
                               "inhibits: [wlak]}"), {}, 7, "agents.r.behaviors.kick.inhibits[0]",
     "a behavior of agent 'r'", "'wlak'", "walk"),
    ("inhibition_cycle", agent(BEH + "  a: {type: t_const, inhibits: [b]}\n  b: {type: t_const, "
                               "inhibits: [c]}\n  c: {type: t_const, inhibits: [a]}"), {}, 6,
     "agents.r.behaviors.a.inhibits[0]", "a DAG", "the cycle a -> b -> c -> a", None),
    ("self_inhibition", agent(BEH + "  a: {type: t_const, inhibits: [a]}"), {}, 6,
     "agents.r.behaviors.a.inhibits[0]", "another behavior", "itself", None),
    ("hysteresis_order", agent(BEH + "  a: {type: t_const, hysteresis: {on_at: 0.3, off_at: "
                               "0.6}}"), {}, 6, "agents.r.behaviors.a.hysteresis.off_at",
     "off_at < on_at", "off_at 0.6 >= on_at 0.3", None),
    ("hysteresis_range", agent(BEH + "  a: {type: t_const, hysteresis: {on_at: 1.5, off_at: "
                               "0.1}}"), {}, 6, "agents.r.behaviors.a.hysteresis.on_at",
     "less than or equal to 1", "1.5", None),
    ("writes_missing_actuator", "agents:\n  r:\n    kind: t_bare\n    period_s: 0.01\n"
     "    behaviors: {x: {type: t_const}}\n", {}, 5, "agents.r.behaviors.x.type",
     "to have the actuator(s) 'out', 'mode', 'vec'", "no actuators", None),
    ("sensor_both_kinds", agent("sensors:\n  s: {aggregate: max, source: c.x, function: f}"),
     {}, 6, "agents.r.sensors.s", "exactly one of `aggregate` (with `source`) or `function`",
     "both", None),
    ("aggregate_typo", agent("sensors:\n  s: {aggregate: maxx, source: c.x}\nchildren:\n"
                             "  c: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.sensors.s.aggregate", "an aggregate (last, mean, min, max", "'maxx'", "max"),
    ("source_child_typo", agent("sensors:\n  s: {aggregate: max, source: kne.x}\nchildren:\n"
                                "  knee: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.sensors.s.source", "a child agent (knee)", "'kne'", "knee"),
    ("source_sensor_typo", agent("sensors:\n  s: {aggregate: max, source: knee.xx}\nchildren:\n"
                                 "  knee: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.sensors.s.source", "a sensor of 'knee'", "'xx'", "x"),
    ("source_without_dot", agent("sensors:\n  s: {aggregate: max, source: knee}\nchildren:\n"
                                 "  knee: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.sensors.s.source", "child.sensor or *.sensor", "'knee'", None),
    ("stack_missing_sensor", agent("sensors:\n  s: {aggregate: mean, source: '*.vv'}\n"
                                   "children:\n  knee: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.sensors.s.source", "a sensor some child has", "'vv'", "v"),
    ("function_unknown", agent("sensors:\n  s: {function: qqq_zzz, inputs: [x]}"), {}, 6,
     "agents.r.sensors.s.function", "a registered sensor function", "'qqq_zzz'", None),
    ("function_input_typo", agent("sensors:\n  s: {function: norm_h1, inputs: [xx]}"), {}, 6,
     "agents.r.sensors.s.inputs[0]", "a sensor of agent 'r'", "'xx'", "x"),
    ("function_cycle", agent("sensors:\n  s: {function: norm_h1, inputs: [u]}\n"
                             "  u: {function: norm_h1, inputs: [s]}"), {}, 6,
     "agents.r.sensors.s", "without a cycle", "s -> u -> s", None),
    ("weighted_int", agent("actuators:\n  m: {dtype: int, arbitration: weighted}"), {}, 6,
     "agents.r.actuators.m.arbitration", "priority for a non-float actuator", "weighted", None),
    ("bad_dtype", agent("actuators:\n  m: {dtype: double}"), {}, 6,
     "agents.r.actuators.m.dtype", "'float', 'int' or 'bool'", "'double'", None),
    ("bad_shape", agent("sensors:\n  s: {function: norm_h1, inputs: [x], shape: [0]}"), {}, 6,
     "agents.r.sensors.s.shape", "every dimension must be >= 1", "", None),
    ("bad_arbitration", agent("actuators:\n  m: {arbitration: average}"), {}, 6,
     "agents.r.actuators.m.arbitration", "'weighted' or 'priority'", "'average'", None),
    ("duplicate_agent_name", agent("children:\n  r: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.children.r", "a unique agent name", "'r' again", None),
    ("extends_missing", "extends: nothere.yaml\n", {}, 1, "extends", "an existing file",
     "nothere.yaml", None),
    ("extends_cycle", "extends: b.yaml\n", {"b.yaml": "extends: comp.yaml\n"}, 1, "extends",
     "no cycle of extends", "comp.yaml -> b.yaml -> comp.yaml", None),
    ("extends_not_a_name", "extends: {a: 1}\n", {}, 1, "extends", "a file name or a list",
     "{'a': 1}", None),
    ("include_cycle", "agents:\n  r: !include part.yaml\n",
     {"part.yaml": "kind: t_node\nperiod_s: 0.01\nchildren:\n  c: !include part.yaml\n"}, 4,
     "children.c", "no cycle of extends/!include", "comp.yaml -> part.yaml -> part.yaml", None),
    ("include_missing", "agents:\n  r: !include parts/none.yaml\n", {}, 2, "agents.r",
     "an existing file for !include", "none.yaml", None),
    ("plugin_missing", "plugins: [no_such_module_h1]\n", {}, 1, "plugins[0]",
     "an importable module", "no_such_module_h1", None),
    ("self_extends", "extends: comp.yaml\n", {}, 1, "extends", "no cycle of extends",
     "comp.yaml -> comp.yaml", None),
    ("nan_behavior_param", agent(BEH + "  x: {type: t_const, params: {value: .nan}}"), {}, 6,
     "agents.r.behaviors.x.params.value", "a finite number", "nan", None),
    ("inf_agent_param", agent("params: {value: -.inf}"), {}, 5, "agents.r.params.value",
     "a finite number", "-inf", None),
    ("nan_function_param", agent("sensors:\n  s: {function: scale_h1, inputs: [x], params: "
                                 "{gain: .nan}}"), {}, 6, "agents.r.sensors.s.params.gain",
     "a finite number", "nan", None),
    ("negative_seed", "run: {seed: -1}\n", {}, 1, "run.seed", "greater than or equal to 0",
     "-1", None),
    ("inhibition_cycle_over_base", "extends: base.yaml\nagents:\n  r:\n    behaviors:\n"
     "      c: {inhibits: [a]}\n",
     {"base.yaml": agent(BEH + "  a: {type: t_const, inhibits: [b]}\n  b: {type: t_const, "
                         "inhibits: [c]}\n  c: {type: t_const}")}, 5,
     "agents.r.behaviors.c.inhibits[0]", "a DAG", "the cycle a -> b -> c -> a", None),
    ("recursive_alias", "templates:\n  a: &a [1, *a]\n", {}, 2, "<document>",
     "no alias inside the node", "*a used within &a", None),
    ("alias_bomb", "templates:\n  a: &a [x, x, x, x, x, x, x, x, x, x]\n"
     + "".join(f"  {n}: &{n} [{', '.join([f'*{p}'] * 10)}]\n"
               for p, n in zip("abcdefg", "bcdefgh", strict=False)), {}, 9, "<document>",
     "at most 1,000,000 nodes once aliases are expanded", "this alias *g alone expands to",
     None),
    ("run_key_typo", "run: {duraton_s: 3}\n", {}, 1, "run.duraton_s", "one of the keys",
     "unknown key 'duraton_s'", "duration_s"),
    ("on_error_value", "run: {on_error: ignore}\n", {}, 1, "run.on_error", "'raise' or 'log'",
     "'ignore'", None),
    ("stack_shape_mismatch", agent("sensors:\n  s: {aggregate: max, source: '*.x'}\n"
                                   "children:\n  a: {kind: t_node, rate_hz: 100}\n"
                                   "  b:\n    kind: t_node\n    rate_hz: 100\n    sensors:\n"
                                   "      x: {function: norm_h1, inputs: [v], shape: [2]}"), {},
     6, "agents.r.sensors.s.source", "one shape and dtype", "b: (2,)", None),
    ("per_child_without_children", agent("actuators:\n  q: {per_child: true}"), {}, 6,
     "agents.r.actuators.q", "an agent with children", "no children", None),
    # bounded input: nesting, special and non-mapping bases (the size bound: test_fw_composition)
    ("deep_nesting", "templates: " + "[" * 300 + "]" * 300 + "\n", {}, 1, "<document>",
     "nested at most 100 deep", "depth 101", None),
    ("extends_device", "extends: /dev/null\n", {}, 1, "extends", "a regular YAML file",
     "/dev/null: a device", None),
    ("extends_list_base", "extends: b.yaml\n", {"b.yaml": "- a\n- b\n"}, 1, "extends",
     "a base file holding a mapping", "b.yaml: a list", None),
    ("extends_text_base", "extends: b.yaml\n", {"b.yaml": "root:x:0:0:root:/root:/bin/sh\n"},
     1, "extends", "a base file holding a mapping", "plain text", None),
    ("extends_chain_too_deep", "extends: b0.yaml\n",
     {**{f"b{i}.yaml": f"extends: b{i + 1}.yaml\n" for i in range(40)},
      "b40.yaml": "description: x\n"}, 1, "extends", "chains at most 32 files deep", "files",
     None),
    ("empty_file", "", {}, 0, "<document>", "at least one top-level key", "an empty file", None),
    ("unclosed_brace", "agents:\n  r: {kind: t_node, period_s: 0.01\n\nrun: {}\n", {}, 2,
     "<document>", "valid YAML", "flow mapping opened here", None),
    # numbers: finite, not booleans, bounded
    ("rate_inf", "agents:\n  r: {kind: t_node, rate_hz: .inf}\n", {}, 2, "agents.r.rate_hz",
     "finite number", "inf", None),
    ("period_true", "agents:\n  r: {kind: t_node, period_s: true}\n", {}, 2,
     "agents.r.period_s", "a number (not true/false)", "the boolean true", None),
    ("rate_above_bound", "agents:\n  r: {kind: t_node, rate_hz: 1.0e+308}\n", {}, 2,
     "agents.r.rate_hz", "less than or equal to 1000000", "1e+308", None),
    ("duration_inf", "run: {duration_s: .inf}\n", {}, 1, "run.duration_s", "finite number", "",
     None),
    ("duration_huge", "run: {duration_s: 1.0e+300}\n", {}, 1, "run.duration_s",
     "less than or equal to 86400", "", None),
    ("seed_true", "run: {seed: true}\n", {}, 1, "run.seed", "a number (not true/false)",
     "the boolean true", None),
    ("priority_true", agent(BEH + "  x: {type: t_const, priority: true}"), {}, 6,
     "agents.r.behaviors.x.priority", "a number (not true/false)", "the boolean true", None),
    ("hysteresis_true", agent(BEH + "  x: {type: t_const, hysteresis: {on_at: true, off_at: "
                              "0.1}}"), {}, 6, "agents.r.behaviors.x.hysteresis.on_at",
     "a number (not true/false)", "the boolean true", None),
    ("behavior_param_true", agent(BEH + "  x: {type: t_const, params: {value: true}}"), {}, 6,
     "agents.r.behaviors.x.params.value", "a number (not true/false)", "the boolean true", None),
    ("huge_shape", agent("actuators:\n  m: {shape: [1000000000, 1000000000]}"), {}, 6,
     "agents.r.actuators.m.shape", "at most 4 dimensions and 100,000 elements",
     "shape [1000000000, 1000000000]", None),
    # names that clash with the reference syntax (child.sensor, *.sensor, a/b paths)
    ("agent_name_empty", agent("children:\n  '': {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.children.", "a name of letters, digits", "''", None),
    ("agent_name_star", agent("children:\n  '*': {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.children.*", "a name of letters, digits", "'*'", None),
    ("agent_name_dot", agent("children:\n  a.b: {kind: t_node, rate_hz: 100}"), {}, 6,
     "agents.r.children.a.b", "a name of letters, digits", "'a.b'", None),
    ("sensor_name_dot", agent("sensors:\n  s.t: {function: norm_h1, inputs: [x]}"), {}, 6,
     "agents.r.sensors.s.t", "a name of letters, digits", "'s.t'", None),
    ("behavior_name_slash", agent(BEH + "  a/b: {type: t_const}"), {}, 6,
     "agents.r.behaviors.a/b", "a name of letters, digits", "'a/b'", None),
]


from pydantic import BaseModel  # noqa: E402

from framework import register_sensor_function  # noqa: E402


@register_sensor_function("norm_h1")
def norm_h1(v):
    return float(abs(v).sum()) if hasattr(v, "sum") else abs(v)


class ScaleParams(BaseModel):  # a plain pydantic model: NaN/inf still rejected by validation
    gain: float


@register_sensor_function("scale_h1", params=ScaleParams)
def scale_h1(v, params):
    return params.gain * v


def test_at_least_25_cases():
    assert len(CASES) >= 25
    assert len({c[0] for c in CASES}) == len(CASES)


@pytest.mark.parametrize(("case", "text", "files", "line", "path", "expected", "found", "hint"),
                         CASES, ids=[c[0] for c in CASES])
def test_malformed(tmp_path, case, text, files, line, path, expected, found, hint):
    for name, content in files.items():
        (tmp_path / name).write_text(content)
    f = tmp_path / "comp.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError) as ei:
        check_build(load_composition(f, entry_points=False))
    issues = ei.value.issues
    assert len(issues) == 1, "\n".join(map(str, issues))
    (issue,) = issues
    msg = str(issue)
    assert issue.file.endswith(".yaml"), msg
    assert issue.line == line, msg
    from framework.errors import format_path

    assert format_path(issue.path) == path, msg
    assert expected in issue.expected, msg
    assert found in issue.found, msg
    assert issue.suggestion == hint, msg
    col = f":{issue.column}" if issue.column else ""
    assert msg.startswith(f"{issue.file}:{line}{col}: " if line else f"{issue.file}: "), msg
