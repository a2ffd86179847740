"""Runs of the robot file's whole hierarchy on MuJoCo: repeatable, several robots in lockstep."""

from __future__ import annotations

import numpy as np
import yaml
from simtest_helpers import ROOT, raw_robot_file

from sim.session import Session

JUPP = ROOT / "robots" / "jupp.yaml"


def test_full_hierarchy_run_is_bit_for_bit_repeatable():
    a = Session(JUPP, seed=5, on_error="raise")
    a.run(1.0)
    qa = a.world.data.qpos.copy()
    b = Session(JUPP, seed=5, on_error="raise")
    b.run(1.0)
    assert np.array_equal(qa, b.world.data.qpos)
    b.reset(5)
    b.run(1.0)
    assert np.array_equal(qa, b.world.data.qpos)


def test_two_robots_with_their_own_hierarchies(tmp_path):
    data = raw_robot_file()
    data["world"]["robots"] = [
        {"name": "jupp", "pos": "0 0 m", "yaw": "0 deg"},
        {"name": "sepp", "pos": "-1 1 m", "yaw": "90 deg"},
        {"name": "max", "file": str(ROOT / "robots" / "max.yaml"), "pos": "1 -1 m"},
    ]
    path = tmp_path / "three.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    s = Session(path, seed=2, on_error="raise")
    assert len(s.runtimes) == 3
    s.run(1.0)
    assert s.world.step == 900
    for rt in s.runtimes:  # every runtime reached the end of the run on its own schedule
        assert rt.t_s > 1.0 - 1 / 180 - 1e-9
    for st in s.stats:
        assert st.fallen_at_s is None
    names = [b.layout.instance for b in s.sim.backends]
    assert names == ["jupp", "sepp", "max"]


def test_hierarchy_holds_the_stand_pose():
    # the robot file as a newcomer runs it: gait_enable starts False, so the trunk's stand
    # behavior holds the pose through legs and joint agents
    s = Session(JUPP, seed=0, on_error="raise")
    assert not s.runtimes[0].agents["jupp"].actuators["gait_enable"]
    s.run(10.0)
    (st,) = s.stats
    assert st.fallen_at_s is None
    assert st.max_tilt_deg < 2.0
    assert st.warnings == 0  # no saturated servo, no tracking error
