"""``jupp bench walk [--json] [--quick] [--evidence] [--seed N]``: the paper's walking results.

Everything runs through the framework (robot file -> Runtime -> MujocoBackend, see
benchmarks/walk_sim.py) with the gait constants of the robot file (the paper's, psi = 1.573
steps/s). Sections, in order:

1. **Rows**: one command a_Robot per row, 60 s each, measured over whole gait cycles after 4 s of
   start-up: forward and left speed in the robot frame, step length (speed / psi), ccw turning
   rate and turn per step, trunk roll and pitch RMS, falls. The paper's three commands and their
   opposites are checked against the paper's figures (+-20 %) by magnitude.
2. **Limits**: the robot file's own limits (a_p_max, a_p_min, a_r_max, a_y_max), each alone and
   both ways, as long as a row: what the gait sustains at the edge of its envelope.
3. **Envelope**: per direction alone and combined, the largest amplitude (bisection on a scale of
   the direction, 20 s runs, the robot file's envelope lifted for the search) that walks without
   a fall, and the speed measured there.
4. **Transitions**: a seeded random sequence of abrupt commands, changed every 0.3-3 s:
   inside the robot file's envelope, beyond it (up to 1.6 times: the gait must clamp them),
   reversals of the current command and stops, for 30 simulated minutes; falls are counted
   (after a fall the robot is set up anew and the sequence continues).
5. **Second robot**: robots/max.yaml walking forward at a_p = 0.25 for 60 s.
6. ``--evidence``: each departure from the printed equations undone alone, 20 s per command,
   falls and speeds beside ours (docs/paper-notes.md).

``--quick`` shortens every run (smoke test of the benchmark itself, not the figures).
``--only SECTION`` (repeatable) runs just those sections, e.g. ``--only transitions --seed 7``
for the 30 minutes of transitions on another seed.
``--feedback on|off`` switches the gait's attitude feedback (behaviors/body/attitude_feedback.py)
for every run; default: as the robot file says.

Signs: every measured speed is REP-103 like the rest of the robot (forward cm/s, left cm/s, ccw
deg/s). The commands are the paper's a_Robot = (a_r, a_p, a_y) with the paper's signs (a_r > 0
steps to the right, a_y > 0 turns clockwise), because the paper states its rows that way
(forward a_p = 0.25, sideways a_r = 0.0625 to the right, turning a_y = 0.25 clockwise); so the
paper's sideways and turning rows measure negative left and ccw speeds, and every comparison
with the paper is by magnitude. The report says so (``conventions`` in the JSON).
"""

from __future__ import annotations

import builtins
import json
import math
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np

from behaviors.body.gait_equations import PRINTED_VARIANTS
from benchmarks.walk_sim import Measured, WalkRig
from framework import argtypes
from jupp.progress import Progress

ROOT = Path(__file__).resolve().parent.parent
JUPP = ROOT / "robots" / "jupp.yaml"
MAX = ROOT / "robots" / "max.yaml"

