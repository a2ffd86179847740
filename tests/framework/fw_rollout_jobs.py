"""Job functions for the rollout runner's tests (imported by the worker processes)."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import numpy as np


def draw(seed: int, n: int = 4) -> list[float]:
    """A seeded result: the same for any worker, any order."""
    return np.random.default_rng(seed).normal(size=n).round(12).tolist()


def die_first_time(seed: int, marker: str) -> list[float]:
    """Kill its own worker process the first time it runs (the marker file remembers)."""
    m = Path(marker)
    if not m.exists():
        m.write_text("died")
        os.kill(os.getpid(), signal.SIGKILL)
    return draw(seed)


def always_die() -> None:
    os.kill(os.getpid(), signal.SIGKILL)


def fail(seed: int) -> None:
    raise ValueError(f"bad seed {seed}")
