"""The JSON Schema of the composition format, generated from the pydantic models.

The framework keys come from :mod:`framework.schema`; every registered section (``robot``,
``world``, ``run.physics``) adds its model's schema; every registered behavior type, agent
kind, aggregator and sensor function with a params model adds an ``if type == X then params:
<its Params schema>`` rule, so an editor completes
and checks parameters too. ``jupp schema`` prints it; ``framework/composition.schema.json`` is
the committed copy (a test keeps it equal to the output with the built-in plugins loaded).

The schema describes files *as written*, not the merged result: a demo that ``extends:`` the
robot file states only what it changes (``dribble: {enabled: true}`` without a ``type``), so no
key is required anywhere; the required keys, the one-of rules (``rate_hz`` or ``period_s``)
and the names of the tree hold for the merged composition, which ``jupp check`` validates.
Everything a value can be wrong about by itself (unknown keys, types, ranges, units, registered
names, per-type params) is still checked, so an editor flags a typo on the line it is on. An
entry of a named map (an agent, a behavior, a team, ...) may be ``!delete``, which removes the
entry a base file defines; an editor configured with ``customTags: ["!delete scalar"]`` sees it
as null, so the schema allows null there (:func:`_deletable`); the loader refuses a plain null.

The default dialect is JSON Schema draft-07, the one editors support best (VS Code's YAML
extension warns on 2020-12's ``prefixItems``); ``draft="2020-12"`` gives the same schema in the
newer dialect. Pydantic emits 2020-12; :func:`_to_draft07` rewrites the two constructs that
differ (``$defs`` -> ``definitions``, ``prefixItems`` -> array-form ``items``).
"""

from __future__ import annotations

from typing import Any

from framework import registry
from framework.params import params_schema
from framework.schema import CompositionDecl

#: a URN, not a URL: the schema is published as a file of the package (and by ``jupp
#: schema``), not on a web server; the version changes with the package's, so an editor's cache
#: never mixes two formats
SCHEMA_ID = "urn:jupp:composition:0.1.0"
DRAFTS = {
    "07": "http://json-schema.org/draft-07/schema#",
    "2020-12": "https://json-schema.org/draft/2020-12/schema",
}


def composition_schema(entry_points: bool = True, draft: str = "07") -> dict[str, Any]:
    """The composition format's JSON Schema for files as written, in ``draft`` (see DRAFTS)."""
    if draft not in DRAFTS:
        raise ValueError(f"draft: one of {', '.join(DRAFTS)}, not {draft!r}")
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
        sub = params_schema(cls.Params, "#/$defs/{model}")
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
        sub = params_schema(cls.Params, "#/$defs/{model}")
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
        sub = params_schema(cls.Params, "#/$defs/{model}")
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
        sub = params_schema(model, "#/$defs/{model}")
        defs.update(sub.pop("$defs", {}))
        sensor_rules.append(
            {
                "if": {"properties": {"function": {"const": name}}, "required": ["function"]},
                "then": {"properties": {"params": sub}},
            }
        )
    if sensor_rules:
        defs["SensorDecl"]["allOf"] = sensor_rules
    schema = _deletable(_as_written(schema))
    if draft == "07":
        schema = _to_draft07(schema)
    schema["$schema"] = DRAFTS[draft]
    schema["$id"] = SCHEMA_ID
    schema["title"] = "jupp composition"
    return schema


#: keywords whose value maps names to schemas (a property may be called ``required``)
_MAPS = ("properties", "patternProperties", "$defs", "definitions")


def _as_written(node: Any, in_if: bool = False, is_map: bool = False) -> Any:
    """Drop ``required`` everywhere except inside ``if`` (where it selects a per-type rule)."""
    if isinstance(node, list):
        return [_as_written(v, in_if) for v in node]
    if not isinstance(node, dict):
        return node
    return {k: _as_written(v, in_if or k == "if", not is_map and k in _MAPS)
            for k, v in node.items() if in_if or is_map or k != "required"}


_DELETE = {"type": "null", "description": "!delete: remove the entry a base file defines"}


def _deletable(node: Any, is_map: bool = False) -> Any:
    """Every named map's entries (``additionalProperties`` that name a definition) also take
    ``!delete``, null as an editor sees it."""
    if isinstance(node, list):
        return [_deletable(v) for v in node]
    if not isinstance(node, dict):
        return node
    out = {k: _deletable(v, not is_map and k in _MAPS) for k, v in node.items()}
    extra = out.get("additionalProperties")
    if not is_map and isinstance(extra, dict) and "$ref" in extra:
        out["additionalProperties"] = {"anyOf": [extra, _DELETE]}
    return out


def _to_draft07(node: Any, is_map: bool = False) -> Any:
    """2020-12 -> draft-07: ``$defs`` -> ``definitions`` (and every ``$ref`` to them);
    ``prefixItems: [...]`` + ``items: false`` -> ``items: [...]`` + ``additionalItems``."""
    if isinstance(node, list):
        return [_to_draft07(v) for v in node]
    if not isinstance(node, dict):
        return node
    out: dict[str, Any] = {}
    for k, v in node.items():
        if is_map:
            out[k] = _to_draft07(v)
        elif k == "$defs":
            out["definitions"] = _to_draft07(v, is_map=True)
        elif k == "$ref" and isinstance(v, str):
            out[k] = v.replace("#/$defs/", "#/definitions/")
        elif k == "prefixItems":
            out["items"] = _to_draft07(v)
            rest = node.get("items", True)
            out["additionalItems"] = _to_draft07(rest)
        elif k == "items" and "prefixItems" in node:
            continue
        else:
            out[k] = _to_draft07(v, is_map=k in _MAPS)
    return out