# The paper's figures (section VI): speed, per step; the quantity each row is compared on.
PAPER = {
    "forward": {"speed": 0.144, "step": 0.0914, "unit": "m"},
    "sideways": {"speed": 0.038, "step": 0.0241, "unit": "m"},
    "turning": {"speed": math.radians(23.6), "step": math.radians(15.0), "unit": "rad"},
}
#: columns of the text report
WIDTH = 100
ROWS: tuple[tuple[str, tuple[float, float, float], str | None], ...] = (
    ("forward", (0.0, 0.25, 0.0), "forward"),
    ("backward", (0.0, -0.25, 0.0), "forward"),
    ("right", (0.0625, 0.0, 0.0), "sideways"),
    ("left", (-0.0625, 0.0, 0.0), "sideways"),
    ("turn cw", (0.0, 0.0, 0.25), "turning"),
    ("turn ccw", (0.0, 0.0, -0.25), "turning"),
    ("in place", (0.0, 0.0, 0.0), None),
    ("fwd+right", (0.04, 0.15, 0.0), None),
    ("fwd+left", (-0.04, 0.15, 0.0), None),
    ("fwd+turn", (0.0, 0.15, 0.15), None),
    ("back+right", (0.04, -0.12, 0.0), None),
    ("right+turn", (0.04, 0.0, 0.15), None),
    ("all three", (0.03, 0.12, 0.1), None),
)
CONVENTIONS = {
    "speeds": "REP-103: forward cm/s, left cm/s, ccw deg/s (robot frame)",
    "a": "the paper's a_Robot = (a_r, a_p, a_y), its signs: a_r > 0 steps right, "
         "a_y > 0 turns clockwise",
    "paper": "the paper's rows (forward a_p = 0.25, sideways a_r = 0.0625 to the right, turning "
             "a_y = 0.25 clockwise) are compared by magnitude: speed_ratio = |measured| / paper",
}
ENVELOPE_DIRS: tuple[tuple[str, tuple[float, float, float]], ...] = (
    ("forward", (0.0, 1.0, 0.0)),
    ("backward", (0.0, -1.0, 0.0)),
    ("right", (1.0, 0.0, 0.0)),
    ("turn cw", (0.0, 0.0, 1.0)),
    ("fwd+right", (0.5, 0.5, 0.0)),
    ("fwd+turn", (0.0, 0.5, 0.5)),
    ("right+turn", (0.5, 0.0, 0.5)),
    ("all three", (1 / 3, 1 / 3, 1 / 3)),
)
# Search caps per axis (rad of a_Robot) and the envelope lifted during the search.
CAPS = np.array([0.3, 0.6, 0.8])
LIFTED = {"a_r_max": 0.3, "a_p_max": 0.6, "a_p_min": -0.6, "a_y_max": 0.8}
EVIDENCE = tuple(PRINTED_VARIANTS)
EVIDENCE_CMDS = (("in place", (0.0, 0.0, 0.0)), ("forward", (0.0, 0.25, 0.0)),
                 ("backward", (0.0, -0.25, 0.0)), ("right", (0.0625, 0.0, 0.0)),
                 ("turn cw", (0.0, 0.0, 0.25)))


def _row(name: str, m: Measured, ref: str | None) -> dict[str, Any]:
    d: dict[str, Any] = {
        "row": name, "a": list(m.a), "fell": m.fell, "falls": int(m.fell), "t_fall_s": m.t_fall_s,
        "forward_cm_s": 100 * m.forward_mps, "left_cm_s": 100 * m.left_mps,
        "turn_ccw_deg_s": math.degrees(m.ccw_rps),
        "forward_cm_step": 100 * m.forward_step_m, "left_cm_step": 100 * m.left_step_m,
        "turn_ccw_deg_step": math.degrees(m.ccw_step_rad),
        "roll_rms_deg": math.degrees(m.roll_rms_rad),
        "pitch_rms_deg": math.degrees(m.pitch_rms_rad),
    }
    if ref is not None:
        measured = {"forward": (m.forward_mps, m.forward_step_m),
                    "sideways": (m.left_mps, m.left_step_m),
                    "turning": (m.ccw_rps, m.ccw_step_rad)}[ref]
        p = PAPER[ref]
        speed_ratio = abs(measured[0]) / p["speed"]
        step_ratio = abs(measured[1]) / p["step"]
        d["paper"] = ref
        d["speed_ratio"] = speed_ratio
        d["step_ratio"] = step_ratio
        d["within_20pct"] = bool(0.8 <= speed_ratio <= 1.2 and 0.8 <= step_ratio <= 1.2
                                 and not m.fell)
    return d


def _ticks(bar: Progress | None):
    """A WalkRig ``control`` that moves ``bar`` on by the simulated time of one run."""
    if bar is None:
        return None
    base = bar.position
    return lambda rt, t: bar.to(base + t)


def rows(rig: WalkRig, duration_s: float, seed: int, log,
         bar: Progress | None = None) -> list[dict[str, Any]]:
    out = []
    for name, a, ref in ROWS:
        m = rig.run(a, duration_s, seed=seed, control=_ticks(bar))
        out.append(_row(name, m, ref))
        log(f"  row {name:<11} done")
    return out


def limits(rig: WalkRig, duration_s: float, seed: int, log,
           bar: Progress | None = None) -> list[dict[str, Any]]:
    """The robot file's own limits (a_p_max, a_p_min, a_r_max, a_y_max), each alone and both
    ways, for ``duration_s``: the speeds the gait sustains at the edge of its envelope."""
    c = rig.constants
    out = []
    for name, a in (("forward", (0.0, c.a_p_max, 0.0)), ("backward", (0.0, c.a_p_min, 0.0)),
                    ("right", (c.a_r_max, 0.0, 0.0)), ("left", (-c.a_r_max, 0.0, 0.0)),
                    ("turn cw", (0.0, 0.0, c.a_y_max)), ("turn ccw", (0.0, 0.0, -c.a_y_max))):
        out.append(_row(name, rig.run(a, duration_s, seed=seed, control=_ticks(bar)), None))
        log(f"  limit {name:<9} done")
    return out


