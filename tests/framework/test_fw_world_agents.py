"""World-level agents in the framework alone: a kind with ``world_level = True`` is declared
under ``world_agents:``, built by ``Runtime(..., roots="world_agents")`` apart from the robot's
``agents:``, checked by ``check_build``, and kept out of a robot's tree (and robot kinds out of
``world_agents:``) at load, with file and line."""

from __future__ import annotations

from typing import ClassVar

import pytest
from fw_helpers import compose, runtime

from framework import Agent, ConfigError, Sensor, register_agent_kind
from framework.build import check_build
from framework.runtime import tick_counts


@register_agent_kind("t_umpire")
class TUmpire(Agent):
    """A world-level test kind: counts its own ticks."""

    world_level: ClassVar[bool] = True
    sensors_spec: ClassVar = {"calls": Sensor(dtype="int")}

    def sense(self) -> None:
        self.sensors["calls"] = self.sensors["calls"] + 1


BOTH = """
    agents:
      bot: {kind: t_node, period_s: 0.01}
    world_agents:
      umpire: {kind: t_umpire, rate_hz: 25}
"""


def test_each_root_set_builds_into_its_own_runtime(tmp_path):
    comp = compose(tmp_path, BOTH)
    check_build(comp)
    robot, world = runtime(comp), runtime(comp, roots="world_agents")
    assert list(robot.agents) == ["bot"] and list(world.agents) == ["umpire"]
    world.run(1.0)
    assert tick_counts(world) == {"umpire": 25}
    assert world.agents["umpire"].sensors["calls"] == 25
    world.reset(0)
    assert world.agents["umpire"].sensors["calls"] == 0


def _issue(tmp_path, text: str):
    with pytest.raises(ConfigError) as info:
        compose(tmp_path, text)
    (issue,) = info.value.issues
    return issue


def test_a_world_kind_in_a_robot_tree_is_refused_at_its_kind_line(tmp_path):
    issue = _issue(tmp_path, """
        agents:
          bot:
            kind: t_node
            period_s: 0.01
            children:
              umpire: {kind: t_umpire, rate_hz: 25}
    """)
    assert issue.line == 7 and issue.path == ("agents", "bot", "children", "umpire", "kind")
    assert "expected a robot agent kind inside a robot's tree, found 't_umpire', a world-level " \
        "kind" in str(issue) and "top-level `world_agents:`" in str(issue)


def test_a_robot_kind_under_world_agents_is_refused(tmp_path):
    issue = _issue(tmp_path, """
        world_agents:
          umpire:
            kind: t_umpire
            rate_hz: 25
            children:
              helper: {kind: t_node, period_s: 0.04}
    """)
    assert issue.path == ("world_agents", "umpire", "children", "helper", "kind")
    assert "expected a world-level agent kind (" in str(issue) and "t_umpire" in str(issue)
    assert "found 't_node', a robot kind" in str(issue)


def test_names_are_unique_across_robot_and_world_agents(tmp_path):
    issue = _issue(tmp_path, """
        agents:
          umpire: {kind: t_node, period_s: 0.01}
        world_agents:
          umpire: {kind: t_umpire, rate_hz: 25}
    """)
    assert issue.path == ("world_agents", "umpire") and "a unique agent name" in str(issue)
