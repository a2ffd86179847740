"""Joint agents (agents/joint.py): 12 ms targets interpolated at 180 Hz, limits, relax, monitoring.

A test body-part kind (registered here, as any user kind would be) writes a scripted target into
the per-child ``joint_target`` actuator every 12 ms; the joint agents run on the framework's
``KinematicBackend`` (ideal servos) or a variant that reports a stuck servo.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
import pytest

from agents.limb import JOINT_TARGET
from framework import (
    Actuator,
    Agent,
    AgentParams,
    Behavior,
    BehaviorParams,
    KinematicBackend,
    register_agent_kind,
    register_behavior,
)
from framework.composition import load_composition
from framework.errors import ConfigError
from framework.registry import AGENT_KINDS
from framework.runtime import Runtime

JOINTS = ("j_a", "j_b")


class _PartParams(AgentParams):
    pass


if "simtest_part" not in AGENT_KINDS:

    @register_agent_kind("simtest_part")
    class _Part(Agent):
        Params = _PartParams
        actuators_spec: ClassVar[dict] = {
            "q": Actuator(shape=(2,), unit="rad"),
            "relax_a": Actuator(dtype="bool"),
            JOINT_TARGET: Actuator(per_child=True, unit="rad"),
            "joint_relax": Actuator(per_child=True, dtype="bool"),
        }

        def actuate(self) -> None:
            # q[i] is meant for child i; only the joint children have rows (Agent.slots)
            q, target = self.actuators["q"], self.actuators[JOINT_TARGET]
            for i, c in enumerate(self.children):
                row = self.slots(JOINT_TARGET).get(c.name)
                if row is not None:
                    target[row] = q[i]
            first = self.slots("joint_relax").get(self.children[0].name)
            if first is not None:
                self.actuators["joint_relax"][first] = self.actuators["relax_a"]

    class _ScriptParams(BehaviorParams):
        step_at_s: float = 0.024
        q: tuple[float, float] = (0.1, -0.05)
        relax_at_s: float = 1e9

    @register_behavior("simtest_script")
    class _Script(Behavior):
        Params = _ScriptParams
        writes: ClassVar[tuple[str, ...]] = ("q", "relax_a")

        def execute(self) -> None:
            on = self.t >= self.params.step_at_s - 1e-9
            self.write("q", np.array(self.params.q) if on else np.zeros(2))
            self.write("relax_a", self.t >= self.params.relax_at_s - 1e-9)


def _composition(tmp_path, joint_params: str = "", script: str = "") -> str:
    text = f"""
agents:
  part:
    kind: simtest_part
    period_s: 0.012
    behaviors:
      script: {{type: simtest_script, params: {{{script}}}}}
    children:
      j_a: {{kind: joint, rate_hz: 180, params: {{joint: j_a{joint_params}}}}}
      j_b: {{kind: joint, rate_hz: 180, params: {{joint: j_b{joint_params}}}}}
