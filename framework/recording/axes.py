"""Y ranges that give a plot's legend its own band above the data.

The Rerun viewer (0.41) draws a time-series legend inside the plot, in a corner, over whatever
lines pass there; it cannot sit outside. A plot's y range can make room for it: the data keep
the lower part of the plot and the legend (top left) the band above, which no line reaches.
The band follows from the legend's height (one row per series) against the plot's height (how
many plots share the tab's column), for a viewer of the size people use and the screenshots
show (1600 x 1000 px).

Where the data's range comes from, first match wins:

1. the recorded data: a recorder keeps each entity's minimum and maximum (``ScalarBlock``), and
   ``jupp run`` sends the blueprint again at the end of a run with them (``ranges``), so a file
   opened later and a served run show every plot with its band;
2. the quantity's known physical range, exact for what is bounded by definition
   (:data:`KNOWN`: flags 0/1, activations 0..1, the gait's phase -pi..pi, a servo's duty
   -1..1); these hold from the first frame of a live view;
3. neither (a live run before its end, a quantity without a bound): the viewer's automatic
   range, with the legend in its corner.

A plot of one series shows no legend at all: its title names the series (``jupp
alignment_rad · angle [rad]``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import rerun.blueprint as rrb

from framework.recording.families import FLAG, PHASE

#: the range of a family (or, for a batched group's value, the value's name) known a priori
KNOWN: dict[str, tuple[float, float]] = {
    FLAG: (0.0, 1.0),
    "activation": (0.0, 1.0),
    PHASE: (-math.pi, math.pi),
    "duty": (-1.0, 1.0),
}

# Pixel sizes of the viewer's plots (measured on screenshots of Rerun 0.41 at 1600 x 1000): the
# height the tabs give their plot columns, a plot's title bar and time axis, one legend row and
# the legend's frame.
VIEW_PX = 900.0
CHROME_PX = 46.0
LEGEND_ROW_PX = 20.0
LEGEND_FRAME_PX = 12.0
# The legend band takes at most this share of a plot's data area (chosen: with more, the data
# would be squeezed flat; a plot that small is made taller by the layout instead).
MAX_BAND = 0.6
# Margin below and above the data, as a share of its span (a line on the plot's edge is hidden
# by the frame).
PAD = 0.06
# A constant series has no span: it is drawn in the middle of one of this much (a step of a
# counted or enumerated quantity, else a tenth of its value, at least CONSTANT_MIN).
COUNTED = ("state", "count", FLAG)
CONSTANT_MIN = 0.1

Ranges = Mapping[str, tuple[float, float]]


def band(series: int, plot_px: float) -> float:
    """The share of a plot's data area its legend of ``series`` rows takes."""
    data_px = max(plot_px - CHROME_PX, 1.0)
    legend_px = LEGEND_FRAME_PX + LEGEND_ROW_PX * series
    return min(legend_px / data_px, MAX_BAND)


def axis(lo: float, hi: float, series: int, plot_px: float,
         family: str = "") -> rrb.ScalarAxis:
    """A y axis showing ``[lo, hi]`` below a legend band of ``series`` rows (none for one)."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi < lo:
        raise ValueError(f"no data range [{lo}, {hi}]")
    if hi - lo <= 1e-9 * max(1.0, abs(lo)):
        half = 0.5 if family in COUNTED else max(CONSTANT_MIN, 0.1 * abs(lo)) / 2
        lo, hi = lo - half, hi + half
    span = hi - lo
    lo, hi = lo - PAD * span, hi + PAD * span
    f = band(series, plot_px) if series > 1 else 0.0
    top = hi + (hi - lo) * f / (1.0 - f)
    return rrb.ScalarAxis(range=(lo, top), zoom_lock=False)


def data_range(path: str, family: str, ranges: Ranges | None) -> tuple[float, float] | None:
    """The range of the entity at ``path`` of quantity ``family`` (see the module docstring)."""
    if ranges is not None and path in ranges:
        lo, hi = ranges[path]
        if math.isfinite(lo) and math.isfinite(hi):
            known = KNOWN.get(family)
            # a bounded quantity keeps its whole range (a flag that stayed 1 still reads 0..1)
            return (min(lo, known[0]), max(hi, known[1])) if known else (lo, hi)
    return KNOWN.get(family)


def plot_px(rows: float) -> float:
    """The height of a plot in a column of ``rows`` plots of equal share."""
    return VIEW_PX / max(rows, 1.0)
