"""The Rerun recorder: a runtime observer that logs every layer on its own ticks.

``Recorder(runtime, rec, detail=...)`` describes the built hierarchy once (``describe``), logs the
static parts (series names, graph edges, the 3D world's shapes), then ``attach()`` registers
``on_instant`` as a runtime observer and ``on_event`` as an event-log subscriber.

Per instant (``on_instant``, called by the runtime after the act phase), for each layer that
ticked: if the detail level samples this tick (every k-th own tick, see ``detail.py``) one row of
the layer's ``ScalarBlock`` is filled from the layer's live storage — sensors, actuators, then
the behaviors' activations before and after inhibition — by a precomputed plan
(``unit.Unit.sample``). Independently of sampling, the active set of the layer's behaviors is
compared with the previous tick and a hierarchy-graph row is buffered on a change, so no
activation edge is lost to decimation. The 3D world and the tick-cost rows are sampled on
fixed grids of their own rates. Nothing calls Rerun on this path; blocks send themselves
(``send_columns``, one call per entity for a whole block) when full, and ``flush`` sends
everything.

Why the loop is shaped as it is (it runs at every instant of every robot, about 1100 times per
simulated second in a 4-robot match): the units of an instant are looked up once per pattern
of ticking layers (the scheduler's cycle repeats a few patterns; ``_plan``) instead of once per
layer and instant; tick costs are summed in plain floats per unit and divided only when a cost
row is made; activations are read from the behaviors, not through their views. What it costs,
before and after, is in docs/results.md ("Rerun logging", ``jupp bench logging``).

Nothing recorded is lost when a run ends early: ``detach`` (called in the caller's ``finally``
or after its ``except``, as ``jupp run`` does) sends the tail of every block, and a runtime
rebuilt under the recorder (``Runtime.reset``) is refused only after what was recorded before
the reset has been sent.

Time: the scheduler's instant is exact integer units (``Instant.tick``, ``units_per_s`` per
second); it is converted to integer nanoseconds with integer arithmetic (round half up), which is
exactly ``paths.t_ns(Fraction(tick, units_per_s))``, so values in the file sit at the same
simulated times as the framework's snapshots.

Several robots on one stream (a match): one recorder per robot's runtime, each with
``robot=<name>``, which puts its agents under ``agents/<robot>`` and its graph, log and cost
under ``hierarchy/<robot>``, ``log/<robot>``, ``cost/<robot>`` (``paths.robot_path``); one of them
drives the 3D world; ``focus`` is the frame its 3D views follow.

Groups (batched agents): each member is logged under its own path in the tree with its row of
the group's stacked values; the group's behaviors (one activation for all members) are logged
under every member, since each member is an agent of that layer.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Any, Protocol

import numpy as np
import rerun as rr

from framework.agent import AgentGroup
from framework.events import Event
from framework.recording.blueprint import build_blueprint
from framework.recording.buffers import EventColumns, ScalarBlock, series_ranges, time_column
from framework.recording.detail import Detail, DetailPolicy, policy
from framework.recording.graph import HierarchyGraph
from framework.recording.layout import LAYER_NAMES, AgentInfo, describe, layer_of, unit_infos
from framework.recording.paths import HIERARCHY, LOG, cost_path, robot_path, t_ns
from framework.recording.unit import Unit, next_on_grid

_TEXT_LEVEL = {"debug": "DEBUG", "info": "INFO", "warning": "WARN", "error": "ERROR"}
# Flush sparse columns (text log, graph rows) once this many are pending, or at flush().
_EVENT_FLUSH_ROWS = 512
# When streaming to a live viewer, flush at least this often (wall seconds).
_LIVE_FLUSH_S = 0.5


class WorldLog(Protocol):
    """The 3D world logger the recorder drives (sim/rerun_world.MujocoWorldLog).

    It may also have a ``focus_path`` attribute (a frame under ``world`` that moves with the
    robot; the blueprint's 3D views use it as their origin) and
    a ``drop_repeats`` attribute, which the recorder sets from the detail level (leave out poses
    equal to both neighbours, as the scalar blocks do).
    """

    def log_static(self, rec: rr.RecordingStream) -> None: ...
    def record(self, t_ns: int) -> None: ...
    def flush(self) -> None: ...


class Recorder:
    """Logs a ``Runtime`` to a Rerun recording stream (see the module docstring)."""

    def __init__(
        self,
        runtime: Any,
        rec: rr.RecordingStream,
        *,
        detail: Detail | str = Detail.DEFAULT,
        world: WorldLog | None = None,
        live: bool = False,
        robot: str | None = None,
        focus: str | None = None,
    ) -> None:
        self.runtime = runtime
        self.robot = robot
        self.rec = rec
        self.detail = Detail(detail)
        self.policy: DetailPolicy = policy(detail)
        self.world = world
        if world is not None and hasattr(world, "drop_repeats"):
            world.drop_repeats = self.policy.drop_repeats  # type: ignore[attr-defined]
        self.live = live
        self.agents = describe(runtime, robot)
        self.focus = focus if focus is not None else getattr(world, "focus_path", None)
        self.blueprint = build_blueprint(self.agents, focus=self.focus)
        self.graph = HierarchyGraph(self.agents, robot_path(HIERARCHY, robot))
        self.text = EventColumns(robot_path(LOG, robot))
        # events of the whole world (a game controller's) in the shared log above the robots'
        self.world_text = self.text if robot is None else EventColumns(LOG)
        self._ups = int(runtime.scheduler.units_per_s)
        self._units: list[Unit] = [self._make_unit(ly) for ly in runtime.layers]
        self._unit_of = {id(u.view): u for u in self._units}
        self._cost_layers = sorted({layer_of(a) for a in self.agents}, key=LAYER_NAMES.index)
        for u in self._units:
            u.cost_index = self._cost_layers.index(layer_of(u.infos[0]))
        # cost columns: mean wall ms per tick of each layer over the window, then the recorder's
        # own ms per instant; sums and counts accumulate on every instant (cheap), rows are
        # emitted once per window
        nl = len(self._cost_layers)
        self._cost = ScalarBlock(1024)
        for name in self._cost_layers:
            self._cost.add(cost_path(name, robot), [f"{name} ms per tick"])
        self._cost.add(cost_path("recording", robot), ["recording ms per instant"])
        self._cost.finalize()
        self._cost_row = np.zeros(nl + 1)
        self._cost_cnt = np.zeros(nl + 1)
        cw = self.policy.cost_window()
        self._cost_units = 0 if cw is None else max(1, int(cw * self._ups))
        self._next_cost = 0
        self._rec_cost_s = 0.0  # the recorder's own wall time since the last cost row
        self._rec_cost_instants = 0
        wp = self.policy.world_period()
        self._world_units = 0 if wp is None else max(1, int(wp * self._ups))
        # the next instant (scheduler units) that samples the 3D world; never without one
        self._next_world: float = 0 if world is not None else math.inf
        # the units that tick at an instant, by the runtime's tuple of views of that instant
        # (a fixed set of patterns, one per phase of the scheduler's cycle)
        self._plans: dict[Any, tuple[Unit, ...]] = {}
        self._last_live_flush = time.perf_counter()
        self._instants = 0
        self.attached = False

    # ------------------------------------------------------------------ build
    def _make_unit(self, ly: Any) -> Unit:
        """Lay out the layer's block and precompute how a tick fills a row.

        Columns, for ``n`` agents (1, or a group's members): the sensors entity of every agent
        (member-major: agent 0's sensors, agent 1's, ...), then their actuators entities, then
        their per-child actuators, then the behaviors' raw and final activations (one set,
        shared by the members). A value of all members is then one strided column view
        ``(capacity, n, width)`` of the block, filled per tick with a single assignment from the
        live ``(n, width)`` storage.
        """
        agent = ly.agent
        infos = unit_infos(ly, self.robot)
        n = len(infos)
        period = Fraction(agent.period_s)
        stride = self.policy.agent_stride(period, layer_of(infos[0]))
        block = ScalarBlock(self.policy.block_rows(period, stride),
                            drop_repeats=self.policy.drop_repeats)
        u = Unit(layer=ly, view=ly.view, infos=infos, stride=stride, block=block)
        group = isinstance(agent, AgentGroup)
        sections = []
        first = infos[0]
        kinds = (
            (agent.sensors, first.sensors, "sensors"),
            (agent.actuators, first.own_actuators(), "actuators"),
            (agent.actuators, first.per_child_actuators(), "per_child"),
        )
        for store, vinfos, which in kinds:
            width = sum(v.width for v in vinfos)
            if not width:
                continue
            base = block.reserve(n * width)
            if group:
                _group_views(block, infos, vinfos, base, width)
            else:
                _family_views(block, infos[0], vinfos, which, base)
            sections.append((store, vinfos, base, width))
        if ly.behaviors:
            names = [b.name for b in ly.behaviors]
            u.behaviors = tuple(ly.behaviors)
            first = block.add(infos[0].activation_path(raw=True), names)
            u.raw_start = first.start
            for i in infos[1:]:
                block.add(i.activation_path(raw=True), names, share=first)
            first = block.add(infos[0].activation_path(), names)
            u.act_start = first.start
            for i in infos[1:]:
                block.add(i.activation_path(), names, share=first)
            u.graph_slots = np.concatenate([self.graph.behavior_slots(i) for i in infos])
        values = block.finalize()
        cap = block.capacity
        for store, vinfos, base, width in sections:
            section = values[:, base : base + n * width].reshape(cap, n, width)
            off = 0
            for v in vinfos:
                live = store[v.name]
                if isinstance(live, np.ndarray):
                    # arrays are never rebound (framework.values), so these views stay live;
                    # a single agent's as (capacity, width) rows, a third cheaper to fill
                    # than the (capacity, 1, width) of a group's shape
                    target = section[:, :, off : off + v.width]
                    u.arrays.append((target, live.reshape(n, v.width)) if group else
                                    (target[:, 0], live.reshape(v.width)))
                elif group:
                    raise TypeError(f"group value {v.name!r} is not an array")
                else:
                    u.scalars.append((store, v.name, base + off))
                off += v.width
        return u

    # ------------------------------------------------------------------ lifecycle
    def attach(self) -> Recorder:
        """Log the static parts and start observing the runtime (call once, before running)."""
        if self.attached:
            raise RuntimeError("Recorder.attach called twice")
        rec = self.rec
        for u in self._units:
            u.block.log_static(rec)
        self._cost.log_static(rec)
        self.graph.log_static(rec)
        if self.world is not None:
            self.world.log_static(rec)
        self.runtime.add_observer(self.on_instant)
        self.runtime.events.subscribe(self.on_event)
        self.attached = True
        return self

    def detach(self) -> None:
        """Stop observing and flush everything (events subscription is ignored afterwards)."""
        if self.attached:
            self.runtime.remove_observer(self.on_instant)
            self.attached = False
        self.flush()

    # ------------------------------------------------------------------ per instant
    def on_instant(self, inst: Any) -> None:
        """Runtime observer: log the layers that ticked at this instant (see module doc)."""
        w0 = time.perf_counter()
        units = inst.tick
        tn = (units * 2_000_000_000 + self._ups) // (2 * self._ups)
        layers = inst.layers
        try:
            plan = self._plans[layers]
        except (KeyError, TypeError):
            plan = self._plan(layers)
        for u in plan:
            behaviors = u.behaviors
            if behaviors:
                # every tick, not only sampled ones: no activation edge is lost to decimation
                active = [b.a > 0.0 for b in behaviors]
                if active != u.active:
                    u.active = active
                    self._graph_row(u, tn)
            k = u.ticks
            u.ticks = k + 1
            u.cost_s += u.layer.cost_s
            if k % u.stride == 0:
                u.sample(tn, self.rec)
        if units >= self._next_world:
            self.world.record(tn)  # type: ignore[union-attr]
            self._next_world = next_on_grid(self._next_world, units, self._world_units)
        if units >= self._next_cost:
            self._emit_cost(tn)
            self._next_cost = next_on_grid(self._next_cost, units, self._cost_units)
        self._instants += 1
        if self.live and self._instants % 64 == 0:
            now = time.perf_counter()
            if now - self._last_live_flush > _LIVE_FLUSH_S:
                self.flush()
                self._last_live_flush = now
        self._rec_cost_s += time.perf_counter() - w0
        self._rec_cost_instants += 1

    def _plan(self, layers: Any) -> tuple[Unit, ...]:
        """The units of an instant's views (built once per pattern of the scheduler's cycle)."""
        plan = []
        for view in layers:
            u = self._unit_of.get(id(view))
            if u is None:
                self.flush()  # what was recorded up to the rebuild is kept
                raise RuntimeError(
                    "Recorder: the runtime was rebuilt (Runtime.reset) after the recorder was "
                    "made; a recorder describes one build, make a new one after a reset"
                )
            plan.append(u)
        out = self._plans[tuple(layers)] = tuple(plan)
        return out

    def _emit_cost(self, tn: int) -> None:
        """One cost row: mean wall ms per tick of each layer since the previous row (a layer
        that did not tick has no value: a gap, not 0), then the recorder's ms per instant."""
        row, cnt = self._cost_row, self._cost_cnt
        row[:] = 0.0
        cnt[:] = 0.0
        for u in self._units:
            row[u.cost_index] += u.cost_s
            cnt[u.cost_index] += u.ticks - u.cost_ticks
            u.cost_s, u.cost_ticks = 0.0, u.ticks
        row[-1], cnt[-1] = self._rec_cost_s, self._rec_cost_instants
        self._rec_cost_s, self._rec_cost_instants = 0.0, 0
        out = self._cost.row(tn)
        np.divide(row, np.where(cnt > 0, cnt, 1.0), out=out)
        out *= 1e3
        out[cnt == 0] = np.nan
        if self._cost.full:
            self._cost.flush(self.rec)

    def _graph_row(self, u: Unit, tn: int) -> None:
        acts = np.array([b.a for b in u.behaviors])
        self.graph.update(tn, u.graph_slots, np.tile(acts, len(u.infos)))
        if len(self.graph.pending) >= _EVENT_FLUSH_ROWS:
            self.graph.flush(self.rec)

    def on_event(self, ev: Event) -> None:
        """Event-log subscriber: every event becomes a text log line at its simulated time."""
        self.text.append(t_ns(ev.t_s), level=_TEXT_LEVEL.get(ev.level, "INFO"),
                         text=f"{ev.source}: {ev.text}")
        if len(self.text) >= _EVENT_FLUSH_ROWS:
            self._flush_text()

    def on_world_event(self, ev: Event) -> None:
        """Event-log subscriber for a world runtime: its events go to the shared ``log``."""
        self.world_text.append(t_ns(ev.t_s), level=_TEXT_LEVEL.get(ev.level, "INFO"),
                               text=f"{ev.source}: {ev.text}")
        if len(self.world_text) >= _EVENT_FLUSH_ROWS:
            self._flush_text(self.world_text)

    def log_text(self, t_s: float, level: str, source: str, text: str) -> None:
        """A text log line from outside the runtime's event log (e.g. ground-truth falls)."""
        self.on_event(Event(float(t_s), level, source, text))

    # ------------------------------------------------------------------ flushing
    def _flush_text(self, columns: EventColumns | None = None) -> None:
        columns = self.text if columns is None else columns
        if not len(columns):
            return
        t, rows = columns.take()
        self.rec.send_columns(
            columns.path,
            indexes=[time_column(t)],
            columns=rr.TextLog.columns(
                text=[r["text"] for r in rows], level=[r["level"] for r in rows]
            ),
        )

    def flush(self) -> None:
        """Send everything buffered (blocks, cost, graph, text, world)."""
        for u in self._units:
            u.block.flush(self.rec)
        self._cost.flush(self.rec)
        self.graph.flush(self.rec)
        self._flush_text()
        self._flush_text(self.world_text)
        if self.world is not None:
            self.world.flush()

    def ranges(self) -> dict[str, tuple[float, float]]:
        """Entity path -> (min, max) of the values sent so far (``flush`` first): the y axes
        of :meth:`final_blueprint`."""
        out: dict[str, tuple[float, float]] = {}
        for u in self._units:
            out.update(series_ranges(u.block))
        out.update(series_ranges(self._cost))
        return out

    def final_blueprint(self, active_tab: int | str = 0) -> Any:
        """The blueprint with every plot's y range from the recorded data (at the run's end)."""
        return build_blueprint(self.agents, focus=self.focus, active_tab=active_tab,
                               ranges=self.ranges())

    # ------------------------------------------------------------------ summaries
    def rows_logged(self) -> int:
        """Agent rows sent or buffered so far (summaries, benchmark)."""
        return sum(u.block.rows_sent + u.block.n for u in self._units)

    def entity_paths(self) -> list[str]:
        """Every time-series entity the recorder writes (tests)."""
        out = [s.path for u in self._units for s in u.block.series]
        return out + [s.path for s in self._cost.series]


