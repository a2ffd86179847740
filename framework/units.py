"""Physical quantities with units, as written in robot files and in agent and behavior params.

Why strings with units and not bare numbers: a robot file mixes datasheet figures (200 Ncm,
85 g, 0.20 s/60deg) with geometry in cm and angles in degrees. Writing the unit next to the value
lets the file copy the datasheet literally, and lets the loader catch the classic mistake (a
length where a mass belongs, degrees read as radians) with an error that says what was expected.
Everything is converted to SI (m, kg, s, rad, N m) once, at load time; the simulator never sees a
unit again.

Accepted forms (YAML plain scalars, so no quoting is needed):

- scalar: ``"0.185 m"``, ``"85 g"``, ``"200 Ncm"``, ``"-30 deg"``, ``"1.5 g0"`` (standard gravity)
- vector: ``"0 0.05 -0.02 m"`` or ``"0, 0.05, -0.02 m"`` or ``"(0, 0.05, -0.02) m"``: several
  numbers, one unit at the end that applies to all of them.

A bare number is rejected for every dimensioned value (``expected a length with a unit, e.g.
'0.185 m'``): "every value carries a unit" is checked, not hoped for.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any

# dimension -> {unit: factor to SI}
UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "cm": 0.01, "mm": 0.001},
    "mass": {"kg": 1.0, "g": 0.001},
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
    "torque": {"Nm": 1.0, "Ncm": 0.01, "kgcm": 9.80665 * 0.01},
    "angular_velocity": {
        "rad/s": 1.0,
        "deg/s": math.pi / 180.0,
        "rpm": 2.0 * math.pi / 60.0,
        # servo datasheets give the time for 60 degrees of travel: value is seconds, inverted below
        "s/60deg": -1.0,
    },
    "time": {"s": 1.0, "ms": 0.001},
    "frequency": {"Hz": 1.0},
    "acceleration": {"m/s2": 1.0, "g0": 9.80665},
    "inertia": {"kgm2": 1.0, "gcm2": 1e-7},
    "rotational_damping": {"Nms/rad": 1.0},
    "velocity": {"m/s": 1.0, "cm/s": 0.01},
    "ratio": {"%": 0.01, "1": 1.0},
    "force": {"N": 1.0},
    # the gait's step frequency psi (the paper's unit)
    "step_rate": {"steps/s": 1.0},
}

EXAMPLES = {
    "length": "0.185 m",
    "mass": "85 g",
    "angle": "30 deg",
    "torque": "200 Ncm",
    "angular_velocity": "0.20 s/60deg",
    "time": "12 ms",
    "frequency": "180 Hz",
    "acceleration": "1.5 g0",
    "inertia": "2e-3 kgm2",
    "rotational_damping": "0.1 Nms/rad",
    "velocity": "1 m/s",
    "ratio": "10 %",
    "force": "40 N",
    "step_rate": "1.4 steps/s",
}


def dimension_of(unit: str) -> str | None:
    """The dimension whose table has ``unit`` (``"cm"`` -> ``"length"``), or None."""
    return next((d for d, us in UNITS.items() if unit in us), None)


def in_unit(raw: str, unit: str) -> float:
    """``raw`` (``"14 cm/s"``) as a number in ``unit`` (``"m/s"``: 0.14); UnitError if its
    unit is of another dimension, or if ``unit`` is in no table (then only a number goes)."""
    dimension = dimension_of(unit)
    if dimension is None:
        raise UnitError(f"a number (in {unit})")
    factor = UNITS[dimension][unit]
    return parse_quantity(raw, dimension) / factor if factor > 0 else parse_quantity(raw, dimension)

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY = re.compile(
    rf"^\s*\(?\s*((?:{_NUMBER})(?:\s*[,\s]\s*{_NUMBER})*)\s*\)?\s*([A-Za-z%/0-9.]+)\s*$"
)


class UnitError(ValueError):
    """A value's unit is missing or of the wrong dimension. The message says what was expected."""


