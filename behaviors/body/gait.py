"""The gait as behaviors: the engine in the trunk's layer, followers in the limbs' layers.

How the paper's central clock fits an architecture where siblings never read each other
(agents/trunk.py explains the hierarchy robot -> trunk -> legs, arms):

* ``gait`` (trunk layer) owns one :class:`behaviors.body.gait_engine.GaitEngine`. Every trunk tick
  it reads the robot's ``walk`` actuator (held value, :data:`agents.robot.WALK` fields), ramps and
  limits it, evaluates the clock and eqs (5)-(28) for both legs and both arms once, and writes
  each leg's row of the trunk's per-child ``leg_command`` and each arm's row of ``arm_command``
  (the rows of the children its ``legs`` / ``arms`` params name, behaviors/body/limbs.py), and
  ``trunk_pitch``, ``phi_trunk`` and ``gait_velocity``. ``walk`` and ``gait_velocity`` are
  REP-103 (forward m/s, left m/s, ccw rad/s); the engine converts to and from the paper's signs
  at its boundary. All gait constants are this behavior's params, under the paper's names
  (robots/jupp.yaml). With ``feedback.enabled`` it also reads the trunk's attitude and rate
  (declared, optional ``sensor_reads``) into :class:`behaviors.body.attitude_feedback.
  AttitudeFeedback`, whose responses the engine applies in the same tick.
* ``leg_gait`` / ``arm_gait`` (limb layers) copy their row of the trunk's ``leg_command`` /
  ``arm_command`` into the limb's own actuator of the same name and fields. Their declared read
  is what gives the limb its row. They are what a limb-level motion (a kick in the leg layer)
  inhibits; on release they blend from wherever the motion left the limb back into the running
  gait over ``fade_s``.

Inhibition and resumption: the clock is a function of simulated time and keeps running while the
gait is inhibited. When ``gait`` itself is re-activated (after ``stand`` or a whole-body motion
in the trunk layer released it) the engine restarts with a_Robot = 0 and fades in from the
trunk's current targets, so the robot starts with steps in place and ramps up to the command.
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, create_model

from agents.arm import ARM_COMMAND
from agents.attitude import ATTITUDE, ATTITUDE_RATE
from agents.leg_interface import LEG_COMMAND
from agents.robot import WALK
from behaviors.body.attitude_feedback import AttitudeFeedback, AttitudeFeedbackParams
from behaviors.body.gait_engine import GaitEngine, RampLimits
from behaviors.body.gait_equations import PRINTED_VARIANTS, GaitConstants
from behaviors.body.limbs import ArmNames, LegNames, WritesLimbs, side_rows
from framework import Behavior, BehaviorParams, Fields, Read, register_behavior
from framework.params import unit

_PI = math.pi
#: Ranges of the gait params (pydantic ``Field`` constraints, so ``jupp check`` reports a value
#: outside them with file, line and key). Each says what the equations need, with a margin for
#: tuning, not what Jupp uses: a clock that runs (psi > 0, 0.2-5 steps/s), phase rates v_* > 0,
#: phase offsets within half a cycle, non-negative magnitudes where the paper takes an absolute
#: value (a_Shift, a_Short, a_Load grow with the speed), an envelope of positive swing
#: amplitudes below the 1.2 rad where eq (3)'s asin and a 28 cm leg stop making steps (Jupp
#: sustains a_p 0.53 rad, a_r 0.13, a_y 0.78), ramps > 0 (0 would never start walking), fades
#: >= 0. Coefficients whose sign is a tuning choice (foot_shift, foot_bal_*, leg_bal_*, arm
#: offsets) are only kept within +-2 (rad per rad, or rad).
_BOUNDS: dict[str, dict[str, float]] = {
    "psi": {"ge": 0.2, "le": 5.0},
    "leg_length_m": {"gt": 0.0, "le": 2.0},
    "a_shift_0": {"ge": 0.0, "le": 0.5}, "a_shift_speed": {"ge": 0.0, "le": 2.0},
    "a_shift_lateral": {"ge": 0.0, "le": 2.0},
    "v_short": {"gt": 0.0, "le": 10.0}, "o_short": {"ge": -_PI, "le": _PI},
    "a_short_0": {"ge": 0.0, "le": 1.0}, "a_short_speed": {"ge": 0.0, "le": 5.0},
    "c_foot_short": {"ge": 0.0, "le": 2.0},
    "v_load": {"gt": 0.0, "le": 10.0},
    "a_load_0": {"ge": 0.0, "le": 0.5}, "a_load_speed": {"ge": 0.0, "le": 2.0},
    "v_swing": {"gt": 0.0, "le": 10.0}, "o_swing": {"ge": -_PI, "le": _PI},
    "foot_bal_r_phase": {"ge": -_PI, "le": _PI}, "foot_bal_p_phase": {"ge": -_PI, "le": _PI},
    "a_r_max": {"gt": 0.0, "le": 1.2}, "a_p_max": {"gt": 0.0, "le": 1.2},
    "a_p_min": {"ge": -1.2, "lt": 0.0}, "a_y_max": {"gt": 0.0, "le": 1.2},
    "envelope_q": {"ge": 0.3, "le": 1.0},
    "arm_swing": {"ge": 0.0, "le": 2.0},
    "ramp_r": {"gt": 0.0, "le": 10.0}, "ramp_p": {"gt": 0.0, "le": 10.0},
    "ramp_y": {"gt": 0.0, "le": 10.0}, "fade_s": {"ge": 0.0, "le": 10.0},
    "phi0": {"ge": -_PI, "le": _PI},
}
_SIGNED = {"ge": -2.0, "le": 2.0}
#: unit and meaning of every gait constant (paper names; gamma, the leg extension, is a
#: fraction of the leg length, so the shortening and loading amplitudes carry unit 1)
_DOCS: dict[str, tuple[str, str]] = {
    "psi": ("steps/s", "step frequency psi; the trunk clock runs at pi psi rad/s (section VI)"),
    "leg_length_m": ("m", "l of eq (3), hip to ankle; default: the robot file's "
                     "robot.leg_length"),
    "a_shift_0": ("rad", "eq (5): lateral hip shift amplitude a_Shift when standing"),
    "a_shift_speed": ("rad/rad", "eq (5): growth of a_Shift with the swing amplitude "
                      "|(a_r, a_p)|"),
    "a_shift_lateral": ("rad/rad", "eq (5): growth of a_Shift with the sideways amplitude "
                        "|a_r|"),
    "foot_shift": ("rad/rad", "eq (7): foot roll against the shift, theta_FootShift = "
                   "foot_shift * theta_Shift"),
    "v_short": ("1", "eq (8): phase rate of shortening (the swing leg shortens in 1/v_short "
                "of a step)"),
    "o_short": ("rad", "eq (8): phase offset of shortening"),
    "a_short_0": ("1", "shortening amplitude a_Short when standing (fraction of the leg "
                  "length, gamma)"),
    "a_short_speed": ("1/rad", "growth of a_Short with the swing amplitude |(a_r, a_p)|"),
    "c_foot_short": ("rad", "foot pitch per unit of shortening, theta_FootShort (printed 1.25, "
                     "docs/paper-notes.md)"),
    "v_load": ("1", "eqs (9)-(11): phase rate of loading (the stance leg's short dip)"),
    "a_load_0": ("1", "eqs (9)-(11): loading amplitude when standing (fraction of the leg "
                 "length)"),
    "a_load_speed": ("1/rad", "eqs (9)-(11): growth of the loading amplitude with |(a_r, a_p)|"),
    "v_swing": ("1", "eq (12): phase rate of swinging"),
    "o_swing": ("rad", "eq (12): phase offset of swinging"),
    "foot_swing_r": ("rad/rad", "eq (17): foot roll per unit of the leg's roll swing"),
    "foot_swing_p": ("rad/rad", "eq (18): foot pitch per unit of the leg's pitch swing"),
    "foot_bal_r": ("rad/rad", "eq (19): foot roll balance per unit of a_r"),
    "foot_bal_r_phase": ("rad", "eq (19): phase of the foot roll balance"),
    "foot_bal_p_0": ("rad", "eq (20): constant foot pitch balance"),
    "foot_bal_p_speed": ("rad/rad", "eq (20): foot pitch balance per unit of a_p"),
    "foot_bal_p_osc": ("rad/rad", "eq (21): oscillating foot pitch balance per unit of a_p "
                       "(at twice the step frequency)"),
    "foot_bal_p_phase": ("rad", "eq (21): phase of the oscillating foot pitch balance"),
    "leg_bal_r_0": ("rad", "eq (22): constant leg roll balance (legs apart)"),
    "leg_bal_r_lateral": ("rad/rad", "eq (22): leg roll balance per unit of sideways "
                          "amplitude"),
    "leg_bal_r_turn": ("rad/rad", "eq (22): leg roll balance per unit of |a_y| (turning)"),
    "a_r_max": ("rad", "envelope: largest sideways swing amplitude |a_r| (eq (3) stays "
                "feasible)"),
    "a_p_max": ("rad", "envelope: largest forward swing amplitude a_p"),
    "a_p_min": ("rad", "envelope: most negative (backward) swing amplitude a_p"),
    "a_y_max": ("rad", "envelope: largest turning amplitude |a_y|"),
    "envelope_q": ("1", "envelope: exponent q of the combined limit sum |a_i/a_i_max|^q <= 1 "
                   "(1: the diamond; < 1: combinations drawn further in)"),
    "arm_swing": ("rad/rad", "arm pitch per unit of the contralateral leg's pitch swing "
                  "(section V-C)"),
    "arm_roll_0": ("rad", "arm roll outward while walking (clears the swaying hips)"),
    "arm_extension_0": ("1", "arm extension gamma while walking (< 0: elbows bent)"),
    "trunk_pitch_0": ("rad", "trunk joint pitch while walking"),
    "ramp_r": ("rad/s", "largest rate of change of a_r (the command is ramped)"),
    "ramp_p": ("rad/s", "largest rate of change of a_p"),
    "ramp_y": ("rad/s", "largest rate of change of a_y"),
    "fade_s": ("s", "blend from the current pose into the gait when it starts"),
    "phi0": ("rad", "trunk phase phi_Trunk at t = 0"),
}


def _field(name: str, default: float | None) -> object:
    symbol, doc = _DOCS[name]
    return Field(default=default, description=doc, **_BOUNDS.get(name, _SIGNED), **unit(symbol))


def _params_model() -> type[BehaviorParams]:
    spec: dict = {f.name: (float, _field(f.name, f.default)) for f in fields(GaitConstants)
                  if f.name != "printed"}
    # departures from the paper to undo (docs/paper-notes.md); a list of PRINTED_VARIANTS names
    spec["printed"] = (list[Literal[tuple(PRINTED_VARIANTS)]], Field(  # type: ignore[valid-type]
        default_factory=list, description="names of departures from the printed equations to "
        "undo (evidence runs): " + ", ".join(PRINTED_VARIANTS)))
    # l of eq (3): by default the robot file's robot.leg_length (see resolve_leg_length)
    spec["leg_length_m"] = (float | None, _field("leg_length_m", None))
    spec.update({f.name: (float, _field(f.name, f.default)) for f in fields(RampLimits)})
    spec["legs"] = (LegNames, Field(default_factory=LegNames,
                                    description="the trunk's children that are the left and "
                                    "right leg (rows of leg_command)"))
    spec["arms"] = (ArmNames, Field(default_factory=ArmNames,
                                    description="the trunk's children that are the left and "
                                    "right arm (rows of arm_command)"))
    spec["feedback"] = (AttitudeFeedbackParams, Field(
        default_factory=AttitudeFeedbackParams,
        description="attitude feedback: slowing down, tilting against a disturbance, lunge "
        "steps (behaviors/body/attitude_feedback.py); off by default"))
    model = create_model("GaitParams", __base__=BehaviorParams, **spec)  # type: ignore[call-overload]
    model.__doc__ = ("Gait constants (behaviors/body/gait_equations.GaitConstants, paper names) "
                     "and ramp limits (behaviors/body/gait_engine.RampLimits).")
    return model


GaitParams = _params_model()


def resolve_leg_length(p: BehaviorParams, composition: object | None) -> float:
    """l of eq (3): the gait param if set, else the composition's ``robot.leg_length``."""
    if p.leg_length_m is not None:
        return float(p.leg_length_m)
    robot = composition.section("robot") if composition is not None else None
    length = robot.leg_length if robot is not None else None
    if length is None:
        raise ValueError("gait: no leg_length_m param and no robot.leg_length in the composition "
                         "(eq (3) needs the leg length l)")
    return float(length)


