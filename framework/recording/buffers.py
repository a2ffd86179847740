"""Column buffers: how values reach Rerun without one logging call per value per tick.

Rerun's per-call cost (a Python->Rust crossing, an Arrow batch, a chunk) dwarfs copying a float,
so the recorder never calls ``rr.log`` on the tick path. Instead each agent owns one
``ScalarBlock``: a preallocated ``(capacity, width)`` float64 matrix whose columns are the agent's
series laid side by side (sensor after sensor, then actuators, then activations), plus an int64
time column. A tick writes one row in place (numpy slice assignment, no allocation); when the block
is full, or the run ends, or a live viewer asks for freshness, ``flush`` sends every entity's
columns with one ``rr.send_columns`` each, covering ``capacity`` ticks at once.

Flush policy (why a fixed row capacity): a block covering ~1-2 s of simulated time yields chunks
of a few hundred rows, big enough that the per-call overhead vanishes and small enough that a live
viewer (``--serve``/``--viewer``) lags by at most that much; the recorder additionally flushes on
a wall-clock interval when streaming live. The same block sizes are used for files and live
streams so both produce the same recording.

Repeated values (``drop_repeats``, the ``default`` detail level): a row of an entity that equals
both its neighbours is not sent. This is lossless for everything the viewer shows: a dropped
row equals the previous row, so the latest-at value at any time is unchanged, and the last row
of a constant run is kept, so a line plot stays flat up to the next change instead of ramping.
Activations, flags, percept ages and idle limbs are constant most of the time, so this removes
about a fifth of the values of a demo at no loss. The comparison runs once per flush on the
whole block (numpy), never per tick. NaN never equals itself, so gaps are always kept.

``EventColumns`` does the same for sparse data (text log lines, graph node states): rows are
appended to Python lists (they happen on changes, not on every tick) and sent in one call.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import rerun as rr

from framework.recording.paths import TIMELINE

# Line colours of a plot, in series order (matplotlib's tab10: distinct, colour-blind aware).
SERIES_RGB = (
    (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
    (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207),
)


def time_column(t_ns: np.ndarray) -> rr.TimeColumn:
    """The ``sim_time`` index of a column batch (exact integer nanoseconds)."""
    return rr.TimeColumn(TIMELINE, duration=t_ns.astype("timedelta64[ns]"))


@dataclass(frozen=True)
class Series:
    """One entity of a block: its path, the series names (legend) and its columns: the slice
    from ``start``, or the column indices ``cols`` (an entity of one quantity family gathers
    its columns from a row laid out value by value, see ``families.py``)."""

    path: str
    names: tuple[str, ...]
    start: int
    cols: tuple[int, ...] | None = None

    @property
    def width(self) -> int:
        return len(self.names)

    @property
    def stop(self) -> int:
        return self.start + len(self.names)


class ScalarBlock:
    """Time-indexed rows of several scalar entities that are sampled together.

    ``add`` declares entities, ``finalize`` allocates; ``row(t_ns)`` returns the next row (a
    view) for the caller to fill in place; ``flush(rec)`` sends and empties the block.
    """

    def __init__(self, capacity: int, *, drop_repeats: bool = False) -> None:
        if capacity < 1:
            raise ValueError(f"ScalarBlock capacity must be >= 1, got {capacity}")
        self.capacity = int(capacity)
        self.series: list[Series] = []
        self._width = 0
        self.t_ns = np.empty(self.capacity, dtype=np.int64)
        self.values = np.empty((self.capacity, 0))
        self.n = 0
        self.rows_sent = 0
        self.drop_repeats = bool(drop_repeats)
        self.values_sent = 0  # scalars actually sent (after dropping repeats): benchmark figure
        # every column's minimum and maximum so far (NaN: none yet), updated once per flush:
        # the blueprint's y ranges at the end of a run (axes.py)
        self.lo = np.empty(0)
        self.hi = np.empty(0)

    def add(self, path: str, names: Sequence[str], *, share: Series | None = None) -> Series:
        """Declare an entity with ``len(names)`` series; returns its column slice.

        ``share``: the entity shows the same columns as an earlier one (a group's behaviors,
        logged under every member); no storage is added and the row is filled once.
        """
        if self.n or self.values.shape[1]:
            raise RuntimeError("ScalarBlock.add after finalize")
        if not names:
            raise ValueError(f"entity {path!r} needs at least one series")
        if share is not None:
            if len(names) != share.width:
                raise ValueError(f"entity {path!r} shares {share.path!r} of another width")
            s = Series(path, tuple(str(n) for n in names), share.start)
            self.series.append(s)
            return s
        s = Series(path, tuple(str(n) for n in names), self._width)
        self.series.append(s)
        self._width = s.stop
        return s

    def reserve(self, width: int) -> int:
        """Storage for ``width`` columns that no entity shows as laid out (``add_view`` shows
        them regrouped); returns the first column."""
        if self.n or self.values.shape[1]:
            raise RuntimeError("ScalarBlock.reserve after finalize")
        start = self._width
        self._width += int(width)
        return start

    def add_view(self, path: str, names: Sequence[str], cols: Sequence[int]) -> Series:
        """Declare an entity showing the columns ``cols`` (any order, gathered at flush, never
        on the tick path)."""
        cols = tuple(int(c) for c in cols)
        if len(cols) != len(names) or not cols:
            raise ValueError(f"entity {path!r}: {len(names)} names for {len(cols)} columns")
        if cols == tuple(range(cols[0], cols[0] + len(cols))):
            s = Series(path, tuple(str(n) for n in names), cols[0])  # contiguous: a slice
        else:
            s = Series(path, tuple(str(n) for n in names), cols[0], cols)
        self.series.append(s)
        return s

    def finalize(self) -> np.ndarray:
        """Allocate the storage after the last ``add``; returns the (capacity, width) matrix.

        Callers may keep views of it (strided column views filled in place per tick); it is
        never reallocated afterwards.
        """
        if self.values.shape[1] != self._width:
            if self.n:
                raise RuntimeError("ScalarBlock.finalize after rows were written")
            self.values = np.zeros((self.capacity, self._width))
            self.lo = np.full(self._width, np.nan)
            self.hi = np.full(self._width, np.nan)
        return self.values

    @property
    def width(self) -> int:
        return self._width

    @property
    def full(self) -> bool:
        return self.n == self.capacity

    def row(self, t_ns: int) -> np.ndarray:
        """The row for simulated time ``t_ns`` (a view into the block); the caller fills it."""
        i = self.n
        if i == 0 and self.values.shape[1] != self._width:
            self.finalize()
        self.t_ns[i] = t_ns
        self.n = i + 1
        return self.values[i]

    def log_static(self, rec: rr.RecordingStream) -> None:
        """Series names and colours once per entity, so the viewer's legend names every line
        and the lines of one plot are told apart (the viewer's automatic colours come from
        the entity path and often repeat within one entity)."""
        for s in self.series:
            if len(s.names) == 1:  # alone in its entity: the viewer's colour, from the path
                rec.log(s.path, rr.SeriesLines(names=list(s.names)), static=True)
                continue
            colors = [SERIES_RGB[i % len(SERIES_RGB)] for i in range(len(s.names))]
            rec.log(s.path, rr.SeriesLines(names=list(s.names), colors=colors), static=True)

    def flush(self, rec: rr.RecordingStream) -> None:
        """Send every entity's buffered columns (one ``send_columns`` each), then empty."""
        n = self.n
        if n == 0:
            return
        t = self.t_ns[:n]
        times = [time_column(t)]
        # fmin/fmax skip NaN (a gap), so a column's range is that of its finite values
        np.fmin(self.lo, np.fmin.reduce(self.values[:n], axis=0), out=self.lo)
        np.fmax(self.hi, np.fmax.reduce(self.values[:n], axis=0), out=self.hi)
        for s in self.series:
            values = (self.values[:n, s.start : s.stop] if s.cols is None
                      else self.values[:n, s.cols])
            index = times
            if self.drop_repeats and n > 2:
                keep = changed_rows(values)
                if not keep.all():
                    values = values[keep]
                    index = [time_column(t[keep])]
            rec.send_columns(s.path, indexes=index, columns=rr.Scalars.columns(scalars=values))
            self.values_sent += values.size
        self.rows_sent += n
        self.n = 0


