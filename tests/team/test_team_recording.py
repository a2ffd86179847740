"""``jupp run demos/match_2v2.yaml --rrd``: all four robots in the recording, each robot's
hierarchy, graph, log and cost under its own name, team colours in 3D, a team view and a tab
per robot in the blueprint. A seeded 2 s run, read back from the file."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "inspect"))

from inspect_rrd import blueprint_containers, blueprint_strings, read_recording  # noqa: E402

from jupp.run import main as run_main  # noqa: E402

ROBOTS = ("jupp", "sepp", "jupp_b", "sepp_b")


def _rgb(packed: int) -> tuple[int, int, int]:
    return (packed >> 24) & 255, (packed >> 16) & 255, (packed >> 8) & 255


def test_a_match_records_every_robot_under_its_own_name(tmp_path, capsys):
    rrd = tmp_path / "match.rrd"
    assert run_main([str(ROOT / "demos" / "match_2v2.yaml"), "--duration", "2", "--seed", "4",
                     "--rrd", str(rrd)]) == 0
    capsys.readouterr()
    r = read_recording(rrd)
    for robot in ROBOTS:
        # the same agent names in every robot, so only the robot level keeps them apart
        assert f"agents/{robot}/team/jupp/trunk/left_leg/actuators/angle" in r, robot
        assert f"agents/{robot}/team/jupp/trunk/left_leg/joints/pos_rad" in r, robot
        assert f"agents/{robot}/team/actuators/state" in r, robot
        assert f"hierarchy/{robot}" in r and f"log/{robot}" in r and f"cost/{robot}/robot" in r
        texts = [x[0] for x in r[f"log/{robot}"]["TextLog:text"][1]]
        assert "team/assign_roles: activated (a=1)" in texts
        # the team layer's role logged on each of its own ticks
        t, rows = r[f"agents/{robot}/team/actuators/state"]["Scalars:scalars"]
        assert len(t) > 0 and rows[-1][0] in (0.0, 1.0, 2.0)
    assert not [k for k in r if k.startswith(("agents/team", "hierarchy/team"))]
    assert "hierarchy" not in r  # no unnamed graph beside the robots' ones
    # the game controller's events in the shared log, its state beside the robots
    shared = [x[0] for x in r["log"]["TextLog:text"][1]]
    assert any(s.startswith("game_controller: ") for s in shared)
    assert "world/agents/game_controller/sensors" in r
    # 3D: the core of each robot wears its team's colour (demos/match_2v2.yaml world.teams)
    red = _rgb(r["world/bodies/jupp.trunk/jupp.trunk"]["Boxes3D:colors"][1][0][0])
    blue = _rgb(r["world/bodies/sepp_b.trunk/sepp_b.trunk"]["Boxes3D:colors"][1][0][0])
    assert red == (204, 38, 38) and blue == (38, 76, 230)
    # the blueprint: the team view first, then one tab per robot holding that robot's tabs
    names = blueprint_strings(rrd, "ContainerBlueprint:display_name")
    assert {"team view", *ROBOTS} <= set(names)
    views = blueprint_containers(rrd)
    assert "world" in views["field and log"]
    plots = views["roles and game"]
    assert "world/agents/game_controller/sensors" in plots
    assert {f"agents/{robot}/team/actuators/state" for robot in ROBOTS} <= set(plots)
    origins = blueprint_strings(rrd, "ViewBlueprint:space_origin")
    for robot in ROBOTS:
        assert f"world/follow/{robot}" in origins and f"hierarchy/{robot}" in origins
