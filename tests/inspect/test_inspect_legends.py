"""Legends that do not cover the data (framework/recording/axes.py, blueprint.py).

A short recorded run of the ``inspect_kinds`` hierarchy: the recorder's per-entity ranges are
the file's, and the blueprint sent at the end gives every plot with a legend a y range whose
top band, as high as the legend, holds no data; a plot of one series has no legend.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import rerun as rr
from inspect_kinds import JOINTS, write_composition
from inspect_rrd import read_recording

from framework import KinematicBackend
from framework.composition import load_composition
from framework.recording import Recorder, axes, close_recording, open_recording
from framework.recording.blueprint import Plot, tab_names
from framework.runtime import Runtime


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("legends")
    comp = load_composition(write_composition(tmp), entry_points=False)
    rt = Runtime(comp, KinematicBackend(JOINTS), on_error="raise")
    rec = rr.RecordingStream("jupp_test_legends")
    recorder = Recorder(rt, rec, detail="default")
    path = tmp / "run.rrd"
    open_recording(rec, recorder.blueprint, rrd=path)
    recorder.attach()
    rt.run(1.2)
    recorder.detach()
    close_recording(rec)
    return recorder, read_recording(path)


def _views(container):
    for c in getattr(container, "contents", []):
        if hasattr(c, "properties"):
            yield c
        else:
            yield from _views(c)


def _prop(view, name, attr):
    p = view.properties.get(name)
    batch = getattr(p, attr, None) if p is not None else None
    return None if batch is None else batch.as_arrow_array().to_pylist()[0]


def test_the_recorders_ranges_are_the_files(run):
    recorder, rec = run
    ranges = recorder.ranges()
    assert ranges
    for path, (lo, hi) in ranges.items():
        values = np.array([v for row in rec[path]["Scalars:scalars"][1] for v in row], float)
        values = values[np.isfinite(values)]
        assert (lo, hi) == (values.min(), values.max()), path


def test_every_legend_has_a_band_above_the_data(run):
    recorder, _ = run
    ranges = recorder.ranges()
    bp = recorder.final_blueprint()
    views = [v for tab in bp.root_container.contents for v in _views(tab)
             if v.class_identifier == "TimeSeries"]
    assert len(views) > 10
    checked = 0
    for v in views:
        origin = str(v.origin)
        shown = _prop(v, "PlotLegend", "visible")
        axis = _prop(v, "ScalarAxis", "range")
        if origin not in ranges:
            continue
        lo, hi = ranges[origin]
        assert axis is not None, f"{origin}: no y range although the data's is known"
        bottom, top = axis
        assert bottom < lo <= hi < top, origin
        if shown is False:
            continue
        # the legend's rows, as the recorder named the entity's series
        n = next(len(s.names) for u in recorder._units for s in u.block.series
                 if s.path == origin)
        assert n > 1, f"{origin}: a legend for one series (its title names it)"
        # the band above the data is at least the legend's share of a plot as tall as the
        # whole tab (a smaller plot gets more: test_the_band_fits_the_legend)
        free = (top - hi) / (top - bottom)
        assert free >= axes.band(n, axes.VIEW_PX), origin
        checked += 1
    assert checked >= 3


def test_a_plot_of_one_series_has_no_legend_and_a_bounded_quantity_its_range():
    view = Plot("agents/bot/sensors/flag", "bot enable · flags", 1, "flag").view(3, None)
    assert _prop(view, "PlotLegend", "visible") is False
    bottom, top = _prop(view, "ScalarAxis", "range")
    assert bottom < 0.0 and 1.0 < top < 1.2  # 0..1 with a margin, no band
    many = Plot("agents/bot/activation", "bot activation", 4, "activation").view(2, None)
    bottom, top = _prop(many, "ScalarAxis", "range")
    assert top > 1.0 + 0.2 and _prop(many, "PlotLegend", "visible") is not False
    phase = Plot("agents/bot/sensors/phase", "bot phi", 1, "phase").view(3, None)
    bottom, top = _prop(phase, "ScalarAxis", "range")
    assert bottom < -math.pi and math.pi < top


@pytest.mark.parametrize("series", [2, 3, 5, 9])
@pytest.mark.parametrize("plot_px", [150.0, 225.0, 300.0, 450.0, 900.0])
def test_the_band_fits_the_legend(series, plot_px):
    lo, hi = -0.3, 1.7
    bottom, top = axes.axis(lo, hi, series, plot_px).range.as_arrow_array().to_pylist()[0]
    data_px = plot_px - axes.CHROME_PX
    legend_px = axes.LEGEND_FRAME_PX + axes.LEGEND_ROW_PX * series
    free_px = (top - hi) / (top - bottom) * data_px
    if legend_px / data_px <= axes.MAX_BAND:
        assert free_px >= legend_px
    else:  # a plot too low for its legend: the band is MAX_BAND of it, the rest the data's
        assert free_px >= axes.MAX_BAND * data_px * 0.999


def test_a_constant_series_gets_a_readable_span():
    ax = axes.axis(0.0, 0.0, 1, 300, "state")
    bottom, top = ax.range.as_arrow_array().to_pylist()[0]
    assert bottom <= -0.5 and top >= 0.5


def test_a_robot_layer_too_big_for_one_grid_is_two_tabs(run):
    recorder, _ = run
    names = tab_names(recorder.agents)
    assert names[0] == "overview" and "ti_joints" in names