def _family_views(block: ScalarBlock, info: AgentInfo, vinfos: list, which: str,
                  base: int) -> None:
    """The section's entities (``AgentInfo.entities``), its row laid out from column ``base``.
    An entity of one value names its series without the value's name, which its plot's title
    carries (``leg_roll_rad [rad]``, ``left_knee`` for ``joint_target[left_knee]``)."""
    names = [c for v in vinfos for c in v.components]
    for e in info.entities(which):
        shown = [names[j] for j in e.cols]
        if len(e.values) == 1:
            shown = [_short(n, e.values[0]) for n in shown]
        block.add_view(e.path, shown, [base + j for j in e.cols])


def _short(name: str, value: str) -> str:
    rest = name[len(value):] if name.startswith(value) else ""
    if rest.startswith("/"):
        return rest[1:]
    if rest.startswith("[") and "]" in rest:
        inner, _, tail = rest[1:].partition("]")
        if inner.replace(",", "").isdigit():
            return name  # an array index (``angle[0]``) says nothing without its value's name
        return inner + tail.replace("/", " ", 1) if tail else inner  # a per-child row
    return name


def _group_views(block: ScalarBlock, infos: list[AgentInfo], vinfos: list, base: int,
                 width: int) -> None:
    """A batched group's section (member-major from ``base``): one entity per value and
    parent, a series per member (per member and component for a vector value)."""
    by_parent: dict[str, list[int]] = {}
    for m, i in enumerate(infos):
        by_parent.setdefault(i.parent_path or "", []).append(m)
    off = 0
    for v in vinfos:
        for members in by_parent.values():
            names, cols = [], []
            for m in members:
                for c, comp in enumerate(v.components):
                    names.append(infos[m].name if v.width == 1
                                 else f"{infos[m].name}{comp[len(v.name):]}")
                    cols.append(base + m * width + off + c)
            block.add_view(infos[members[0]].group_value_path(v.name), names, cols)
        off += v.width


def record_runtime(
    runtime: Any,
    rec: rr.RecordingStream,
    *,
    detail: Detail | str = Detail.DEFAULT,
    world: WorldLog | None = None,
    live: bool = False,
) -> Recorder:
    """Build a recorder for ``runtime`` and attach it (convenience for ``jupp run`` and tests)."""
    return Recorder(runtime, rec, detail=detail, world=world, live=live).attach()

