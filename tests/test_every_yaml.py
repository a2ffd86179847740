"""Every YAML file in the repository loads, validates and builds (the Bit-Bots lesson: a behavior
file that names something unregistered must fail in CI, not on the field).

Compositions (robot files, demos) go through exactly what ``jupp check`` does; any other YAML
file must at least parse with the safe loader. Malformed fixtures that tests feed on purpose live
under ``tests/`` and are excluded.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _tracked_yaml() -> list[Path]:
    out = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "*.yaml", "*.yml"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout.split()
    return sorted(ROOT / p for p in out if not p.startswith("tests/") and (ROOT / p).exists())


FILES = _tracked_yaml()
COMPOSITION_DIRS = ("robots", "demos", "benchmarks")


def test_the_repository_has_compositions() -> None:
    names = {p.relative_to(ROOT).as_posix() for p in FILES}
    assert "robots/jupp.yaml" in names


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_yaml_file_is_valid(path: Path) -> None:
    rel = path.relative_to(ROOT)
    if rel.parts[0] in COMPOSITION_DIRS:
        from framework.build import check_build
        from framework.composition import load_composition
        from framework.errors import ConfigError

        try:
            check_build(load_composition(path))
        except ConfigError as exc:  # pragma: no cover - the message is the point
            pytest.fail("\n".join(str(i) for i in exc.issues))
    else:
        with path.open() as fh:
            list(yaml.safe_load_all(fh))


class _AsWritten(yaml.SafeLoader):
    """What an editor with ``yaml.customTags: [!delete scalar, !include scalar]`` sees: the
    tags' scalars as plain values (``!include x.yaml`` a string, a bare ``!delete`` null)."""


_AsWritten.add_constructor("!include", lambda loader, node: loader.construct_scalar(node))
_AsWritten.add_constructor("!delete", lambda loader, node: None)


@pytest.fixture(scope="module")
def draft07():
    import jsonschema

    from framework.check import SCHEMA_FILE

    schema = json.loads(SCHEMA_FILE.read_text())
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


ALL_YAML = sorted(
    ROOT / p for p in subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "*.yaml", "*.yml"],
        cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    if (ROOT / p).exists())


@pytest.mark.parametrize("path", ALL_YAML, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_yaml_file_as_written_validates_against_the_published_draft07_schema(draft07, path):
    # the committed schema, as an editor loads it; partial files (extends:) included
    with path.open() as fh:
        data = yaml.load(fh, Loader=_AsWritten)  # a SafeLoader subclass
    errors = sorted(draft07.iter_errors(data), key=lambda e: list(e.absolute_path))
    assert not errors, [f"{list(e.absolute_path)}: {e.message[:200]}" for e in errors[:5]]


def test_every_repo_composition_is_in_the_draft07_check() -> None:
    names = {p.relative_to(ROOT).as_posix() for p in ALL_YAML}
    assert {"robots/jupp.yaml", "robots/max.yaml", "demos/striker.yaml"} <= names