"""
    p = tmp_path / "joints.yaml"
    p.write_text(text)
    return str(p)


def _run(path, backend, seconds=0.1):
    comp = load_composition(path, entry_points=False)
    rt = Runtime(comp, backend, on_error="raise")
    group = rt.groups[next(iter(rt.groups))]
    log = []

    def obs(inst):
        for v in inst.layers:
            if v.members:
                log.append((inst.t_s, np.array(v.sensors["target_rad"])))

    rt.add_observer(obs)
    rt.run(seconds)
    return rt, group, log


def test_targets_are_interpolated_linearly_over_12_ms(tmp_path):
    rt, _, log = _run(_composition(tmp_path), KinematicBackend(JOINTS))
    dt, P = 1 / 180, 0.012
    for t, q in log:
        t_k = math.floor((t + 1e-9) / P) * P  # the parent's last tick
        if t_k < 0.024 - 1e-9:
            assert np.all(q == 0.0)
        elif t >= 0.036 + 1e-9:
            np.testing.assert_allclose(q, [0.1, -0.05])
        elif t_k == pytest.approx(0.024):
            # started at 0 when the new target arrived; the first tick already steps
            alpha = min(1.0, (t - 0.024 + dt) / P)
            np.testing.assert_allclose(q, alpha * np.array([0.1, -0.05]), atol=1e-12)
    # the backend received every tick's targets (ideal servos follow them)
    assert rt.backend.writes == sum(1 for _ in log)
    np.testing.assert_allclose(rt.backend.frame.joint_pos_rad, [0.1, -0.05])


def test_speed_and_range_limits(tmp_path):
    limits = ", max_speed_rad_s: 2.0, min_rad: -0.02, max_rad: 0.5"
    path = _composition(tmp_path, joint_params=limits, script="q: [1.0, -1.0]")
    _, _, log = _run(path, KinematicBackend(JOINTS), seconds=0.6)
    steps = np.diff(np.array([q for _, q in log]), axis=0)
    assert np.abs(steps).max() <= 2.0 / 180 + 1e-12  # never faster than the speed limit
    assert np.abs(steps[:, 0]).max() == pytest.approx(2.0 / 180)  # and at it while far off
    final = log[-1][1]
    np.testing.assert_allclose(final, [0.5, -0.02])  # clipped to the joint range


def test_relax_on_request(tmp_path):
    path = _composition(tmp_path, script="relax_at_s: 0.06")
    backend = KinematicBackend(JOINTS)
    _, group, _ = _run(path, backend, seconds=0.1)
    assert list(backend._relaxed) == [True, False]
    # a relaxed joint's target follows its measured position (no jump when powered again)
    assert group.sensors["target_rad"][0] == pytest.approx(group.sensors["pos_rad"][0])


class _StuckServo(KinematicBackend):
    """Joint 0 does not move and reports full duty; joint 1 reads NaN after 0.05 s."""

    def advance_to(self, t_s: float) -> None:
        super().advance_to(t_s)
        self.frame.joint_pos_rad[0] = 0.0
        self.frame.joint_duty[0] = 1.0
        if t_s >= 0.05:
            self.frame.joint_pos_rad[1] = float("nan")


def test_monitoring_logs_saturation_tracking_error_and_nan(tmp_path):
    path = _composition(tmp_path, joint_params=", monitor_time_s: 0.05, max_error_rad: 0.05",
                        script="q: [0.3, 0.02]")
    rt, group, _ = _run(path, _StuckServo(JOINTS), seconds=0.5)
    texts = [e.text for e in rt.events.of(level="warning")]
    assert sum("servo saturated: j_a" in t for t in texts) == 1  # logged once per episode
    assert sum("tracking error: j_a" in t for t in texts) == 1
    assert sum("non-finite joint measurement" in t for t in texts) == 1
    assert bool(group.sensors["saturated"][0]) and not bool(group.sensors["saturated"][1])
    assert math.isfinite(group.sensors["pos_rad"][1])  # the NaN was not propagated
    assert group.sensors["error_rad"][0] == pytest.approx(0.3)


def test_unknown_backend_joint_is_a_clear_error(tmp_path):
    # a joint name the backend lacks is a composition error with file, line, key path and
    # the closest name, not a bare ValueError from setup()
    comp = load_composition(_composition(tmp_path), entry_points=False)
    with pytest.raises(ConfigError) as info:
        Runtime(comp, KinematicBackend(("j_a", "j_bb")), on_error="raise")
    (issue,) = info.value.issues
    assert issue.file.endswith("joints.yaml") and issue.line == 10  # the j_b line
    assert issue.path == ("agents", "part", "children", "j_b", "params", "joint")
    assert issue.found == "'j_b'" and issue.suggestion == "j_bb"


@pytest.mark.parametrize("rate_a_hz, n_groups", [(180, 1), (90, 2)])
def test_joint_groups_share_the_backend_vectors(tmp_path, rate_a_hz, n_groups):
    # the trunk joint is one level above the leg joints: at one rate all leaf joints form one
    # group (framework/build.py); at another rate two groups, and neither may reset the
    # other's joints when it writes the backend's whole target/relax vectors
    text = f"""
agents:
  part:
    kind: simtest_part
    period_s: 0.012
    behaviors:
      script: {{type: simtest_script, params: {{q: [0.2, -0.1], relax_at_s: 0.05}}}}
    children:
      j_a: {{kind: joint, rate_hz: {rate_a_hz}, params: {{joint: j_a}}}}
      sub:
        kind: simtest_part
        period_s: 0.012
        behaviors:
          script: {{type: simtest_script, params: {{q: [0.3, 0.0]}}}}
        children:
          j_b: {{kind: joint, rate_hz: 180, params: {{joint: j_b}}}}
          j_c: {{kind: joint, rate_hz: 180, params: {{joint: j_c}}}}
"""
    p = tmp_path / "two_groups.yaml"
    p.write_text(text)
    backend = KinematicBackend(("j_a", "j_b", "j_c"))
    rt = Runtime(load_composition(p, entry_points=False), backend, on_error="raise")
    assert len(rt.groups) == n_groups
    rt.run(0.2)
    # j_a reached 0.2 and was relaxed at 0.05 s (its target follows the measured 0.2); j_b, j_c
    # reached theirs; no group's write reset another group's entries
    np.testing.assert_allclose(backend._target, [0.2, 0.3, 0.0])
    assert list(backend._relaxed) == [True, False, False]
