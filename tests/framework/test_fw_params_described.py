"""Every param of every registered behavior, agent kind, aggregator and sensor function says
what it is: a description, a unit (numbers), a range that is not the catch-all; and takes
values with units. Nested params (the gait's ``feedback``, a sequence's steps) are held to the
same."""

from __future__ import annotations

import typing

import pytest
from pydantic import BaseModel

from framework import registry
from framework.params import param_rows

registry.load_entry_point_plugins()


BUILT_IN = ("framework.", "agents.", "behaviors.", "sim.")  # not the tests' t_* names
ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def _models():
    out = []
    for what, reg in (("behavior", registry.BEHAVIORS), ("agent kind", registry.AGENT_KINDS),
                      ("aggregator", registry.AGGREGATORS)):
        out += [(f"{what} {name}", obj.Params) for name, obj in reg.items()
                if obj.__module__.startswith(BUILT_IN)]
    out += [(f"sensor function {name}", fn.params_model)
            for name, fn in registry.SENSOR_FUNCTIONS.items()
            if fn.params_model is not None and fn.__module__.startswith(BUILT_IN)]
    return out


MODELS = _models()


def test_the_registry_has_the_built_ins():
    names = {n for n, _ in MODELS}
    assert {"behavior gait", "agent kind joint", "aggregator ball_filter"} <= names


# what a range says when nothing bounds the value
CATCH_ALL = ("", "any", "any finite")


def _nested(model: type[BaseModel]) -> list[type[BaseModel]]:
    """The models of ``model``'s fields (``feedback``, ``steps: list[RobotStep]``), deep."""
    out: list[type[BaseModel]] = []
    todo = [info.annotation for info in model.model_fields.values()]
    while todo:
        t = todo.pop()
        if isinstance(t, type) and issubclass(t, BaseModel) and t not in out:
            out.append(t)
            todo += [info.annotation for info in t.model_fields.values()]
        todo += list(typing.get_args(t))
    return out


def _rows(model: type[BaseModel]) -> list[tuple[str, dict]]:
    rows = [("", r) for r in param_rows(model)]
    for sub in _nested(model):
        rows += [(f"{sub.__name__}.", r) for r in param_rows(sub)]
    return rows


@pytest.mark.parametrize(("name", "model"), MODELS, ids=[n for n, _ in MODELS])
def test_every_param_has_a_description_a_unit_and_a_range(name, model):
    for where, row in _rows(model):
        p = f"{name}: {where}{row['name']}"
        assert len(row["description"]) >= 8, f"{p}: no description"
        assert row["unit"] is not None, f"{p}: a number without a unit (name suffix or unit())"
        assert row["range"] not in CATCH_ALL, f"{p}: no range ({row['range']!r})"
        assert "any finite" not in row["range"], f"{p}: an item without bounds ({row['range']})"


def test_a_value_out_of_range_is_a_load_error_at_its_line(tmp_path):
    from framework.build import check_build
    from framework.composition import load_composition
    from framework.errors import ConfigError

    f = tmp_path / "bad.yaml"
    f.write_text(f"extends: {ROOT / 'robots' / 'jupp.yaml'}\n"
                 "agents:\n  jupp:\n    children:\n      trunk:\n        children:\n"
                 "          left_leg:\n            params:\n"
                 "              eta_min: 1.5   # a leg extension is in [0, 1]\n")
    with pytest.raises(ConfigError) as err:
        check_build(load_composition(f))
    text = str(err.value)
    assert f"{f}:9:" in text and "eta_min" in text and "less than or equal to 1" in text, text


def test_gait_lists_its_forty_params_with_units():
    rows = param_rows(registry.BEHAVIORS.get("gait").Params)
    assert len(rows) >= 40
    psi = next(r for r in rows if r["name"] == "psi")
    assert psi["unit"] == "steps/s" and psi["range"] == "[0.2, 5]"


def test_params_take_units_or_say_which_unit_is_expected():
    from pydantic import ValidationError

    gait = registry.BEHAVIORS.get("gait").Params
    assert gait(psi="1.4 steps/s").psi == pytest.approx(1.4)
    assert gait(fade_s="500 ms").fade_s == pytest.approx(0.5)
    assert gait(phi0="90 deg").phi0 == pytest.approx(1.5707963)
    with pytest.raises(ValidationError, match=r"a step rate with a unit \(steps/s\)"):
        gait(psi="1.4 m")
    with pytest.raises(ValidationError, match="less than or equal to 5"):
        gait(psi="9 steps/s")  # the bound holds in the declared unit
