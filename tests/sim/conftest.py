"""Shared fixtures for the simulator tests: the Jupp robot file loaded once per session."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
JUPP = ROOT / "robots" / "jupp.yaml"


@pytest.fixture(scope="session")
def jupp_path() -> Path:
    return JUPP
