"""Quantity families: which series share a plot, so no plot mixes bool, m, rad and counts.

An agent's values are stored in one block row (fast to fill, see ``buffers.py``) but logged as
one entity per *family* of its scalar components: ``agents/jupp/sensors/angle`` holds every
``[rad]`` component of the robot's sensors, ``.../sensors/distance`` every ``[m]`` one,
``.../sensors/flag`` the booleans. A family is the component's unit, named by its quantity
(``angle [rad]``), so a plot of one entity has one y unit and one scale.

Where the unit comes from, first match wins:

1. ``dtype: bool`` -> ``flag`` (0/1), ``dtype: int`` -> ``state`` (an enumeration such as
   ``motion``), unit ``count`` -> ``count`` (a counter that climbs to 1000 gets its own plot);
2. the component's field unit (``Fields(x_m="m")``), then the value's ``unit``;
3. the name's unit suffix, the project's naming convention (``pos_rad``, ``vel_rad_s``,
   ``accel_mps2``, ``age_s``).

A phase (a name starting with ``phi``, the paper's symbol: the trunk's central clock
``phi_trunk``) is an angle of its own kind, the family ``phase``: it sweeps -pi..pi every step,
so beside the trunk's attitude (a few hundredths of a radian) it would flatten it to a line.
Components with none of these (a dimensionless ``duty``) form the family ``value``. Why the
unit and not the value: the viewer scales a plot to everything in it, and
values of one unit have comparable ranges; one plot per value would triple the plots.
"""

from __future__ import annotations

from typing import Any

# unit -> quantity (the entity path part and the plot title); one unit per quantity
QUANTITY = {
    "rad": "angle",
    "m": "distance",
    "s": "time",
    "m/s": "velocity",
    "rad/s": "angular_velocity",
    "m/s2": "acceleration",
    "m/s^2": "acceleration",
    "N": "force",
    "N m": "torque",
    "Nm": "torque",
    "V": "voltage",
    "A": "current",
    "Hz": "frequency",
    "count": "count",
}
# name suffix -> unit (longest first, so ``_rad_s`` wins over ``_s``)
_SUFFIX = (
    ("_rad_s", "rad/s"), ("_rps", "rad/s"), ("_mps2", "m/s2"), ("_mps", "m/s"),
    ("_rad", "rad"), ("_m", "m"), ("_s", "s"), ("_hz", "Hz"), ("_n", "N"),
)
FLAG, STATE, VALUE, PHASE = "flag", "state", "value", "phase"


def unit_from_name(name: str) -> str:
    """The unit a name's suffix declares (``vel_rad_s`` -> ``rad/s``), or ``""``."""
    low = name.lower()
    for suffix, unit in _SUFFIX:
        if low.endswith(suffix):
            return unit
    return ""


def family(name: str, spec: Any, field_unit: str | None = None) -> str:
    """The family of one scalar component (see the module docstring for the rules)."""
    dtype = getattr(spec, "dtype", "float") if spec is not None else "float"
    if dtype == "bool":
        return FLAG
    unit = field_unit if field_unit else (getattr(spec, "unit", "") if spec is not None else "")
    if not unit:
        unit = unit_from_name(name)
    if unit == "count":
        return "count"
    if dtype == "int":
        return STATE
    if not unit or unit == "1":
        return VALUE
    if unit == "rad" and name.lower().startswith("phi"):
        return PHASE
    return QUANTITY.get(unit, unit.replace("/", "_per_").replace(" ", "_"))


def families_of(name: str, spec: Any, n: int) -> tuple[str, ...]:
    """Families of the ``n`` scalar components of a value, row-major (fields name the last
    axis, so a ``(2, 3)`` value with fields repeats the three field families twice)."""
    fields = getattr(spec, "fields", None) if spec is not None else None
    if fields and n % len(fields) == 0:
        per = [family(f, spec, u or None) for f, u in fields.items()]
        return tuple(per * (n // len(fields)))
    return (family(name, spec),) * n


def title(fam: str) -> str:
    """A plot title for a family: ``angle [rad]``, ``flags``."""
    units = {q: u for u, q in QUANTITY.items()}
    if fam == FLAG:
        return "flags"
    if fam == PHASE:
        return "phase [rad]"
    if fam in units:
        return f"{fam.replace('_', ' ')} [{units[fam]}]"
    return fam.replace("_", " ")
