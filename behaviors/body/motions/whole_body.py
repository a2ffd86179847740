"""``motion``: keyframe motions (kicks, get-ups) as one behavior of the trunk's layer.

Where it sits and why. The body-part layer of this robot is the trunk agent with the limbs as
its children (agents/trunk.py): the gait engine is one behavior there, writing the rows of the
trunk's per-child ``leg_command`` / ``arm_command`` and ``trunk_pitch``, and each limb applies
its row. A whole-body motion needs all limbs on one clock, so it is a behavior of the same layer
that writes the same actuators, finding the rows of the left and right limbs by its ``legs`` /
``arms`` params as the gait does (behaviors/body/limbs.py): it inhibits ``gait`` (and ``stand``)
through the YAML ``inhibits:`` list, the limbs keep following the trunk's targets, and no limb
ever has to be synchronised with a sibling.

Configuration from above. The robot layer selects the motion with its discrete ``motion``
actuator (priority arbitrated; ids in library.py; a required declared read, so a trunk with this
behavior under a parent without it is a load error). A motion starts on a *new* request (the
value changes to a non-zero id) and then runs to its end whatever the robot layer does: the
behavior is non-interruptible, and the request only has to be present on one trunk tick.
Requesting the same motion again needs the value to go back to 0 first, so a held request never
replays a motion. The one exception: a get-up requested while a kick plays (the kick made the
robot fall) replaces the kick at once.

Activation: 1 from a new non-zero ``motion`` request until the keyframes are done, else 0.
Writes: ``leg_command``, ``arm_command``, ``trunk_pitch``. Not ``gait_velocity``: the trunk's
actuator reads 0 on every tick the gait does not write it, so the robot layer's odometry stands
still while a motion runs.

Motions are designed in joint space (library.py). Every tick the sampled joint angles go back
into the interface spaces the limbs expect: the exact inverse of eqs (1)-(2) for the legs
(agents.leg_interface.joints_to_leg_interface) and of the arm interface; the limbs' kinematic
interfaces turn them into the same joint angles again.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from agents.arm import ARM_JOINTS, arm_interface_to_joints
from agents.leg_interface import ETA_MIN, LEG_JOINTS, gamma_limit, joints_to_leg_interface
from agents.leg_interface import leg_interface_to_joints as _leg_fwd
from behaviors.body.limbs import ArmNames, LegNames, WritesLimbs, side_rows
from behaviors.body.motions import library
from behaviors.body.motions.keyframes import Motion, MotionPlayer
from framework import Behavior, BehaviorParams, Read, register_behavior
from framework.params import unit

SIDES = ("left", "right")
LEG_NAMES = tuple(tuple(f"{s}_{r}" for r in LEG_JOINTS) for s in SIDES)
ARM_NAMES = tuple(tuple(f"{s}_{r}" for r in ARM_JOINTS) for s in SIDES)
JOINT_NAMES: tuple[str, ...] = (*LEG_NAMES[0], *LEG_NAMES[1], *ARM_NAMES[0], *ARM_NAMES[1],
                                "trunk_pitch")
_GETUPS = (library.GETUP_FRONT, library.GETUP_BACK)
_L = (slice(0, 6), slice(6, 12))
_A = (slice(12, 15), slice(15, 18))
_T = 18


def arm_joints_to_interface(q: np.ndarray, eta_min: float, elbow_flex_sign: float,
                            out: np.ndarray) -> np.ndarray:
    """Inverse of agents.arm.arm_interface_to_joints: (shoulder_pitch, shoulder_roll, elbow) ->
    an ARM_COMMAND vector; the elbow is limited to what the interface can express."""
    half_max = math.acos(eta_min)
    half = min(max(0.5 * float(q[2]) * elbow_flex_sign, 0.0), half_max)
    out[0] = q[1]
    out[1] = q[0] + half
    out[2] = (math.cos(half) - 1.0) / (1.0 - eta_min)
    return out


class MotionParams(BehaviorParams):
    """Which children are the limbs, and the limb kinematics the conversions need.

    The kinematic constants must be those of the leg and arm agents (their ``eta_min``,
    ``knee_min_rad``, ``elbow_flex_sign``), or a motion would not start from the pose the limbs
    hold. They are this behavior's own params, not read from the limb agents: a behavior sees
    its agent's sensors and actuators, never other agents' configuration. The defaults are
    robots/jupp.yaml's limbs; tests/soccer/test_motion_library.py checks every composition of
    the repository for agreement.
    """

    legs: LegNames = Field(default_factory=LegNames, description="the trunk's children that "
                           "are the left and right leg (rows of leg_command)")
    arms: ArmNames = Field(default_factory=ArmNames, description="the trunk's children that "
                           "are the left and right arm (rows of arm_command)")
    leg_eta_min: float = Field(default=ETA_MIN, gt=0.0, lt=1.0,
                               description="the legs' eta_min (eqs (1)-(2))", **unit("1"))
    knee_min_rad: float = Field(default=-2.6, ge=-math.pi, lt=0.0,
                                description="the legs' knee_min_rad (bounds the leg extension)")
    arm_eta_min: float = Field(default=0.5, gt=0.0, lt=1.0, description="the arms' eta_min",
                               **unit("1"))
    elbow_flex_sign: float = Field(
        ge=-1.0, le=1.0,
        default=1.0, description="the arms' elbow_flex_sign (+1 or -1)",
                                   **unit("1"))


@register_behavior("motion")
class WholeBodyMotion(WritesLimbs, Behavior):
    """Keyframe motions of the whole body, selected by the robot layer (see module docstring)."""

    Params = MotionParams
    interruptible: ClassVar[bool] = False
    writes: ClassVar[tuple[str, ...]] = ("leg_command", "arm_command", "trunk_pitch")
    config_reads: ClassVar[dict] = {
        "motion": Read(dtype="int", doc="motion request id (library.py), 0 none"),
    }
    limb_params: ClassVar[dict[str, str]] = {"legs": "leg_command", "arms": "arm_command"}

    def setup(self) -> None:
        """Once before t = 0: players for every library motion, the limb kinematics."""
        p = self.params
        self._leg_eta = p.leg_eta_min
        self._leg_gmin = gamma_limit(p.leg_eta_min, p.knee_min_rad)
        self._arm = (p.arm_eta_min, p.elbow_flex_sign)
        self.players: dict[int, MotionPlayer] = {
            mid: MotionPlayer(m, JOINT_NAMES) for mid, m in motions().items()
        }
        self._seen = 0
        self._pending = False
        self._player: MotionPlayer | None = None
        self._t0 = 0.0
        self._q0 = np.zeros(len(JOINT_NAMES))
        self._leg_rows = side_rows(self, "legs")
        self._arm_rows = side_rows(self, "arms")
        # whole-actuator buffers: rows of children the params do not name stay at 0
        self._legs = np.zeros_like(self.actuators["leg_command"])
        self._arms = np.zeros_like(self.actuators["arm_command"])

    def activation(self) -> float:
        """Every trunk tick: 1 on a new request and while the motion plays, else 0."""
        req = int(self.config["motion"])
        new = req != self._seen and req != 0
        self._seen = req
        if self._player is not None and not self._player.done(self.t - self._t0):
            if new and req in _GETUPS and self._player.motion.name.startswith("kick"):
                # fallen during a kick: the get-up takes over at once
                self._player = self.players[req]
                self._pending = True
            return 1.0
        if new and req in self.players:
            self._player = self.players[req]
            self._pending = True
            return 1.0
        if new:
            self.log("warning", f"unknown motion id {req}; ignored")
        self._player = None
        return 0.0

    def on_activate(self) -> None:
        """The tick a motion starts: begin from the trunk's current targets (the gait's pose)."""
        self._start()

    def _start(self) -> None:
        self._pending = False
        self._t0 = self.t
        a, q = self.actuators, self._q0
        for i in range(2):
            lc = a["leg_command"][self._leg_rows[i]]
            q[_L[i]] = _leg_fwd(lc[:3], lc[3:5], lc[5], self._leg_eta, self._leg_gmin)
            arm_interface_to_joints(a["arm_command"][self._arm_rows[i]], *self._arm, q[_A[i]])
        q[_T] = a["trunk_pitch"]
        assert self._player is not None
        self._player.start(q)
        self.log("info", f"motion {self._player.motion.name} starts "
                         f"({self._player.duration_s:.2f} s)")

    def execute(self) -> None:
        """Every trunk tick while playing: sample the keyframes, convert, write the targets."""
        if self._pending:  # a second motion requested right after the first ended
            self._start()
        assert self._player is not None
        q = self._player.sample(self.t - self._t0)
        for i in range(2):
            leg, foot, gamma = joints_to_leg_interface(q[_L[i]], self._leg_eta)
            row = self._leg_rows[i]
            self._legs[row, :3] = leg  # LEG_COMMAND order: leg r, p, y, foot r, p, gamma
            self._legs[row, 3:5] = foot
            self._legs[row, 5] = gamma
            arm_joints_to_interface(q[_A[i]], *self._arm, self._arms[self._arm_rows[i]])
        self.write("leg_command", self._legs)
        self.write("arm_command", self._arms)
        self.write("trunk_pitch", float(q[_T]))

    def done(self) -> bool:
        """Asked while running: the keyframes have all been played."""
        return self._player is None or self._player.done(self.t - self._t0)

    def on_deactivate(self) -> None:
        """The tick the motion has ended (the gait takes over again, fading in)."""
        self.log("info", "motion ends")
        self._player = None


def motions() -> dict[int, Motion]:
    """The library's motions by id."""
    return dict(library.MOTIONS)
