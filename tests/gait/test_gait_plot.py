"""`jupp plot gait` writes the Fig. 3-5 equivalents from the robot file's constants."""

from __future__ import annotations

from pathlib import Path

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