def envelope(robot: Path, duration_s: float, seed: int, iters: int, log,
             bar: Progress | None = None,
             overrides: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    rig = WalkRig(robot, gait_overrides={**LIFTED, **(overrides or {})})
    out = []
    for name, d in ENVELOPE_DIRS:
        direction = np.array(d, float)
        s_hi = float(np.min(CAPS[direction != 0] / np.abs(direction[direction != 0])))
        s_lo, best, s_fell = 0.0, None, None
        for _ in range(iters):
            s = 0.5 * (s_lo + s_hi)
            m = rig.run(tuple(s * direction), duration_s, seed=seed, control=_ticks(bar))
            if m.fell:
                s_hi = s_fell = s
            else:
                s_lo, best = s, m
        a = tuple(float(x) for x in s_lo * direction)
        # the bracket: a_max walks, a_fell (the smallest probe that fell, None if none did)
        # falls; with few bisection steps (--quick) the bracket is wide and a_max coarse
        row = {"direction": name, "a_max": list(a),
               "a_fell": None if s_fell is None else [float(x) for x in s_fell * direction]}
        if best is not None:
            row.update({"forward_cm_s": 100 * best.forward_mps, "left_cm_s": 100 * best.left_mps,
                        "turn_ccw_deg_s": math.degrees(best.ccw_rps)})
        out.append(row)
        log(f"  envelope {name:<11} a = {np.round(a, 3).tolist()}")
    return out


#: the bench's sections, in the order they run (``--only``)
SECTIONS = ("rows", "limits", "envelope", "transitions", "second_robot", "evidence")
#: what the transition test draws next, with its probability: a command inside the envelope,
#: one beyond it (the gait must clamp it), the reversal of the current one, a stop
TRANSITION_KINDS = (("inside", 0.55), ("beyond", 0.2), ("reverse", 0.15), ("stop", 0.1))
HOLD_S = (0.3, 3.0)   # s: how long a command is held, uniform
BEYOND = (1.0, 1.6)   # the envelope's diamond scaled by this much, uniform


def transition_schedule(seed: int, duration_s: float, rig: WalkRig) -> list[tuple[float, tuple]]:
    """Seeded abrupt commands (``TRANSITION_KINDS``), each held for ``HOLD_S``: what a skill
    may ask of the gait, including what it must refuse (the envelope) or ramp through (a
    reversal)."""
    rng = np.random.default_rng(seed)
    c = rig.constants
    kinds = [k for k, _ in TRANSITION_KINDS]
    probs = [w for _, w in TRANSITION_KINDS]
    out: list[tuple[float, tuple]] = []
    t, prev = 0.0, (0.0, 0.0, 0.0)
    while t < duration_s:
        kind = kinds[int(rng.choice(len(kinds), p=probs))]
        if kind == "reverse":
            a = (-prev[0], -prev[1], -prev[2])
        elif kind == "stop":
            a = (0.0, 0.0, 0.0)
        else:
            # a point of the diamond |a_r|/r + |a_p|/p + |a_y|/y <= 1 (p by sign of a_p); for
            # "beyond" on its surface, scaled past it
            w = rng.dirichlet(np.ones(4 if kind == "inside" else 3))[:3]
            w = w * (rng.uniform(0.0, 1.0) ** 0.5 if kind == "inside" else rng.uniform(*BEYOND))
            sign = rng.choice([-1.0, 1.0], 3)
            a_p = sign[1] * w[1] * (c.a_p_max if sign[1] > 0 else -c.a_p_min)
            a = (float(sign[0] * w[0] * c.a_r_max), float(a_p), float(sign[2] * w[2] * c.a_y_max))
        out.append((t, a))
        prev = a
        t += float(rng.uniform(*HOLD_S))
    return out


def transitions(rig: WalkRig, duration_s: float, seed: int, log,
                bar: Progress | None = None) -> dict[str, Any]:
    sched = transition_schedule(seed, duration_s, rig)
    times = np.array([t for t, _ in sched])

    def command_at(offset: float):
        def f(t: float):
            return sched[int(np.searchsorted(times, t + offset, side="right")) - 1][1]
        return f

    falls, fall_times, t0 = 0, [], 0.0
    rolls, pitches = [], []
    while t0 < duration_s - 1.0:
        m = rig.run(command_at(t0), duration_s - t0, seed=seed + falls, t_measure_s=2.0,
                    control=_ticks(bar))
        if not math.isnan(m.roll_rms_rad):
            rolls.append(m.roll_rms_rad)
            pitches.append(m.pitch_rms_rad)
        if not m.fell:
            break
        falls += 1
        fall_times.append(round(t0 + m.t_fall_s, 2))
        log(f"  transitions: fall at {fall_times[-1]} s")
        t0 += m.t_fall_s
    return {"duration_s": duration_s, "commands": len(sched), "seed": seed, "falls": falls,
            "fall_times_s": fall_times,
            "roll_rms_deg": math.degrees(max(rolls)) if rolls else math.nan,
            "pitch_rms_deg": math.degrees(max(pitches)) if pitches else math.nan}


def second_robot(duration_s: float, seed: int, bar: Progress | None = None) -> dict[str, Any]:
    rig = WalkRig(MAX)
    m = rig.run((0.0, 0.25, 0.0), duration_s, seed=seed, control=_ticks(bar))
    d = _row("max forward", m, None)
    d["robot"] = "robots/max.yaml"
    d["psi"] = rig.constants.psi
    d["leg_length_m"] = rig.constants.leg_length_m
    return d


def evidence(duration_s: float, seed: int, log,
             bar: Progress | None = None) -> list[dict[str, Any]]:
    out = []
    for variant in ("ours", *EVIDENCE):
        # the gait param ``printed`` undoes one departure (behaviors.body.gait_equations)
        rig = WalkRig(JUPP, None if variant == "ours" else {"printed": [variant]})
        for name, a in EVIDENCE_CMDS:
            m = rig.run(a, duration_s, seed=seed, control=_ticks(bar))
            out.append({"variant": variant, "command": name, "fell": m.fell,
                        "t_fall_s": m.t_fall_s, **{k: v for k, v in _row(name, m, None).items()
                                                  if k.endswith("_s") and k != "t_fall_s"}})
        log(f"  evidence {variant} done")
    return out


def _fmt(x: Any, nd: int = 1) -> str:
    if isinstance(x, float):
        return "nan" if math.isnan(x) else f"{x:.{nd}f}"
    return str(x)


def _fit(line: str, indent: str = "    ") -> list[str]:
    """``line`` in lines of at most WIDTH columns, broken after the rightmost ': ' that fits,
    else '; ', else ', ' (so a figure stays beside its unit), the rest indented."""
    if len(line) <= WIDTH:
        return [line]
    for sep in (": ", "; ", ", "):
        cut = line.rfind(sep, 0, WIDTH - len(sep) + 1)
        if cut > len(indent):
            head, tail = line[: cut + len(sep)].rstrip(), indent + line[cut + len(sep):]
            return [head, *_fit(tail, indent)]
    return textwrap.wrap(line, WIDTH, subsequent_indent=indent)


def print_report(r: dict[str, Any]) -> None:
    """The report as text of at most 100 columns (prose lines are wrapped)."""

    def print(line: str = "") -> None:  # every line of the report goes through it
        builtins.print("\n".join(_fit(line)))

    print(f"jupp bench walk: {r['robot']}, psi = {r['psi']:g} steps/s, leg length "
          f"{r['leg_length_m']:.4g} m, {r['row_duration_s']:.0f} s per row, seed {r['seed']}, "
          f"attitude feedback: {r.get('feedback', 'robot')}")
    print("speeds REP-103 (forward, left, ccw); commands a_Robot in the paper's signs "
          "(a_r > 0 right, a_y > 0 clockwise)")
    print()
    if r.get("rows"):
        # two header lines and the paper check on a line of its own: the table fits 100 columns
        print(f"{'paper rows: |measured| / paper, within +-20 %':<81}{'RMS deg':>11}")
        head = (f"{'row':<11} {'a_Robot (r, p, y)':<20} {'fwd cm/s':>8} {'/step':>5} "
                f"{'left cm/s':>9} {'/step':>5} {'ccw deg/s':>9} {'/step':>6} {'roll':>5} "
                f"{'pitch':>5} {'falls':>5}")
        print(head)
        print("-" * len(head))
        for d in r["rows"]:
            a = "(" + ", ".join(f"{x:g}" for x in d["a"]) + ")"
            print(f"{d['row']:<11} {a:<20} {_fmt(d['forward_cm_s']):>8} "
                  f"{_fmt(d['forward_cm_step']):>5} "
                  f"{_fmt(d['left_cm_s']):>9} {_fmt(d['left_cm_step']):>5} "
                  f"{_fmt(d['turn_ccw_deg_s']):>9} {_fmt(d['turn_ccw_deg_step']):>6} "
                  f"{_fmt(d['roll_rms_deg'], 2):>5} {_fmt(d['pitch_rms_deg'], 2):>5} "
                  f"{d['falls']:>5}")
            if "paper" in d:
                print(f"{'':<12}|measured| / paper ({d['paper']}): speed x{d['speed_ratio']:.2f}, "
                      f"step x{d['step_ratio']:.2f}, within 20 %: "
                      f"{'ok' if d['within_20pct'] else 'FAIL'}")
        print("paper (compared by magnitude): forward 14.4 cm/s, 9.14 cm/step; sideways (right) "
              "3.8 cm/s, 2.41 cm/step; turning (clockwise) 23.6 deg/s, 15 deg/step")
    if r.get("limits"):
        print()
        print(f"at the robot file's own limits, each alone for {r['row_duration_s']:.0f} s:")
        for d in r["limits"]:
            a = "(" + ", ".join(f"{x:.3f}" for x in d["a"]) + ")"
            print(f"  {d['row']:<9} a = {a:<24} fwd {_fmt(d['forward_cm_s']):>6} cm/s, left "
                  f"{_fmt(d['left_cm_s']):>6} cm/s, ccw {_fmt(d['turn_ccw_deg_s']):>6} deg/s, "
                  f"falls {d['falls']}")
    if r.get("envelope"):
        print()
        print("sustained envelope (largest amplitude without a fall in "
              f"{r['envelope_duration_s']:.0f} s, {r['envelope_steps']} bisection steps per "
              "direction, the smallest probe that fell, and the speed there):")
        for e in r["envelope"]:
            a = ", ".join(f"{x:.3f}" for x in e["a_max"])
            fell = ("none up to the search cap" if e["a_fell"] is None else
                    "(" + ", ".join(f"{x:.3f}" for x in e["a_fell"]) + ")")
            print(f"  {e['direction']:<11} a = ({a}), fell at {fell}; "
                  f"fwd {_fmt(e.get('forward_cm_s', math.nan))} "
                  f"cm/s, left {_fmt(e.get('left_cm_s', math.nan))} cm/s, "
                  f"ccw {_fmt(e.get('turn_ccw_deg_s', math.nan))} deg/s")
    if r.get("transitions"):
        tr = r["transitions"]
        print()
        at = (" at " + ", ".join(f"{t:g} s" for t in tr["fall_times_s"])
              if tr["fall_times_s"] else "")
        print(f"transitions: {tr['commands']} abrupt random commands (inside and beyond the "
              "envelope, reversals, stops) over "
              f"{tr['duration_s']:.0f} s (seed {tr['seed']}): {tr['falls']} falls{at}; "
              f"roll RMS {_fmt(tr['roll_rms_deg'], 2)} deg, "
              f"pitch RMS {_fmt(tr['pitch_rms_deg'], 2)} deg")
    if r.get("second_robot"):
        m = r["second_robot"]
        print()
        print(f"second robot {m['robot']} (psi {m['psi']:g}, l {m['leg_length_m']:.4g} m), forward "
              f"a_p = 0.25: {_fmt(m['forward_cm_s'])} cm/s, {_fmt(m['forward_cm_step'])} cm/step, "
              f"roll RMS {_fmt(m['roll_rms_deg'], 2)} deg, pitch RMS "
              f"{_fmt(m['pitch_rms_deg'], 2)} deg, falls {m['falls']}")
    if r.get("evidence"):
        print()
        print("evidence: each departure from the print undone alone "
              f"({r['evidence_duration_s']:.0f} s per command; falls at t s)")
        by: dict[str, list[str]] = {}
        for e in r["evidence"]:
            cell = (f"{e['command']}: FELL {e['t_fall_s']:.1f}s" if e["fell"] else
                    f"{e['command']}: ok")
            by.setdefault(e["variant"], []).append(cell)
        for v, cells in by.items():
            print(f"  {v:<11} " + "; ".join(cells))
    print()
    print(f"wall time {r['wall_s']:.0f} s")


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench walk", __doc__)
    ap.add_argument("--json", action="store_true", help="print the same figures as JSON")
    ap.add_argument("--quick", action="store_true", help="short runs (smoke test)")
    ap.add_argument("--evidence", action="store_true", help="also run the printed variants")
    ap.add_argument("--seed", type=int, default=0,
                    help="seed of every run (transitions: the schedule)")
    ap.add_argument("--robot", type=Path, default=JUPP, help="robot file to walk")
    ap.add_argument("--only", action="append", choices=SECTIONS, default=None,
                    help="run only this section (repeatable; default: every section, evidence "
                         "with --evidence)")
    ap.add_argument("--feedback", choices=("robot", "on", "off"), default="robot",
                    help="the gait's attitude feedback in every run (default: as the robot "
                    "file says)")
    args = ap.parse_args(argv)
    over = None if args.feedback == "robot" else {
        "feedback": {"enabled": args.feedback == "on"}}
    quick = args.quick
    only = set(args.only or SECTIONS)
    if args.only is None and not args.evidence:
        only.discard("evidence")
    second = "second_robot" in only and MAX.exists()
    row_s = 12.0 if quick else 60.0
    env_s, env_iters = (8.0, 2) if quick else (20.0, 5)
    trans_s = 30.0 if quick else 1800.0
    ev_s = 8.0 if quick else 20.0

    # one bar over the simulated seconds of every phase (a run that falls ends early, so the
    # ETA errs long); the phase lines are its notes; the rows and the 6 limits are row_s each
    sim_s = (len(ROWS) * row_s * ("rows" in only) + 6 * row_s * ("limits" in only)
             + len(ENVELOPE_DIRS) * env_iters * env_s * ("envelope" in only)
             + trans_s * ("transitions" in only) + row_s * second
             + len(EVIDENCE_CMDS) * (1 + len(EVIDENCE)) * ev_s * ("evidence" in only))
    bar = Progress(sim_s, "jupp bench walk", unit="sim s", step=1.0)

    def log(msg: str) -> None:
        bar.message(msg.strip())

    t0 = time.perf_counter()
    rig = WalkRig(args.robot, gait_overrides=over)
    report: dict[str, Any] = {
        "robot": str(args.robot.relative_to(ROOT) if args.robot.is_relative_to(ROOT)
                     else args.robot),
        "psi": rig.constants.psi, "leg_length_m": rig.constants.leg_length_m,
        "row_duration_s": row_s, "seed": args.seed, "quick": quick,
        "feedback": args.feedback,
        "conventions": CONVENTIONS,
    }
    report["sections"] = [k for k in SECTIONS if k in only]
    if "rows" in only:
        log("walk bench: rows")
        report["rows"] = rows(rig, row_s, args.seed, log, bar)
    if "limits" in only:
        log("walk bench: limits")
        report["limits"] = limits(rig, row_s, args.seed, log, bar)
    if "envelope" in only:
        log("walk bench: envelope")
        report["envelope_duration_s"] = env_s
        report["envelope_steps"] = env_iters
        report["envelope"] = envelope(args.robot, env_s, args.seed, env_iters, log, bar, over)
    if "transitions" in only:
        log("walk bench: transitions")
        report["transitions"] = transitions(rig, trans_s, args.seed, log, bar)
    if second:
        log("walk bench: second robot")
        report["second_robot"] = second_robot(row_s, args.seed, bar)
    if "evidence" in only:
        log("walk bench: evidence")
        report["evidence_duration_s"] = ev_s
        report["evidence"] = evidence(ev_s, args.seed, log, bar)
    bar.finish()  # runs that fell ended early: the bench is done all the same
    bar.close()
    report["wall_s"] = time.perf_counter() - t0
    paper_rows = [d for d in report.get("rows", []) if "paper" in d]
    report["summary"] = {
        "paper_rows_within_20pct": sum(d["within_20pct"] for d in paper_rows),
        "paper_rows": len(paper_rows),
        "row_falls": sum(d["falls"] for d in report.get("rows", [])),
        "limit_falls": sum(d["falls"] for d in report.get("limits", [])),
        "transition_falls": report["transitions"]["falls"] if "transitions" in report else None,
    }
    if args.json:
        print(json.dumps(report, indent=2, default=float))
    else:
        print_report(report)
    return 0
