"""The JSON Schema of the composition format, generated from the pydantic models.

The framework keys come from :mod:`framework.schema`; every registered section (``robot``,
``world``, ``run.physics``) adds its model's schema; every registered behavior type, agent
kind, aggregator and sensor function with a params model adds an ``if type == X then params:
<its Params schema>`` rule, so an editor completes
and checks parameters too. ``jupp schema`` prints it; ``framework/composition.schema.json`` is
the committed copy (a test keeps it equal to the output with the built-in plugins loaded).
"""

from __future__ import annotations

from typing import Any

from framework import registry
from framework.schema import CompositionDecl

SCHEMA_ID = "https://jupp.invalid/composition.schema.json"


def composition_schema(entry_points: bool = True) -> dict[str, Any]:
    if entry_points:
        registry.load_entry_point_plugins()
    schema = CompositionDecl.model_json_schema()
    defs = schema.setdefault("$defs", {})
    props = schema.setdefault("properties", {})
    props["extends"] = {
        "description": "base composition file(s) this file deep-merges over",
        "anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
    }
    for name, model in registry.SECTIONS.items():
        sub = model.model_json_schema(ref_template="#/$defs/{model}")
        defs.update(sub.pop("$defs", {}))
        key = f"section_{name.replace('.', '_')}"
        defs[key] = sub
        parts = name.split(".")
        if len(parts) == 1:
            props[name] = {"$ref": f"#/$defs/{key}"}
        elif parts[0] == "run":
            defs["RunDecl"]["properties"][parts[1]] = {"$ref": f"#/$defs/{key}"}
    beh_rules = []
    for name, cls in registry.BEHAVIORS.items():
        sub = cls.Params.model_json_schema(ref_template="#/$defs/{model}")
        defs.update(sub.pop("$defs", {}))
        beh_rules.append(
            {
                "if": {"properties": {"type": {"const": name}}, "required": ["type"]},
                "then": {"properties": {"params": sub}},
            }
        )
    if beh_rules:
        defs["BehaviorDecl"]["allOf"] = beh_rules
        defs["BehaviorDecl"]["properties"]["type"]["enum"] = registry.BEHAVIORS.names()
    kind_rules = []
    for name, cls in registry.AGENT_KINDS.items():
        sub = cls.Params.model_json_schema(ref_template="#/$defs/{model}")
        defs.update(sub.pop("$defs", {}))
        kind_rules.append(
            {
                "if": {"properties": {"kind": {"const": name}}, "required": ["kind"]},
                "then": {"properties": {"params": sub}},
            }
        )
    if kind_rules:
        defs["AgentDecl"]["allOf"] = kind_rules
        defs["AgentDecl"]["properties"]["kind"]["enum"] = registry.AGENT_KINDS.names()
    sensor_rules = []
    for name, cls in registry.AGGREGATORS.items():
        sub = cls.Params.model_json_schema(ref_template="#/$defs/{model}")
        defs.update(sub.pop("$defs", {}))
        sensor_rules.append(
            {
                "if": {"properties": {"aggregate": {"const": name}}, "required": ["aggregate"]},
                "then": {"properties": {"params": sub}},
            }
        )
    for name, fn in registry.SENSOR_FUNCTIONS.items():
        model = getattr(fn, "params_model", None)
        if model is None:
            continue
        sub = model.model_json_schema(ref_template="#/$defs/{model}")
        defs.update(sub.pop("$defs", {}))
        sensor_rules.append(
            {
                "if": {"properties": {"function": {"const": name}}, "required": ["function"]},
                "then": {"properties": {"params": sub}},
            }
        )
    if sensor_rules:
        defs["SensorDecl"]["allOf"] = sensor_rules
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = SCHEMA_ID
    schema["title"] = "jupp composition"
    return schema
