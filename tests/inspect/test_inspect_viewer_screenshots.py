"""scripts/viewer_screenshots.py: every blueprint tab in headless Chromium, blank pages refused.

The end-to-end test needs Debian's chromium (the script installs it when run by hand as root;
the test does not install anything) and is skipped without it. It runs a short striker demo
(2 simulated seconds) so it stays within the suite's budget on a loaded machine.
"""

from __future__ import annotations

import io
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

from viewer_screenshots import judge  # noqa: E402


def _png(a: np.ndarray) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(a.astype(np.uint8)).save(buf, format="PNG")
    return buf.getvalue()


def test_blank_and_grey_pages_are_refused():
    assert not judge(_png(np.full((200, 300, 3), 255)))[0]  # a white page
    assert not judge(_png(np.full((200, 300, 3), 30)))[0]  # the dark loading screen
    rng = np.random.default_rng(0)
    grey = np.repeat(rng.integers(0, 255, (200, 300, 1)), 3, axis=2)
    assert not judge(_png(grey))[0]  # structure but no colour: no plots, no robot
    plot = np.full((200, 300, 3), 250)
    plot[50:150, 20:280] = [40, 120, 220]  # a coloured area such as plot lines or the field
    assert judge(_png(plot))[0]


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian's chromium not installed")
def test_every_tab_is_captured(tmp_path):
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "viewer_screenshots.py"), "--out",
         str(tmp_path), "--duration", "2", "--size", "1280x800"],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    shots = sorted(tmp_path.glob("*.png"))
    assert [p.name.split("_", 1)[0] for p in shots] == [str(i) for i in range(len(shots))]
    # overview, robot sensors, robot behaviors, trunk, legs, arms, joints, compass · camera, imu
    assert len(shots) == 9
    for p in shots:
        ok, stats = judge(p.read_bytes())
        assert ok, (p.name, stats)
