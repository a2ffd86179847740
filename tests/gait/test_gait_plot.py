"""`jupp plot gait` writes the Fig. 3-5 equivalents from the robot file's constants."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from behaviors.body.gait_plot import main

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"


def test_plot_gait_writes_three_pngs(tmp_path, capsys):
    assert main(["gait", "--robot", str(ROBOT), "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["fig3_forward.png", "fig4_sideways.png", "fig5_turning.png"]
    for p in tmp_path.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 20_000
    assert "fig3_forward.png" in capsys.readouterr().out


def test_default_robot_file_does_not_depend_on_the_cwd(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["gait", "--out", str(tmp_path / "f")]) == 0
    assert len(list((tmp_path / "f").iterdir())) == 3


def test_missing_invalid_robot_and_unwritable_out_are_clean_errors(tmp_path, capsys):
    assert main(["gait", "--robot", str(tmp_path / "typo.yaml"), "--out", str(tmp_path)]) == 1
    assert "typo.yaml does not exist" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"extends: {str(ROBOT)!r}\nagents:\n  jupp:\n    children:\n      trunk:\n"
                   "        behaviors:\n          gait:\n            params: {psi: fast}\n")
    assert main(["gait", "--robot", str(bad), "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:8:" in err and "gait.params.psi" in err
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert main(["gait", "--robot", str(ROBOT), "--out", str(blocker / "figs")]) == 1
    assert "cannot write the figures" in capsys.readouterr().err
    assert not list(tmp_path.glob("*.png"))


def test_components_add_up_to_the_gait_for_any_constants():
    from dataclasses import fields, replace

    from behaviors.body.gait_components import COMPONENTS, components, one_cycle
    from behaviors.body.gait_equations import GaitConstants

    rng = np.random.default_rng(12)
    base = GaitConstants()
    phi = one_cycle(181)
    for _ in range(3):
        scaled = {f.name: getattr(base, f.name) * rng.uniform(0.5, 1.5) for f in fields(base)
                  if isinstance(getattr(base, f.name), float) and f.name not in ("psi",)}
        c = replace(base, **scaled)
        a = tuple(rng.uniform(-0.1, 0.1, 3))
        parts = components(phi, a, c)
        total = sum(parts[k] for k in COMPONENTS)
        np.testing.assert_allclose(total, parts["total"], atol=1e-12)
    # forward walking: no leg yaw (flat, a note), the pitch swing is all swinging
    parts = components(phi, (0.0, 0.25, 0.0), base)
    assert np.ptp(parts["total"][:, 0, 2]) == 0.0
    np.testing.assert_allclose(parts["swinging"][:, :, 1], parts["total"][:, :, 1])
    assert np.ptp(parts["shortening"][:, 0, 5]) > 0.5  # gamma: the leg is shortened


def test_ankle_position_is_the_leg_interface_geometry():
    from agents.leg_interface import ankle_position

    straight = ankle_position(np.zeros(3), 0.0, -1.0, 0.28)
    np.testing.assert_allclose(straight, [0.0, 0.0, -0.28])
    out = ankle_position(np.array([[0.1, 0.0, 0.0]] * 2), np.zeros(2), np.array([-1.0, 1.0]),
                         0.28)
    assert out[0, 1] > 0 > out[1, 1]  # roll > 0 is outward: left leg +y, right leg -y
    fwd = ankle_position(np.array([0.0, 0.2, 0.3]), -1.0, 1.0, 0.28, eta_min=0.875)
    assert fwd[0] > 0 and np.linalg.norm(fwd) == pytest.approx(0.875 * 0.28)


def test_gait_figures_skip_flat_channels(tmp_path):
    from behaviors.body.gait_components import CHANNELS, components, one_cycle
    from behaviors.body.gait_equations import GaitConstants
    from behaviors.body.gait_plot import FLAT_TOL

    total = components(one_cycle(), (0.0, 0.0, 0.25), GaitConstants())["total"]
    flat = [k for i, (k, _) in enumerate(CHANNELS) if np.ptp(total[:, 0, i]) < FLAT_TOL]
    assert flat == ["leg_pitch", "foot_pitch"]  # turning: no pitch at all


_RENDER = """
import sys
from pathlib import Path

import numpy as np
import pytest
from behaviors.body.gait_frames import FrameSpec, render_walk
spec = FrameSpec(warmup_s=1.0, stills=2, still_px=(96, 80), gif_s=0.24, gif_fps=12.5,
                 gif_px=(64, 48))
for p in render_walk("fig7_sideways", "t", (0.0625, 0.0, 0.0), 180.0, -18.0,
                     Path(sys.argv[1]), Path(sys.argv[2]), spec=spec):
    print(p)
"""


def test_walk_frames_are_rendered_non_blank_and_deterministic(tmp_path):
    import os
    import subprocess
    import sys

    from PIL import Image

    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    outs = []
    for run in ("a", "b"):
        proc = subprocess.run([sys.executable, "-c", _RENDER, str(ROBOT), str(tmp_path / run)],
                              capture_output=True, text=True, env=env, timeout=600,
                              cwd=ROBOT.parents[1])
        if proc.returncode and "EGL" in proc.stderr:
            pytest.skip(f"no offscreen OpenGL here: {proc.stderr.strip().splitlines()[-1]}")
        assert proc.returncode == 0, proc.stderr[-2000:]
        outs.append(proc.stdout.split())
    sheet, gif = (Path(p) for p in outs[0])
    assert sheet.name == "fig7_sideways_frames.png" and gif.name == "fig7_sideways.gif"
    img = np.asarray(Image.open(sheet).convert("RGB"), dtype=float)
    assert img.std() > 20  # the field, lines, the robot: not a blank frame
    green = np.mean((img[..., 1] > img[..., 0] + 30) & (img[..., 1] > img[..., 2] + 30))
    assert green > 0.2  # the carpet fills much of every frame
    assert Image.open(gif).n_frames == 3
    for a, b in zip(outs[0], outs[1], strict=True):
        assert Path(a).read_bytes() == Path(b).read_bytes()  # same seed, same pictures
