"""Producer-declared specs (``Aggregator.output``, ``register_sensor_function(output=...)``)
and the build-time ``bind`` hooks that see the composition."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pytest
from fw_helpers import compose, runtime
from pydantic import BaseModel, ConfigDict

from framework import (
    Agent,
    Aggregator,
    ConfigError,
    Fields,
    ValueSpec,
    register_agent_kind,
    register_aggregator,
    register_section,
    register_sensor_function,
)
from framework.build import check_build
from framework.functions import BindError
from framework.sensors import AggregatorParams

XY = Fields(x_m="m", y_m="m")


class TArena(BaseModel):
    model_config = ConfigDict(extra="forbid")
    size_m: float = 5.0


register_section("t_arena", TArena)


@register_agent_kind("t_xy")
class TXy(Agent):
    sensors_spec: ClassVar = {"p": ValueSpec(shape=(2,))}

    def sense(self) -> None:
        self.sensors["p"][:] = (self.t, 2.0 * self.t)


@register_aggregator("t_offset_xy")
class TOffset(Aggregator):
    """The latest (x, y), shifted by ``offset_m`` (default: half the arena's size)."""

    output = XY.spec(frame="arena")

    class Params(AggregatorParams):
        offset_m: float | None = None

    @classmethod
    def bind(cls, params: Any, spec: ValueSpec, composition: Any) -> Any:
        if params.offset_m is not None:
            return params
        arena = composition.section("t_arena")
        if arena is None:
            raise BindError(("offset_m",), "an offset_m or a t_arena section", "neither")
        return params.model_copy(update={"offset_m": arena.size_m / 2})

    def reset(self) -> None:
        self.out = np.zeros(len(XY))
        spec_seen.append(self.spec)

    def add(self, sample: Any, t_s: float) -> None:
        self.out[:] = sample + self.params.offset_m

    def value(self, t_s: float) -> np.ndarray:
        return self.out


spec_seen: list[ValueSpec] = []


@register_sensor_function("t_norm_xy", output=ValueSpec(unit="m"))
def t_norm_xy(v: np.ndarray) -> float:
    return float(np.hypot(v[XY.x_m], v[XY.y_m]))


AGENTS = """
agents:
  a:
    kind: t_node
    period_s: 0.01
    sensors:
      q: {aggregate: t_offset_xy, source: b.p%s}
      r: {function: t_norm_xy, inputs: [q]%s}
    children:
      b: {kind: t_xy, period_s: 0.01}
"""


def test_the_producer_declares_the_spec_and_bind_reads_the_composition(tmp_path):
    spec_seen.clear()
    rt = runtime(compose(tmp_path, AGENTS % ("", "") + "t_arena: {size_m: 3.0}\n"))
    specs = rt.agents["a"].sensor_specs
    assert specs["q"].shape == (2,) and specs["q"].fields == {"x_m": "m", "y_m": "m"}
    assert specs["q"].frame == "arena" and spec_seen[-1] == specs["q"]
    assert specs["r"].unit == "m" and specs["r"].shape == ()
    rt.run(0.025)
    np.testing.assert_allclose(rt.agents["a"].sensors["q"], [0.02 + 1.5, 0.04 + 1.5])
    assert rt.agents["a"].sensors["r"] == pytest.approx(np.hypot(1.52, 1.54))


def test_an_explicit_param_overrides_the_composition(tmp_path):
    rt = runtime(compose(tmp_path, AGENTS % (", params: {offset_m: 0.0}", "")))
    rt.run(0.015)
    np.testing.assert_allclose(rt.agents["a"].sensors["q"], [0.01, 0.02])


def test_bind_error_is_reported_at_the_sensor_params(tmp_path):
    with pytest.raises(ConfigError, match=r"comp\.yaml:\d+: agents\.a\.sensors\.q\.params\."
                       r"offset_m: expected an offset_m or a t_arena section, found neither"):
        check_build(compose(tmp_path, AGENTS % ("", "")))


@pytest.mark.parametrize("extra, key, msg", [
    (", shape: [3]", "q.shape", r"the shape \[2\] of aggregator 't_offset_xy'"),
    (", fields: [x, y], shape: [2]", "q.fields", r"the fields \{'x_m': 'm', 'y_m': 'm'\}"),
])
def test_a_stated_key_must_agree_with_the_producer(tmp_path, extra, key, msg):
    with pytest.raises(ConfigError, match=rf"comp\.yaml:\d+: agents\.a\.sensors\.{key}: "
                       rf"expected {msg}"):
        check_build(compose(tmp_path, AGENTS % (extra, "") + "t_arena: {}\n"))


@pytest.mark.parametrize("extra, key", [(", dtype: int", "dtype"), (", unit: rad", "unit")])
def test_a_function_output_is_checked_too(tmp_path, extra, key):
    with pytest.raises(ConfigError, match=rf"agents\.a\.sensors\.r\.{key}: expected the "
                       rf"{key} '(float|m)' of sensor function 't_norm_xy'"):
        check_build(compose(tmp_path, AGENTS % ("", extra) + "t_arena: {}\n"))


def test_a_stated_key_that_agrees_is_accepted_and_a_unit_added(tmp_path):
    rt = runtime(compose(tmp_path, AGENTS % (", shape: [2], unit: m, doc: here", ", unit: m")
                         + "t_arena: {}\n"))
    q = rt.agents["a"].sensor_specs["q"]
    assert q.unit == "m" and q.doc == "here" and q.fields == {"x_m": "m", "y_m": "m"}
