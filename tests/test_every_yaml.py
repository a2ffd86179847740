"""Every YAML file in the repository loads, validates and builds (the Bit-Bots lesson: a behavior
file that names something unregistered must fail in CI, not on the field).

Compositions (robot files, demos) go through exactly what ``jupp check`` does; any other YAML
file must at least parse with the safe loader. Malformed fixtures that tests feed on purpose live
under ``tests/`` and are excluded.
"""

from __future__ import annotations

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
