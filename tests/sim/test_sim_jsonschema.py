"""The published JSON Schema describes robot files as they are written (values with units)."""

from __future__ import annotations

import jsonschema
import pytest
from simtest_helpers import raw_robot_file

from framework.jsonschema import composition_schema


@pytest.fixture(scope="module")
def validator():
    schema = composition_schema(entry_points=True)
    return jsonschema.Draft7Validator(schema)


@pytest.mark.parametrize("name", ["jupp.yaml", "max.yaml"])
def test_robot_files_validate_against_the_schema(validator, name):
    data = raw_robot_file(name)
    data.pop("extends", None)
    errors = sorted(validator.iter_errors(data), key=lambda e: list(e.path))
    assert not errors, [f"{list(e.path)}: {e.message}" for e in errors[:5]]


@pytest.mark.parametrize("path,value", [
    (("robot", "segments", "trunk", "mass"), "470 m"),   # wrong unit
    (("robot", "segments", "trunk", "mass"), 0.47),      # no unit
    (("robot", "height"), "sixty cm"),
])
def test_schema_rejects_values_without_the_right_unit(validator, path, value):
    data = raw_robot_file()
    node = data
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    assert list(validator.iter_errors(data))
