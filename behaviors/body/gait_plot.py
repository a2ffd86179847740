"""``jupp plot gait``: figures corresponding to Fig. 3-5 of Behnke (ICRA 2006).

Each figure shows, over two gait cycles of the trunk clock, the leg extension gamma, the leg
angle (roll, pitch, yaw) and the foot angle (roll, pitch) of both legs, for the paper's three
cases: forward a = (0, 0.25, 0), sideways (0.0625, 0, 0) and turning (0, 0, 0.25). The curves
come straight from behaviors/body/gait_equations.py (the same functions the gait behavior calls),
with the departures from the print that module documents, so the figures show what the robot does.

The gait constants are read from a robot file (the gait behavior's ``params:``); the default is
the package's robots/jupp.yaml, found next to this package, not in the current directory. A
missing or invalid robot file, or an output directory that cannot be written, is a one-line
error and exit status 1: silently plotting other constants than the robot's would mislead.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from behaviors.body.gait_equations import (
    LEFT,
    LEG_SIGN,
    RIGHT,
    GaitConstants,
    leg_phases,
    leg_trajectories,
)

CASES: tuple[tuple[str, str, tuple[float, float, float]], ...] = (
    ("fig3_forward", "Fig. 3: forward walking", (0.0, 0.25, 0.0)),
    ("fig4_sideways", "Fig. 4: walking to the side", (0.0625, 0.0, 0.0)),
    ("fig5_turning", "Fig. 5: turning on the spot", (0.0, 0.0, 0.25)),
)

ROWS = (
    ("leg extension γ", lambda leg, foot, g: g),
    ("leg roll θ_Leg^r [rad]", lambda leg, foot, g: leg[..., 0]),
    ("leg pitch θ_Leg^p [rad]", lambda leg, foot, g: leg[..., 1]),
    ("leg yaw θ_Leg^y [rad]", lambda leg, foot, g: leg[..., 2]),
    ("foot roll θ_Foot^r [rad]", lambda leg, foot, g: foot[..., 0]),
    ("foot pitch θ_Foot^p [rad]", lambda leg, foot, g: foot[..., 1]),
)


#: the robot file plotted by default: the repository's (or installed package's) robots/jupp.yaml
DEFAULT_ROBOT = Path(__file__).resolve().parents[2] / "robots" / "jupp.yaml"


class PlotError(Exception):
    """A problem with the command's inputs or output, reported without a traceback."""


def constants_from_robot_file(path: Path) -> tuple[GaitConstants, str]:
    """The gait params of a robot file; :class:`PlotError` if it is missing or invalid."""
    from behaviors.body.gait_config import gait_constants_from_file
    from framework.errors import ConfigError

    try:
        return gait_constants_from_file(path)[0], str(path)
    except FileNotFoundError:
        raise PlotError(f"robot file {path} does not exist") from None
    except ConfigError as exc:
        raise PlotError(f"{path} is invalid:\n{exc}") from None
    except ValueError as exc:  # no gait behavior in the file
        raise PlotError(str(exc)) from None


def plot_case(name: str, title: str, a: tuple[float, float, float], c: GaitConstants,
              source: str, out_dir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phi_trunk = np.linspace(-math.pi, 3 * math.pi, 1601)  # two cycles
    leg, foot, gamma = leg_trajectories(leg_phases(phi_trunk), np.array(a), c, LEG_SIGN)
    t = (phi_trunk + math.pi) / (math.pi * c.psi)  # seconds since phi_Trunk = -pi
    fig, axes = plt.subplots(len(ROWS), 1, figsize=(7, 11), sharex=True)
    for ax, (label, get) in zip(axes, ROWS, strict=True):
        y = get(leg, foot, gamma)
        ax.plot(t, y[:, LEFT], label="left leg", color="tab:blue")
        ax.plot(t, y[:, RIGHT], label="right leg", color="tab:red", linestyle="--")
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8)
    axes[-1].set_xlabel(f"time [s] (two gait cycles, ψ = {c.psi} steps/s)")
    fig.suptitle(f"{title}, a_Robot = {a}\n(constants: {source})", fontsize=10)
    fig.tight_layout()
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{name}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    """``jupp plot gait [--robot FILE] [--out DIR]``; prints the paths it wrote.
    ``jupp plot tune STUDY`` is a gait study's figures (benchmarks/tune_plot.py)."""
    if argv and argv[0] == "tune":
        from benchmarks.tune_plot import main as tune_main

        return tune_main(argv[1:])
    parser = argparse.ArgumentParser(prog="jupp plot", description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["gait", "tune"],
                        help="which figures to write (tune: see `jupp plot tune --help`)")
    parser.add_argument("--robot", type=Path, default=DEFAULT_ROBOT,
                        help="robot file whose gait params to plot (default: the package's "
                             "robots/jupp.yaml)")
    parser.add_argument("--out", type=Path, default=Path("figures"),
                        help="output directory (default ./figures)")
    args = parser.parse_args(argv)
    try:
        c, source = constants_from_robot_file(args.robot)
        root, robot = DEFAULT_ROBOT.parent.parent, args.robot.resolve()
        shown = str(robot.relative_to(root)) if robot.is_relative_to(root) else source
        for name, title, a in CASES:
            try:
                written = plot_case(name, title, a, c, shown, args.out)
            except OSError as exc:
                raise PlotError(f"cannot write the figures to {args.out}: "
                                f"{exc.strerror or exc}") from None
            print(written)
    except PlotError as exc:
        print(f"jupp plot gait: {exc}", file=sys.stderr)
        return 1
    return 0
