"""What every param of an agent kind, behavior, aggregator or sensor function means.

One base, :class:`Params`, for the four ``Params`` bases (framework/agent.py, behavior.py,
sensors.py, functions.py), so that a param is described the same way wherever it lives:

* **description**: the pydantic ``Field(description=...)``;
* **unit**: ``Field(..., json_schema_extra=unit("rad"))``, or, when the name ends in one of
  :data:`UNIT_SUFFIXES` (``fade_s``, ``speed_mps``), the unit the name already states, so a
  name and its declared unit can never disagree; ``"1"`` for a dimensionless number;
* **range**: the pydantic bounds (``ge``, ``le``, ...: enforced at load time, a bad value is a
  ``file:line`` error), an enum or a boolean; the items of a tuple or list are bounded one by
  one (:func:`bounded`); a name is ``text`` (checked against what the composition has where it
  is used); a number whose range is another value's (a threshold on whichever sensor a step
  names) says so (:func:`range_of`). A number without bounds is any finite value (NaN and inf
  are refused by the base): no registered param is left so (a test holds every one to it).

Units on values: a param with a unit takes a number in that unit (SI, as the code uses it) or a
string with any unit of the same dimension, as robot files are written (``psi: 1.4 steps/s``,
``fade_s: 500 ms``, ``turn_rps: 20 deg/s``); the string is converted before validation, so the
bounds hold in the declared unit, and a wrong dimension is a load error that names the units
expected. ``jupp describe NAME`` prints all of it (:func:`param_rows`); the JSON Schema shows
the unit in each param's description and accepts both spellings (:func:`params_schema`).
"""

from __future__ import annotations

import typing
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, model_validator
from pydantic.fields import FieldInfo

from framework.errors import invalid
from framework.units import UnitError, dimension_of, in_unit

#: name suffix -> the unit it states (longest suffix first when matching)
UNIT_SUFFIXES: dict[str, str] = {
    "_per_s": "1/s", "_mps2": "m/s2", "_rad_s": "rad/s", "_mps": "m/s", "_rps": "rad/s",
    "_hz": "Hz",
    "_rad": "rad", "_deg": "deg", "_ms": "ms", "_m": "m", "_s": "s", "_n": "N", "_kg": "kg",
}
#: the unit of a param that is not a physical quantity (names, flags, lists of names)
NO_UNIT = ""


def unit(symbol: str) -> dict[str, dict[str, str]]:
    """``Field(..., **unit("rad"))``: declare a param's unit where its name does not say it."""
    return {"json_schema_extra": {"unit": symbol}}


def range_of(words: str) -> dict[str, dict[str, str]]:
    """``Field(..., **range_of("the sensor's"))``: a number whose range is set by another value."""
    return {"json_schema_extra": {"range": words}}


def bounded(lo: float, hi: float, *, open_lo: bool = False) -> Any:
    """A float item type within ``[lo, hi]`` (``(lo, hi]``: ``open_lo``), for the items of a
    tuple or list param: ``tuple[bounded(0, 1), bounded(0, 1)]``."""
    return Annotated[float, Field(gt=lo, le=hi) if open_lo else Field(ge=lo, le=hi)]


def _numeric(annotation: Any) -> bool:
    if annotation in (float, int):
        return True
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    origin = typing.get_origin(annotation)
    return (origin is typing.Union or str(origin) == "<class 'types.UnionType'>") and bool(
        args) and all(a in (float, int) for a in args)


def field_unit(name: str, info: FieldInfo) -> str | None:
    """The declared unit of a param, the unit its name states, or None if neither."""
    extra = info.json_schema_extra
    if isinstance(extra, dict) and "unit" in extra:
        return str(extra["unit"])
    for suffix in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return UNIT_SUFFIXES[suffix]
    return None


