"""`jupp plot gait` writes the Fig. 3-5 equivalents from the robot file's constants."""

from __future__ import annotations

from pathlib import Path

from behaviors.gait_plot import main

ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"


def test_plot_gait_writes_three_pngs(tmp_path, capsys):
    assert main(["gait", "--robot", str(ROBOT), "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["fig3_forward.png", "fig4_sideways.png", "fig5_turning.png"]
    for p in tmp_path.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 20_000
    assert "fig3_forward.png" in capsys.readouterr().out
