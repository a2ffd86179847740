"""Read an .rrd back into plain Python for assertions (tests only).

``read_recording(path)`` merges every chunk of the recording store into
``{entity_path: {component: (t_ns: np.ndarray | None, values: list)}}``; static data has
``t_ns = None``. Rows are sorted by time so a test can look a value up at a simulated instant.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from rerun.chunk import RrdReader

from framework.recording.paths import TIMELINE


def _entity(path: str) -> str:
    return path.lstrip("/")


def read_recording(path: str | Path) -> dict[str, dict[str, tuple[np.ndarray | None, list[Any]]]]:
    parts: dict[str, dict[str, list[tuple[np.ndarray | None, list[Any]]]]] = defaultdict(
        lambda: defaultdict(list)
    )
    for chunk in RrdReader(path).stream():
        rb = chunk.to_record_batch()
        ent = _entity(chunk.entity_path)
        t = None
        if TIMELINE in rb.schema.names:
            t = rb.column(TIMELINE).cast(pa.int64()).to_numpy()
        for f in rb.schema:
            if f.name in (TIMELINE, "rerun.controls.RowId") or pa.types.is_timestamp(f.type):
                continue
            if pa.types.is_duration(f.type) or (pa.types.is_integer(f.type) and ":" not in f.name):
                continue  # other timelines (log_tick, ...)
            parts[ent][f.name].append((t, rb.column(f.name).to_pylist()))
    out: dict[str, dict[str, tuple[np.ndarray | None, list[Any]]]] = {}
    for ent, comps in parts.items():
        out[ent] = {}
        for comp, pieces in comps.items():
            if all(p[0] is None for p in pieces):
                out[ent][comp] = (None, [v for p in pieces for v in p[1]])
                continue
            ts = np.concatenate([p[0] for p in pieces if p[0] is not None])
            vals = [v for p in pieces if p[0] is not None for v in p[1]]
            order = np.argsort(ts, kind="stable")
            out[ent][comp] = (ts[order], [vals[i] for i in order])
    return out


def at(series: tuple[np.ndarray | None, list[Any]], t_ns: int) -> Any:
    """The value logged exactly at ``t_ns`` (KeyError if none was)."""
    ts, vals = series
    assert ts is not None, "static component has no time"
    i = int(np.searchsorted(ts, t_ns))
    if i >= len(ts) or ts[i] != t_ns:
        raise KeyError(f"nothing logged at t_ns={t_ns}")
    return vals[i]


def latest_at(series: tuple[np.ndarray | None, list[Any]], t_ns: int) -> Any:
    """The value the viewer shows at ``t_ns``: the last one logged at or before it."""
    ts, vals = series
    assert ts is not None, "static component has no time"
    i = int(np.searchsorted(ts, t_ns, side="right")) - 1
    if i < 0:
        raise KeyError(f"nothing logged at or before t_ns={t_ns}")
    return vals[i]


def blueprint_chunks(path: str | Path) -> list[pa.RecordBatch]:
    """Record batches of the file's blueprint store (empty list if there is none)."""
    r = RrdReader(path)
    bps = r.blueprints()
    if not bps:
        return []
    return [c.to_record_batch() for c in r.stream(store=bps[0])]


def blueprint_strings(path: str | Path, component: str) -> list[str]:
    """All values of a string component (e.g. ``ContainerBlueprint:display_name``)."""
    out: list[str] = []
    for rb in blueprint_chunks(path):
        if component in rb.schema.names:
            for row in rb.column(component).to_pylist():
                out += [v for v in (row or []) if isinstance(v, str)]
    return out


def blueprint_containers(path: str | Path) -> dict[str, list[str]]:
    """Container display name -> the space origins of the views directly inside it."""
    comps: dict[str, dict[str, Any]] = defaultdict(dict)
    for rb in blueprint_chunks(path):
        ent = rb.schema.metadata.get(b"rerun:entity_path", b"").decode().lstrip("/")
        for name in rb.schema.names:
            if ":" in name:
                vals = rb.column(name).to_pylist()
                if vals and vals[-1] is not None:
                    comps[ent][name] = vals[-1]
    out: dict[str, list[str]] = {}
    for ent, c in comps.items():
        if not ent.startswith("container/") or "ContainerBlueprint:display_name" not in c:
            continue
        origins = []
        for child in c.get("ContainerBlueprint:contents", []):
            origin = comps.get(child, {}).get("ViewBlueprint:space_origin")
            if origin:
                origins.append(origin[0])
        out[c["ContainerBlueprint:display_name"][0]] = origins
    return out
