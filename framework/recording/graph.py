"""The agent hierarchy as a Rerun graph whose nodes light up with the active behaviors.

Nodes: one per agent (``robot/leg_left``) and one per behavior (``robot/leg_left:gait``); the
joints of a limb that have no behaviors are one node (``6 joints``: their 19 names made the
graph so tall that every label became unreadably small, and the joints tab names them). Edges
(static, directed): parent agent -> child agent, agent -> each of its behaviors, and inhibitor
-> inhibited behavior drawn through a node labelled ``-|`` in red near the inhibited end, so an
inhibition reads as a red inhibition mark at its head, unlike a tree edge. (Rerun 0.41 draws
every edge in one colour and keeps a graph's nodes per entity: an edge may only join nodes of
its own entity, and a second graph entity is framed as a separate graph, so the inhibitions are
marked by nodes, in the one ``hierarchy`` entity.) Positions are a fixed tree layout (depth down
the y axis, leaves spread along x), the same in every run, not wobbling as a force layout would.
Behaviors that inhibit each other sit on a ring (an ellipse open at the top, where their
agent's edges enter) below their agent, so the inhibition edges are chords that bend away from
every other label; each depth's row starts below the lowest ring of the row above. An
inhibition's red mark sits a fixed distance before the inhibited node, clear of its label
(``tests/inspect/test_inspect_graph_layout.py`` checks the striker's graph for overlaps at the
overview's size).

Only node colours change over time: a behavior node is green while its activation after
inhibition is > 0 and grey while it is inactive (the activation values themselves are in the
series plots). A new graph row is buffered only when some behavior's active state
changes (``update`` returns True then); rows are sent in one ``send_columns`` per flush.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import rerun as rr

from framework.recording.buffers import EventColumns, time_column
from framework.recording.layout import AgentInfo
from framework.recording.paths import HIERARCHY

_AGENT_RGBA = (70, 110, 170, 255)
_IDLE_RGBA = (90, 90, 90, 255)
_ACTIVE_RGBA = (60, 220, 60, 255)
# Layout in graph units (the viewer fits the whole graph into the view, so only ratios matter;
# measured: the striker's graph is drawn at ~0.5 px per unit in the overview tab at 1600 x 1000
# px, and a label's box has a fixed size in pixels, ~85 px for 17 letters).
_X_STEP = 150.0  # slot per behavior of a leaf agent (a 17-letter label fits)
_ROW_GAP = 150.0  # from an agent's lowest behavior to the next depth's agents
_BEHAVIOR_DY = 50.0  # first row of behaviors below their agent; the second is twice as far
# Behaviors that inhibit each other sit on a ring below their agent: the inhibition edges are
# then chords, which bend away from every other behavior's label (on a flat bowl a chord over
# two neighbours ran through the label between them). Neighbours on the ring are this far
# apart along it (a label's width, a margin, and room for the red marks of the chords from a
# neighbour: 200 put two marks on circle_ball once the striker had nine behaviors); the ring
# leaves a gap of _RING_GAP rad at its top, where the edges from the agent enter.
_RING_SPACING = 240.0
_RING_GAP = 1.2
# The ring is an ellipse this much wider and lower than a circle (the overview's graph view is
# wider than tall, and labels are wide: side by side they need more room than stacked).
_RING_WIDE, _RING_LOW = 1.5, 0.75
_RING_MIN = 130.0  # the smallest radius (three behaviors: their labels side by side)
_INHIBIT_RGBA = (220, 40, 40, 255)
# The red mark of an inhibition sits this far before the inhibited node, on its edge (clear of
# the node's label: its half width and the mark's), the marks of several edges into one node
# staggered by _MARK_STAGGER, and never nearer the inhibitor than _MARK_MIN_T of the edge.
_MARK_BEFORE = 150.0
_MARK_STAGGER = 40.0
_MARK_MIN_T = 0.35
# the mark's label: the biologists' inhibition arrow in ASCII (a labelled node is drawn as its
# label, an unlabelled one as an empty box; every node of an entity shows labels or none)
INHIBIT_LABEL = "-|"


def node_id(chain: Sequence[str], behavior: str | None = None) -> str:
    base = "/".join(chain)
    return base if behavior is None else f"{base}:{behavior}"


def inhibit_node_id(inhibitor: str, inhibited: str) -> str:
    """The red node marking the inhibition edge ``inhibitor`` -> ``inhibited``."""
    return f"{inhibitor} inhibits {inhibited}"


def _ring_radius(a: AgentInfo) -> float:
    """The radius of the ring of ``a``'s behaviors (0: they inhibit none of each other, or
    there are two, whose one edge passes nothing: a row)."""
    k = len(a.behaviors)
    if not a.inhibits or k < 3:
        return 0.0
    return max((k - 1) * _RING_SPACING / (2 * math.pi - _RING_GAP), _RING_MIN)


def _behaviors_depth(a: AgentInfo) -> float:
    """How far below ``a`` its lowest behavior sits."""
    r = _ring_radius(a)
    return _BEHAVIOR_DY + 2 * _RING_LOW * r if r else (2 * _BEHAVIOR_DY if a.behaviors else 0.0)


class HierarchyGraph:
    """Static structure plus a buffer of node-state rows (one per change)."""

    def __init__(self, agents: list[AgentInfo], path: str = HIERARCHY) -> None:
        self.agents = agents
        self.path = path  # one graph entity per robot when several share a recording
        self.ids: list[str] = []
        self.labels: list[str] = []
        self.positions: list[tuple[float, float]] = []
        self._behavior_index: dict[tuple[str, str], int] = {}
        self.edges: list[tuple[str, str]] = []
        self._layout()
        n = len(self.ids)
        self._colors = np.tile(np.array(_AGENT_RGBA, dtype=np.uint8), (n, 1))
        for i in self._behavior_index.values():
            self._colors[i] = _IDLE_RGBA
        marks = [i for i, label in enumerate(self.labels) if label == INHIBIT_LABEL]
        self._colors[marks] = _INHIBIT_RGBA
        self._active = np.zeros(n, dtype=bool)
        self.started = False
        self._rows = EventColumns(path)

    def _layout(self) -> None:
        by_chain = {a.chain: a for a in self.agents}
        children: dict[tuple[str, ...], list[AgentInfo]] = {}
        roots = []
        for a in self.agents:
            parent = a.chain[:-1]
            if parent in by_chain:
                children.setdefault(parent, []).append(a)
            else:
                roots.append(a)
        x_next = [0.0]
        # each depth's row lies below the lowest behavior of the row above (a bowl is deep)
        depth_drop: dict[int, float] = {}
        for a in self.agents:
            depth_drop[a.depth] = max(depth_drop.get(a.depth, 0.0), _behaviors_depth(a))
        self._row_y = [0.0]
        for d in range(1, max(depth_drop, default=0) + 2):
            self._row_y.append(self._row_y[-1] + depth_drop.get(d - 1, 0.0) + _ROW_GAP)

        def place(a: AgentInfo) -> float:
            kids = children.get(a.chain, [])
            plain_leaves = all(k.chain not in children and not k.behaviors for k in kids)
            if len(kids) > 2 and plain_leaves:
                # the joints of a limb, without behaviors: one node under their parent (19
                # joint names made the graph so tall that every label was unreadably small;
                # the joints tab names them)
                x = x_next[0]
                x_next[0] += _X_STEP * max(1.0, len(a.behaviors))
                gid = f"{node_id(a.chain)}/*"
                self.ids.append(gid)
                self.labels.append(f"{len(kids)} {kids[0].kind}s")
                self.positions.append((x, self._row_y[a.depth + 1] + _BEHAVIOR_DY))
                self.edges.append((node_id(a.chain), gid))
            elif kids:
                xs = [place(k) for k in kids]
                x = (min(xs) + max(xs)) / 2
            else:
                x = x_next[0]
                x_next[0] += max(_X_STEP * max(0.9, len(a.behaviors)),
                                 2 * _RING_WIDE * _ring_radius(a))
            self._add_agent(a, x)
            return x

        for r in roots:
            place(r)
        self.inhibits: list[tuple[str, str]] = []
        pos = dict(zip(self.ids, self.positions, strict=True))
        for a in self.agents:
            into: dict[str, int] = {}
            for inhibitor, inhibited in a.inhibits:
                src, dst = node_id(a.chain, inhibitor), node_id(a.chain, inhibited)
                self.inhibits.append((src, dst))
                mid = inhibit_node_id(src, dst)
                (xa, ya), (xb, yb) = pos[src], pos[dst]
                k = into[dst] = into.get(dst, -1) + 1
                length = math.hypot(xb - xa, yb - ya) or 1.0
                t = max(_MARK_MIN_T, 1.0 - (_MARK_BEFORE + (k % 3) * _MARK_STAGGER) / length)
                self.ids.append(mid)
                self.labels.append(INHIBIT_LABEL)
                self.positions.append((xa + t * (xb - xa), ya + t * (yb - ya)))
                self.edges += [(src, mid), (mid, dst)]

    def _add_agent(self, a: AgentInfo, x: float, y: float | None = None) -> None:
        aid = node_id(a.chain)
        y = self._row_y[a.depth] if y is None else y
        self.ids.append(aid)
        self.labels.append(a.name)
        self.positions.append((x, y))
        if len(a.chain) > 1:
            self.edges.append((node_id(a.chain[:-1]), aid))
        k = len(a.behaviors)
        r = _ring_radius(a)
        for j, b in enumerate(a.behaviors):
            if r:
                # behaviors that inhibit each other: a ring below the agent, clockwise from
                # its top left, so the inhibition edges are chords that pass no other node
                phi = -(_RING_GAP / 2 + (2 * math.pi - _RING_GAP) * j / (k - 1))
                bx = x + _RING_WIDE * r * math.sin(phi)
                by = y + _BEHAVIOR_DY + _RING_LOW * r * (1 - math.cos(phi))
            else:
                bx = x + (j - (k - 1) / 2) * (_X_STEP * 0.8)
                by = y + _BEHAVIOR_DY * (1 + j % 2)
            self._behavior_index[(aid, b)] = len(self.ids)
            self.ids.append(node_id(a.chain, b))
            self.labels.append(b)
            self.positions.append((bx, by))
            self.edges.append((aid, node_id(a.chain, b)))

    def behavior_slots(self, a: AgentInfo) -> np.ndarray:
        """Node indices of ``a``'s behaviors, in the agent's behavior order."""
        aid = node_id(a.chain)
        return np.array([self._behavior_index[(aid, b)] for b in a.behaviors], dtype=np.int64)

    def log_static(self, rec: rr.RecordingStream) -> None:
        """Edges once; node states are time-varying rows (the first one at t = 0)."""
        rec.log(self.path, rr.GraphEdges(self.edges, graph_type="directed"), static=True)

    def update(self, t_ns: int, slots: np.ndarray, activation: np.ndarray) -> bool:
        """Record the activations of the behaviors at node ``slots``; True if a row was added."""
        active = activation > 0.0
        if np.array_equal(active, self._active[slots]) and self.started:
            return False
        self.started = True
        self._active[slots] = active
        for i, on in zip(slots, active, strict=True):
            self._colors[i] = _ACTIVE_RGBA if on else _IDLE_RGBA
        self._rows.append(t_ns, colors=self._colors.copy())
        return True

    @property
    def pending(self) -> EventColumns:
        return self._rows

    def active_ids(self) -> list[str]:
        """Node ids of the behaviors active in the latest row (tests, summaries)."""
        return [self.ids[i] for i in np.flatnonzero(self._active)]

    def flush(self, rec: rr.RecordingStream) -> None:
        if not len(self._rows):
            return
        t, rows = self._rows.take()
        n = len(self.ids)
        m = len(rows)
        rec.send_columns(
            self.path,
            indexes=[time_column(t)],
            columns=rr.GraphNodes.columns(
                node_ids=self.ids * m,
                positions=np.tile(np.asarray(self.positions), (m, 1)),
                colors=np.concatenate([r["colors"] for r in rows]),
                labels=self.labels * m,
                show_labels=[True] * (n * m),
            ).partition([n] * m),
        )