def split_params(p: BehaviorParams, composition: object | None = None
                 ) -> tuple[GaitConstants, RampLimits]:
    """The engine's constants and ramp limits from validated params (+ the robot's leg length)."""
    d = p.model_dump()
    d["leg_length_m"] = resolve_leg_length(p, composition)
    d["printed"] = frozenset(d["printed"])
    return (GaitConstants(**{f.name: d[f.name] for f in fields(GaitConstants)}),
            RampLimits(**{f.name: d[f.name] for f in fields(RampLimits)}))


@register_behavior("gait")
class Gait(WritesLimbs, Behavior):
    """The omnidirectional gait engine of the trunk layer.

    Activation: 1 while the robot's ``gait_enable`` actuator is True, else 0 (a ``stand`` or a
    motion behavior in the same layer inhibits it in addition). Writes the trunk's limb rows.
    """

    Params = GaitParams
    writes: ClassVar[tuple[str, ...]] = (
        "leg_command", "arm_command", "trunk_pitch", "phi_trunk", "gait_velocity",
    )
    config_reads: ClassVar[dict] = {
        "walk": WALK.read(doc="walking command (REP-103)"),
        "gait_enable": Read(dtype="bool", doc="True: step; False: the gait is off"),
    }
    # the trunk's attitude (agents/attitude.py), for the feedback; a gait without feedback
    # needs no imu, so the reads are optional and setup insists on them only with feedback on
    sensor_reads: ClassVar[dict] = {
        "attitude_rad": ATTITUDE.read(optional=True, frame="trunk", doc="fused trunk attitude"),
        "attitude_rate_rad_s": ATTITUDE_RATE.read(optional=True, frame="trunk",
                                                  doc="the x, y gyros"),
    }
    limb_params: ClassVar[dict[str, str]] = {"legs": "leg_command", "arms": "arm_command"}

    def setup(self) -> None:
        """Once before t = 0: build the engine from the params, find the limbs' rows."""
        c, ramp = split_params(self.params, self.agent.runtime.composition)
        self.engine = GaitEngine(c, ramp)
        fp = self.params.feedback
        self.feedback = AttitudeFeedback(fp) if fp.enabled else None
        if self.feedback is not None:
            missing = [n for n in self.sensor_reads if n not in self.sensors]
            if missing:
                raise ValueError(f"feedback.enabled needs the trunk sensors {missing} (the "
                                 "imu's attitude, aggregated by the trunk)")
            self._att = self.sensors["attitude_rad"]
            self._rate = self.sensors["attitude_rate_rad_s"]
        self._leg_rows = side_rows(self, "legs")
        self._arm_rows = side_rows(self, "arms")
        # whole-actuator buffers: rows of children the params do not name stay at 0; None when
        # the rows are (left, right) = (0, 1) of two: then the engine's arrays are written as
        # they are, without the copy
        self._legs = _buffer(self.actuators["leg_command"], self._leg_rows)
        self._arms = _buffer(self.actuators["arm_command"], self._arm_rows)

    def activation(self) -> float:
        """Every trunk tick: 1 while the robot layer asks to step (``gait_enable``)."""
        return 1.0 if self.config["gait_enable"] else 0.0

    def on_activate(self) -> None:
        """The tick the gait takes over: restart with a = 0 from the current targets."""
        a = self.actuators
        self.engine.start(a["leg_command"][self._leg_rows], a["arm_command"][self._arm_rows],
                          a["trunk_pitch"])
        if self.feedback is not None:
            self.feedback.reset()
        self.log("info", "gait starts (fade-in from the current pose)")

    def execute(self) -> None:
        """Every trunk tick while active: clock, ramp, eqs (5)-(28) -> limb rows."""
        e, fb = self.engine, self.feedback
        if fb is not None:
            att, rate = self._att, self._rate
            # the phase of this tick's clock (the engine advances it in step)
            phi = e.phase_at(self.t)
            fb.update(float(att[0]), float(att[1]), float(rate[0]), float(rate[1]), phi,
                      self.dt)
        try:
            e.step(self.t, self.dt, self.config["walk"], fb)
        except ValueError as exc:  # a NaN command: keep stepping in place, say so
            self.log("error", f"{exc}; walking command ignored this tick")
            e.step(self.t, self.dt, _ZERO3, fb)
        legs, arms = self._legs, self._arms
        if legs is None:
            legs = e.legs
        else:
            legs[self._leg_rows] = e.legs
        if arms is None:
            arms = e.arms
        else:
            arms[self._arm_rows] = e.arms
        self.write("leg_command", legs)
        self.write("arm_command", arms)
        self.write("trunk_pitch", e.trunk_pitch)
        self.write("phi_trunk", e.phi_trunk)
        self.write("gait_velocity", e.velocity)

    def on_deactivate(self) -> None:
        """The tick the gait is released or inhibited (its clock keeps running)."""
        self.log("info", "gait stops")


