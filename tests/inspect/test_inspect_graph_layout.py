"""The hierarchy graph's layout (framework/recording/graph.py): labels that do not overlap.

The viewer draws each node as its label in a box of fixed pixel size and fits the whole graph
into the view; this test places the boxes the same way for the overview's graph view at 1600 x
1000 px (measured on screenshots: ~800 x 640 px, ~4.4 px per character, 19 px high) and checks
the striker's graph: no agent or behavior label touches another or an inhibition mark.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from framework.recording.graph import INHIBIT_LABEL, HierarchyGraph, inhibit_node_id
from framework.recording.layout import describe

ROOT = Path(__file__).resolve().parents[2]
VIEW_PX = (800.0, 640.0)
MARGIN_PX = (120.0, 40.0)  # the viewer leaves room for the outermost labels


def _boxes(g: HierarchyGraph) -> np.ndarray:
    p = np.asarray(g.positions, dtype=float)
    lo, hi = p.min(axis=0), p.max(axis=0)
    scale = min((VIEW_PX[0] - MARGIN_PX[0]) / (hi[0] - lo[0]),
                (VIEW_PX[1] - MARGIN_PX[1]) / (hi[1] - lo[1]))
    xy = (p - lo) * scale
    w = np.array([4.4 * len(label) + 10.0 for label in g.labels])
    return np.column_stack([xy[:, 0] - w / 2, xy[:, 1] - 9.5, xy[:, 0] + w / 2, xy[:, 1] + 9.5])


def test_the_striker_graph_has_no_overlapping_labels():
    from sim.session import Session

    g = HierarchyGraph(describe(Session(ROOT / "demos" / "striker.yaml", seed=0).runtimes[0]))
    b = _boxes(g)
    marks = [lab == INHIBIT_LABEL for lab in g.labels]
    assert sum(marks) >= 10  # the robot layer's inhibitions are drawn
    bad = []
    for i in range(len(b)):
        for j in range(i + 1, len(b)):
            if marks[i] and marks[j]:
                continue  # two marks may touch: both are the same red sign
            if b[i, 0] < b[j, 2] and b[j, 0] < b[i, 2] and b[i, 1] < b[j, 3] and b[j, 1] < b[i, 3]:
                bad.append((g.labels[i], g.labels[j]))
    assert not bad, bad


def test_inhibitions_are_marked_and_parent_edges_are_not():
    from sim.session import Session

    g = HierarchyGraph(describe(Session(ROOT / "demos" / "striker.yaml", seed=0).runtimes[0]))
    mark_ids = {i for i, lab in zip(g.ids, g.labels, strict=True) if lab == INHIBIT_LABEL}
    for src, dst in g.inhibits:  # every inhibition runs through its red mark
        mark = inhibit_node_id(src, dst)
        assert mark in mark_ids and (src, mark) in g.edges and (mark, dst) in g.edges
    tree = [(a, b) for a, b in g.edges if a not in mark_ids and b not in mark_ids]
    assert all((a, b) not in g.inhibits for a, b in tree)  # no inhibition drawn as a tree edge
