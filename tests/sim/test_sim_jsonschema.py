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


def test_a_named_maps_entry_may_be_deleted_but_not_be_of_another_type(validator):
    # `red: !delete` (an editor sees null) removes a base file's team; a number is still wrong
    deleted = {"extends": "base.yaml", "world": {"teams": {"red": None}},
               "agents": {"jupp": {"children": {"arm": None}}}}
    assert not list(validator.iter_errors(deleted))
    assert list(validator.iter_errors({"world": {"teams": {"red": 3}}}))
    assert list(validator.iter_errors({"agents": {"jupp": "striker"}}))