_ZERO3 = np.zeros(3)
_ZERO3.flags.writeable = False


def _buffer(actuator: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """The buffer :meth:`Gait.execute` assembles the actuator in, or None if the engine's
    (left, right) arrays are the whole actuator in its row order."""
    if actuator.shape[0] == len(rows) == 2 and rows.tolist() == [0, 1]:
        return None
    return np.zeros_like(actuator)


class _FollowParams(BehaviorParams):
    fade_s: float = Field(default=0.5, ge=0.0, le=10.0,
                          description="s, blend from the limb's pose into the trunk's targets")


class _Follow(Behavior):
    """Copy this limb's row of the trunk's per-child ``command`` into the limb's ``command``."""

    Params = _FollowParams
    command: ClassVar[str] = ""
    fields: ClassVar[Fields]

    def setup(self) -> None:
        """Once before t = 0: buffers of the command's size, this limb's row of the trunk's
        actuator (a read-only view of the live row: the same object every tick) and the fade."""
        n = len(self.fields)
        self._start = np.zeros(n)
        self._out = np.zeros(n)
        self._t = 0.0
        self._target = self.config[self.command]
        self._fade_s = self.params.fade_s

    def on_activate(self) -> None:
        """The tick the limb follows the gait again: remember where it is."""
        self._start[:] = self.actuators[self.command]
        self._t = 0.0

    def execute(self) -> None:
        """Every limb tick while active: fade from the start pose into the trunk's row.

        The row and the fade looked up once in ``setup``: 1.28 us -> 1.17 us per limb tick with
        the write's resolve (CPU time, one process, before / after)."""
        target = self._target
        self._t += self.dt
        fade_s = self._fade_s
        if self._t >= fade_s:
            self.write(self.command, target)  # the write copies: no buffer needed
            return
        f = 0.5 - 0.5 * np.cos(np.pi * self._t / fade_s)
        np.multiply(target, f, out=self._out)
        self._out += (1.0 - f) * self._start
        self.write(self.command, self._out)


@register_behavior("leg_gait")
class LegGait(_Follow):
    """Leg layer: apply the trunk's ``leg_command`` row of this leg (inhibit it to kick)."""

    command = "leg_command"
    fields = LEG_COMMAND
    writes: ClassVar[tuple[str, ...]] = ("leg_command",)
    # this declared read is what gives the leg its row of the trunk's leg_command
    config_reads: ClassVar[dict] = {"leg_command": LEG_COMMAND.read(doc="this leg's row")}


@register_behavior("arm_gait")
class ArmGait(_Follow):
    """Arm layer: apply the trunk's ``arm_command`` row of this arm."""

    command = "arm_command"
    fields = ARM_COMMAND
    writes: ClassVar[tuple[str, ...]] = ("arm_command",)
    config_reads: ClassVar[dict] = {"arm_command": ARM_COMMAND.read(doc="this arm's row")}
