"""Every param of every registered behavior, agent kind, aggregator and sensor function says
what it is: a description, a unit (numbers), a range; and takes values with units."""

from __future__ import annotations

import pytest

from framework import registry
from framework.params import param_rows

registry.load_entry_point_plugins()


BUILT_IN = ("framework.", "agents.", "behaviors.", "sim.")  # not the tests' t_* names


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


@pytest.mark.parametrize(("name", "model"), MODELS, ids=[n for n, _ in MODELS])
def test_every_param_has_a_description_a_unit_and_a_range(name, model):
    for row in param_rows(model):
        p = f"{name}: {row['name']}"
        assert len(row["description"]) >= 8, f"{p}: no description"
        assert row["unit"] is not None, f"{p}: a number without a unit (name suffix or unit())"
        assert row["range"], f"{p}: no range"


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
