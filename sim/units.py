"""Physical quantities with units: the parser lives in :mod:`framework.units` (agent and
behavior params take units too, and the framework never imports the simulator); the robot
and world schemas import it from here, beside the rest of the simulator's schema code."""

from framework.units import (  # noqa: F401  (re-exported)
    EXAMPLES,
    UNITS,
    UnitError,
    parse_quantity,
    parse_vector,
    quantity_type,
    refuse_bool_numbers,
    vector_type,
)
