"""A fall in the default robot composition (robots/jupp.yaml) is detected, logged once, and the
gait stops stepping on the floor (behaviors/robot/fall.py), standing or walking; seeded
simulations."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from behaviors.robot.fall import describe_fall
from sim.session import Session

ROOT = Path(__file__).resolve().parents[2]


def _pushed(tmp_path: Path, fx: float, fy: float, t_s: float) -> Path:
    path = tmp_path / "pushed.yaml"
    path.write_text(
        f"extends: {str(ROOT / 'robots' / 'jupp.yaml')!r}\n"
        "world_agents:\n"
        "  referee: {kind: scenario, rate_hz: 83.333333333333, "
        f"params: {{pushes: [[{t_s}, {fx}, {fy}, 0.0, 0.15]]}}}}\n")
    return path


def _falls(session: Session) -> list[str]:
    return [e.text for e in session.runtimes[0].events.events
            if e.level == "warning" and "fall detected" in e.text]


def _activations(session: Session, agent: str) -> dict[str, float]:
    return {b.name: b.activation for b in session.runtimes[0].views[agent].behaviors}


@pytest.mark.parametrize(("fx", "fy", "side"), [(40.0, 0.0, "face down"),
                                                (0.0, 40.0, "on its left side")])
def test_standing_robot_pushed_over_logs_one_fall(tmp_path, fx, fy, side):
    s = Session(_pushed(tmp_path, fx, fy, 1.0), seed=0, on_error="raise")
    s.run(5.0)  # falls at ~1.3 s, detected after the hold time, then lies for 3 s
    (st,) = s.stats
    assert st.fallen_at_s is not None
    falls = _falls(s)
    assert len(falls) == 1, falls  # once per fall, not every tick
    assert side in falls[0]
    t_detect = float(falls[0].split("at t = ")[1].split(" s")[0])
    assert st.fallen_at_s < t_detect < st.fallen_at_s + 1.0
    assert _activations(s, "jupp")["fall_guard"] == 1.0
    assert _activations(s, "trunk") == {"stand": 1.0, "gait": 0.0}


def test_walking_robot_pushed_over_stops_stepping(tmp_path):
    s = Session(_pushed(tmp_path, -40.0, 0.0, 2.0), seed=1, on_error="raise")
    robot = s.runtimes[0].agents["jupp"]
    robot.actuators["gait_enable"] = True
    robot.actuators["walk"][:] = (0.1, 0.0, 0.0)  # 10 cm/s forward
    s.run(1.5)
    assert _activations(s, "trunk")["gait"] == 1.0 and not _falls(s)
    s.run(3.5)
    assert s.stats[0].fallen_at_s is not None
    falls = _falls(s)
    assert len(falls) == 1 and "face up" in falls[0], falls
    assert not robot.actuators["gait_enable"]
    assert _activations(s, "trunk") == {"stand": 1.0, "gait": 0.0}
    # the legs hold the stand pose instead of swinging on the floor
    assert abs(s.runtimes[0].views["trunk"].actuators["leg_command"]).max() < 1e-9


def test_unperturbed_default_composition_never_reports_a_fall():
    s = Session(ROOT / "robots" / "jupp.yaml", seed=3, on_error="raise")
    s.run(3.0)
    assert not _falls(s) and _activations(s, "jupp")["fall_guard"] == 0.0


def test_describe_fall_side_from_the_attitude():
    down = math.pi / 2  # lying: |pitch| or |roll| ~ 90 deg
    assert describe_fall(1, 0.0, down)[0] == "face down"       # nose down: pitch > 0
    assert describe_fall(2, 0.0, -down)[0] == "face up"
    assert describe_fall(1, down, 0.02)[0] == "on its right side"  # left side up: roll > 0
    assert describe_fall(2, -down, -0.02)[0] == "on its left side"
    side, roll, pitch = describe_fall(1, 0.05, 1.4)
    assert side == "face down" and (roll, pitch) == pytest.approx((2.865, 80.214), abs=1e-3)
    # a sensor fault: the state decides, the angles say nan
    side, roll, pitch = describe_fall(1, float("nan"), 0.0)
    assert side == "face down" and math.isnan(pitch) and math.isnan(roll)