def series_ranges(block: ScalarBlock) -> dict[str, tuple[float, float]]:
    """Entity path -> (min, max) of everything ``block`` has sent (flush first); entities with
    no finite value are left out."""
    out = {}
    for s in block.series:
        cols = list(s.cols) if s.cols is not None else slice(s.start, s.stop)
        lo, hi = np.fmin.reduce(block.lo[cols]), np.fmax.reduce(block.hi[cols])
        if np.isfinite(lo) and np.isfinite(hi):
            out[s.path] = (float(lo), float(hi))
    return out


def changed_rows(values: np.ndarray) -> np.ndarray:
    """Rows to keep of a ``(n, ...)`` block: all but those equal to both neighbours.

    The first and last rows are always kept (a block's neighbours in the file are unknown).
    """
    n = len(values)
    keep = np.ones(n, dtype=bool)
    if n > 2:
        flat = values.reshape(n, -1)
        same = np.all(flat[1:] == flat[:-1], axis=1)  # same[i]: row i + 1 equals row i
        keep[1:-1] = ~(same[:-1] & same[1:])
    return keep


class EventColumns:
    """Sparse rows for one entity (text log, graph states), sent as one column batch."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.t_ns: list[int] = []
        self.rows: list[dict[str, object]] = []

    def __len__(self) -> int:
        return len(self.t_ns)

    def append(self, t_ns: int, **row: object) -> None:
        self.t_ns.append(t_ns)
        self.rows.append(row)

    def take(self) -> tuple[np.ndarray, list[dict[str, object]]]:
        t, rows = np.asarray(self.t_ns, dtype=np.int64), self.rows
        self.t_ns, self.rows = [], []
        return t, rows