def _split(text: str) -> tuple[list[float], str]:
    m = _QUANTITY.match(text)
    if not m:
        raise UnitError("numbers followed by one unit, e.g. '0 0.05 -0.02 m'")
    numbers = [float(x) for x in re.split(r"[,\s]+", m.group(1).strip()) if x]
    return numbers, m.group(2)


def _convert(value: float, dimension: str, unit: str) -> float:
    factor = UNITS[dimension][unit]
    if factor < 0:  # "s/60deg": time per 60 degrees of travel -> rad/s
        if value <= 0:
            raise UnitError("a positive time per 60 degrees of travel")
        return (math.pi / 3.0) / value
    return value * factor


def _describe(dimension: str) -> str:
    units = ", ".join(UNITS[dimension])
    example = EXAMPLES.get(dimension, "")
    what = dimension.replace("_", " ")
    article = "an" if what[0] in "aeiou" else "a"
    return f"{article} {what} with a unit ({units}), e.g. {example!r}"


def parse_quantity(raw: object, dimension: str) -> float:
    """One value of ``dimension`` in SI units from a string such as ``"18.5 cm"``."""
    values = parse_vector(raw, dimension)
    if len(values) != 1:
        raise UnitError(f"one value: {_describe(dimension)} (found {len(values)} numbers)")
    return values[0]


def parse_vector(raw: object, dimension: str, length: int | None = None) -> list[float]:
    """Several values of one ``dimension`` in SI units from ``"0 0.05 -0.02 m"``."""
    if isinstance(raw, bool) or not isinstance(raw, str):
        raise UnitError(f"{_describe(dimension)} (this value has no unit)")
    numbers, unit = _split(raw)
    if unit not in UNITS[dimension]:
        other = next((d for d, us in UNITS.items() if unit in us), None)
        hint = f"; {unit!r} is a unit of {other.replace('_', ' ')}" if other else ""
        raise UnitError(f"{_describe(dimension)}{hint}")
    if length is not None and len(numbers) != length:
        raise UnitError(f"{length} numbers then a unit ({dimension}); this has {len(numbers)}")
    out = [_convert(v, dimension, unit) for v in numbers]
    if not all(math.isfinite(v) for v in out):  # "1e999 m" parses as inf
        raise UnitError(f"finite numbers: {_describe(dimension)}")
    return out


def _json_schema(dimension: str, length: int | None) -> dict[str, object]:
    units = "|".join(re.escape(u) for u in UNITS[dimension])
    numbers = rf"{_NUMBER}(?:\s*[,\s]\s*{_NUMBER})*" if length != 1 else _NUMBER
    return {
        "type": "string",
        "pattern": rf"^\s*\(?\s*{numbers}\s*\)?\s*(?:{units})\s*$",
        "description": (_describe(dimension) if length == 1
                        else f"{length or 'several'} numbers, then {_describe(dimension)}"),
    }


def quantity_type(dimension: str) -> Any:
    """``Annotated[float, ...]``: one value with a unit in YAML, SI float in Python.

    The JSON Schema of the composition format shows it as a string with the accepted units."""
    from pydantic import BeforeValidator, WithJsonSchema

    return Annotated[float, BeforeValidator(lambda v: parse_quantity(v, dimension)),
                     WithJsonSchema(_json_schema(dimension, 1))]


def vector_type(dimension: str, length: int | None = None) -> Any:
    """``Annotated[list[float], ...]``: ``length`` values and one unit, SI floats in Python."""
    from pydantic import BeforeValidator, WithJsonSchema

    return Annotated[list[float], BeforeValidator(lambda v: parse_vector(v, dimension, length)),
                     WithJsonSchema(_json_schema(dimension, length))]


def refuse_bool_numbers(model: Any, data: object) -> object:
    """A model's before-validator: ``true`` given to a plain ``float``/``int`` field is a
    mistake, not 1 (YAML reads it as a bool, Python a bool as 1); the error names the key."""
    from framework.errors import invalid

    if isinstance(data, dict):
        for k, v in data.items():
            f = model.model_fields.get(k) if isinstance(k, str) else None
            if isinstance(v, bool) and f is not None and f.annotation in (float, int):
                raise invalid("a number (not true/false)", f"the boolean {str(v).lower()}", key=k)
    return data
