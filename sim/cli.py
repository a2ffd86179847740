"""``jupp sim ROBOT [--duration S] [--seed N] [--no-agents] [--viewer] [--json]``.

Steps a robot file (or any composition with a ``robot:``/``world:``) in MuJoCo and prints a
summary: simulated and wall time, real-time factor, and per robot the largest trunk tilt, the
lowest base height, whether and when it fell, where it ended up, the mean foot forces and the
number of warning events (servo saturation, tracking errors). By default every robot runs the
agent hierarchy of its file (:class:`sim.session.Session`); ``--no-agents`` holds the stand pose
with the servos alone. ``--viewer`` opens MuJoCo's interactive viewer and paces the run in real
time; without a display (no ``DISPLAY``/``WAYLAND_DISPLAY``, or one that no server answers:
GLFW is tried in a child process first) it says so and exits with status 2.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time

from framework import argtypes
from framework.errors import ConfigError


def _has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) or (
        sys.platform in ("darwin", "win32")
    )


# GLFW (MuJoCo's viewer) initialised in a child process: a display variable may name a display
# that no server answers (ssh without X forwarding, WSL, a stale DISPLAY), and in-process the
# viewer then ends the program with "ERROR: could not initialize GLFW" and nothing else.
_PROBE = ("import sys, warnings\nwarnings.simplefilter('ignore')\nimport glfw\n"
          "ok = glfw.init()\nerr = glfw.get_error()[1]\n"
          "sys.stderr.write(err.decode(errors='replace') if err else '')\n"
          "sys.exit(0 if ok else 1)\n")


def viewer_problem(timeout_s: float = 20.0) -> str | None:
    """Why MuJoCo's viewer cannot open here (None: it can): no display variable, or a display
    that does not answer (GLFW cannot initialise)."""
    import subprocess

    if not _has_display():
        return ("--viewer needs a display, and this machine has none (DISPLAY and "
                "WAYLAND_DISPLAY are unset)")
    shown = os.environ.get("WAYLAND_DISPLAY") or os.environ.get("DISPLAY") or "the desktop"
    try:
        res = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                             timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return f"--viewer: the display {shown!r} did not answer within {timeout_s:g} s"
    if res.returncode == 0:
        return None
    why = res.stderr.strip().splitlines()[-1:] or ["GLFW could not initialise"]
    return (f"--viewer: the display {shown!r} is set but cannot be opened ({why[0]}); is an "
            "X/Wayland server running and reachable (ssh -X, WSLg)?")


NO_VIEWER_HINT = ("Run without --viewer for a headless run, or record with `jupp run ... --rrd "
                  "FILE` and open it in Rerun elsewhere.")


def summary(session, wall_s: float, duration_s: float) -> dict:
    """The figures ``jupp sim`` prints, as a JSON-able dict."""
    world = session.world
    out = {
        "sim_s": round(world.time_s, 6),
        "wall_s": round(wall_s, 3),
        "realtime_factor": round(duration_s / wall_s, 2) if wall_s > 0 else None,
        "physics_steps": world.step,
        "physics_rate_hz": world.rate,
        "robots": [],
    }
    for st in session.stats:
        out["robots"].append({
            "name": st.name,
            "max_tilt_deg": round(st.max_tilt_deg, 3),
            "min_base_height_m": round(st.min_height_m, 4),
            "fallen_at_s": st.fallen_at_s,
            "upright_at_end": st.upright_at_end,
            "start_xy_m": [round(float(v), 4) for v in st.start_xy],
            "end_xy_m": [round(float(v), 4) for v in st.end_xy],
            "end_yaw_deg": round(math.degrees(st.end_yaw_rad), 2),
            "mean_foot_force_n": [round(float(v), 2) for v in st.mean_foot_force_n],
            "warnings": st.warnings,
        })
    b = session.sim.built
    if b.ball_body_id >= 0:
        pos = world.data.xpos[b.ball_body_id]
        out["ball_xy_m"] = [round(float(pos[0]), 4), round(float(pos[1]), 4)]
    return out


def fall_text(r: dict) -> str:
    """'upright', or when the robot first fell and whether it was up again at the end."""
    if r["fallen_at_s"] is None:
        return "upright"
    end = "upright again at the end" if r["upright_at_end"] else "lying at the end"
    return f"FELL at {r['fallen_at_s']:.2f} s, {end}"


def _print(s: dict) -> None:
    print(f"simulated {s['sim_s']:.3f} s in {s['wall_s']:.3f} s wall "
          f"({s['realtime_factor']}x real time, {s['physics_steps']} steps at "
          f"{s['physics_rate_hz']:g} Hz)")
    for r in s["robots"]:
        print(f"  {r['name']}: {fall_text(r)}; max trunk tilt {r['max_tilt_deg']:.2f} deg, "
              f"min base height {r['min_base_height_m']:.3f} m, "
              f"moved {r['start_xy_m']} -> {r['end_xy_m']} m, yaw {r['end_yaw_deg']:.1f} deg, "
              f"mean foot force L/R {r['mean_foot_force_n']} N, warnings {r['warnings']}")
    if "ball_xy_m" in s:
        print(f"  ball at {s['ball_xy_m']} m")


def _run_viewer(session, duration_s: float) -> None:
    import mujoco.viewer

    world = session.world
    with mujoco.viewer.launch_passive(world.model, world.data) as viewer:
        t0 = time.perf_counter()
        while viewer.is_running() and world.time_s < duration_s:
            session.run(min(1 / 60, duration_s - world.time_s))
            viewer.sync()
            lag = world.time_s - (time.perf_counter() - t0)
            if lag > 0:
                time.sleep(lag)


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp sim", __doc__)
    ap.add_argument("robot", help="robot file or composition (e.g. robots/jupp.yaml)")
    ap.add_argument("--duration", type=argtypes.seconds, default=None,
                    help="simulated seconds (default run.duration_s)")
    ap.add_argument("--seed", type=argtypes.seed, default=None,
                    help="random seed (default run.seed)")
    ap.add_argument("--no-agents", action="store_true",
                    help="servos hold the stand pose, no agents")
    ap.add_argument("--viewer", action="store_true", help="open MuJoCo's interactive viewer")
    ap.add_argument("--json", action="store_true", help="print the summary as JSON")
    args = ap.parse_args(argv)
    if args.viewer:
        problem = viewer_problem()
        if problem is not None:
            print(f"jupp sim: {problem}. {NO_VIEWER_HINT}", file=sys.stderr)
            return 2
    from sim.session import Session

    try:
        session = Session(args.robot, seed=args.seed, agents=not args.no_agents)
    except ConfigError as exc:
        print(f"jupp sim: {args.robot} is invalid:\n{exc}", file=sys.stderr)
        return 1
    except FileNotFoundError as exc:
        print(f"jupp sim: {exc}", file=sys.stderr)
        return 1
    duration = args.duration
    if duration is None:
        duration = session.sim.composition.run.duration_s
    t0 = time.perf_counter()
    if args.viewer:
        _run_viewer(session, duration)
    else:
        from jupp.progress import Progress

        # in 1 s pieces, so the bar moves also without agents (no runtime to observe); the
        # scheduler's exact time makes pieces and one run the same run
        with Progress(duration, "simulating", unit="sim s", step=1.0) as bar:
            end = session.world.time_s + duration
            while session.world.time_s < end - 1e-9:
                session.run(min(1.0, end - session.world.time_s))
                bar.to(duration - (end - session.world.time_s))
    s = summary(session, time.perf_counter() - t0, duration)
    if args.json:
        print(json.dumps(s, indent=2))
    else:
        _print(s)
    return 0