class Params(BaseModel):
    """Unknown keys are errors, NaN/inf are refused, values with a unit are converted."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _values_with_units(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        out = None
        for key, value in data.items():
            info = cls.model_fields.get(key) if isinstance(key, str) else None
            if info is None or not isinstance(value, str) or not _numeric(info.annotation):
                continue
            symbol = field_unit(key, info)
            if symbol is None or symbol in ("1", NO_UNIT):
                continue
            try:
                converted = in_unit(value, symbol)
            except UnitError as exc:
                raise invalid(str(exc), repr(value), key=key) from None
            out = dict(data) if out is None else out
            out[key] = converted
        return data if out is None else out


def _type_name(annotation: Any) -> str:
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:  # its values are the range
        return type(typing.get_args(annotation)[0]).__name__
    if origin is typing.Annotated:
        return _type_name(typing.get_args(annotation)[0])
    if origin is typing.Union or str(origin) == "<class 'types.UnionType'>":
        return " | ".join(_type_name(a) for a in typing.get_args(annotation))
    if origin is not None:
        args = ", ".join(_type_name(a) for a in typing.get_args(annotation))
        return f"{getattr(origin, '__name__', str(origin))}[{args}]"
    if annotation is type(None):
        return "null"
    return getattr(annotation, "__name__", str(annotation))


def _range(prop: dict[str, Any], defs: dict[str, Any] | None = None) -> str:
    """The range a property's JSON Schema states (bounds, enum, boolean, the items' ranges),
    else what it is."""
    defs = defs or {}
    if "range" in prop:
        return str(prop["range"])
    if "$ref" in prop:
        model = defs.get(prop["$ref"].rsplit("/", 1)[-1], {})
        return "object: " + ", ".join(model.get("properties", {})) if model else "object"
    alts = [a for a in prop.get("anyOf", []) if a.get("type") != "null"]
    if alts:
        inner = [_range(a, defs) for a in alts]
        return " | ".join(dict.fromkeys(r for r in inner if r))
    lo = (f"[{prop['minimum']:g}" if "minimum" in prop
          else f"({prop['exclusiveMinimum']:g}" if "exclusiveMinimum" in prop else "")
    hi = (f"{prop['maximum']:g}]" if "maximum" in prop
          else f"{prop['exclusiveMaximum']:g})" if "exclusiveMaximum" in prop else "")
    if lo or hi:
        return f"{lo or '(-inf'}, {hi or 'inf)'}"
    if "enum" in prop:
        return "{" + ", ".join(str(v) for v in prop["enum"]) + "}"
    if "const" in prop:
        return str(prop["const"])
    if "prefixItems" in prop:
        parts = [_range(p, defs) for p in prop["prefixItems"]]
        return "(" + ", ".join(parts) + ")"
    items = prop.get("items")
    if isinstance(items, dict):
        return f"list of {_range(items, defs)}"
    if prop.get("type") == "boolean":
        return "true | false"
    if prop.get("type") == "string":
        return "text"
    if prop.get("type") in ("number", "integer"):
        return "any finite"
    return ""


def param_rows(model: type[BaseModel]) -> list[dict[str, Any]]:
    """Every param of ``model``: name, type, unit, range, default, description."""
    schema = model.model_json_schema()
    props, defs = schema.get("properties", {}), schema.get("$defs", {})
    rows = []
    for name, info in model.model_fields.items():
        prop = props.get(name, {})
        numeric = _numeric(info.annotation)
        symbol = field_unit(name, info)
        default = (info.default_factory() if info.default_factory is not None  # type: ignore[call-arg]
                   else info.default)
        if isinstance(default, BaseModel):
            default = default.model_dump()
        rows.append({
            "name": name,
            "type": _type_name(info.annotation),
            "unit": symbol if symbol is not None else (None if numeric else NO_UNIT),
            "range": _range(prop, defs) or ("any" if not numeric else ""),
            "default": None if info.is_required() else default,
            "required": info.is_required(),
            "description": info.description or "",
        })
    return rows


def params_schema(model: type[BaseModel], ref_template: str) -> dict[str, Any]:
    """``model``'s JSON Schema with each param's unit in its description, and a string with
    a unit accepted beside the number where the unit has a dimension (as the loader does)."""
    from framework.units import _json_schema

    schema = model.model_json_schema(ref_template=ref_template)
    for name, prop in schema.get("properties", {}).items():
        info = model.model_fields.get(name)
        if info is None:
            continue
        symbol = field_unit(name, info)
        if symbol and symbol != "1":
            desc = prop.get("description", "")
            prop["description"] = f"{desc} [{symbol}]" if desc else f"[{symbol}]"
        dimension = dimension_of(symbol) if symbol else None
        if dimension is not None and _numeric(info.annotation):
            text = _json_schema(dimension, 1)
            alts = prop.pop("anyOf", None) or [
                {k: prop.pop(k) for k in list(prop) if k not in ("description", "default",
                                                                  "title", "unit")}]
            prop["anyOf"] = [*alts, text]
    return schema
