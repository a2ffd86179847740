"""The published JSON Schema: committed copy in sync, and it accepts/rejects like the loader."""

from __future__ import annotations

import subprocess
import sys

import fw_helpers  # noqa: F401  (registers t_* names)
import jsonschema
import pytest
import yaml

from framework.check import SCHEMA_FILE
from framework.jsonschema import composition_schema


def test_committed_schema_equals_jupp_schema_output():
    # a fresh process: the schema must not depend on what other tests registered
    out = subprocess.run([sys.executable, "-m", "jupp", "schema"], capture_output=True,
                         text=True, check=True).stdout
    assert out == SCHEMA_FILE.read_text(), (
        "framework/composition.schema.json is stale: run `jupp schema --write`")


GOOD = """
run: {duration_s: 3, seed: 2}
templates:
  j: &j {kind: t_node, rate_hz: 180}
agents:
  robot:
    kind: t_node
    period_s: 0.024
    params: {signal: const, value: 1.0}
    sensors:
      m: {aggregate: mean, source: leg.x}
    actuators:
      cmd: {shape: [3], unit: m/s}
    behaviors:
      walk: {type: t_const, params: {a: 0.5}, hysteresis: {on_at: 0.6, off_at: 0.2}}
      kick: {type: t_motion, params: {schedule: [[0, 1]]}, inhibits: [walk]}
    children:
      leg: *j
"""


@pytest.fixture(scope="module")
def validator():
    schema = composition_schema(entry_points=False)
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def test_schema_accepts_a_valid_composition(validator):
    errors = list(validator.iter_errors(yaml.safe_load(GOOD)))
    assert errors == []


@pytest.mark.parametrize(("old", "new"), [
    ("run: {duration_s: 3", "run: {duraton_s: 3"),  # unknown key
    ("period_s: 0.024", "period_s: fast"),  # wrong type
    ("params: {a: 0.5}", "params: {aa: 0.5}"),  # unknown behavior param (per-type rule)
    ("type: t_const", "type: t_cnst"),  # unregistered behavior
    ("kind: t_node\n    period", "kind: t_nod\n    period"),  # unregistered kind
    ("params: {signal: const, value: 1.0}", "params: {signal: const, valu: 1.0}"),  # kind params
    ("on_at: 0.6", "on_at: 1.6"),  # out of range
])
def test_schema_rejects_what_the_loader_rejects(validator, old, new):
    bad = GOOD.replace(old, new, 1)
    assert bad != GOOD
    assert list(validator.iter_errors(yaml.safe_load(bad)))


def test_schema_checks_aggregator_and_sensor_function_params(validator):
    import test_fw_aggregation  # noqa: F401  (registers t_count, t_gain)

    schema = composition_schema(entry_points=False)
    v = jsonschema.Draft7Validator(schema)
    ok = {"agents": {"a": {"kind": "t_node", "period_s": 0.01, "sensors": {
        "c": {"aggregate": "t_count", "source": "b.x", "params": {"scale": 2.0}},
        "g": {"function": "t_gain", "inputs": ["x"], "params": {"k": 1.0}}}}}}
    assert list(v.iter_errors(ok)) == []
    ok["agents"]["a"]["sensors"]["c"]["params"] = {"scal": 2.0}
    assert list(v.iter_errors(ok))
    ok["agents"]["a"]["sensors"]["c"]["params"] = {}
    ok["agents"]["a"]["sensors"]["g"]["params"] = {"k": "big"}
    assert list(v.iter_errors(ok))


PARTIAL = """
extends: base.yaml
agents:
  robot:
    rate_hz: 50
    period_s: null
    behaviors:
      walk: {enabled: false}
      kick: {params: {schedule: [[0, 2]]}}
"""


def test_schema_accepts_a_partial_file_that_extends_another(validator):
    # no kind, no type: the required keys hold for the merged result (jupp check), not here
    assert list(validator.iter_errors(yaml.safe_load(PARTIAL))) == []
    bad = PARTIAL.replace("enabled: false", "enabeld: false")
    assert list(validator.iter_errors(yaml.safe_load(bad)))


def test_schema_is_draft07_with_a_real_id_and_2020_12_on_request():
    import json

    schema = composition_schema(entry_points=False)
    assert schema["$schema"] == "http://json-schema.org/draft-07/schema#"
    assert ".invalid" not in schema["$id"] and schema["$id"].startswith("urn:jupp:")
    text = json.dumps(composition_schema(entry_points=True))
    assert "prefixItems" not in text and "$defs" not in text
    new = composition_schema(entry_points=True, draft="2020-12")
    jsonschema.Draft202012Validator.check_schema(new)
    v = jsonschema.Draft202012Validator(new)
    assert list(v.iter_errors(yaml.safe_load(GOOD.replace("t_", "")))) != []  # names checked
    assert list(v.iter_errors({"agents": {"a": {"rate_hz": 10}}})) == []
