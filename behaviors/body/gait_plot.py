"""``jupp plot gait|walk|all``: figures corresponding to Fig. 3-8 of Behnke (ICRA 2006).

Each figure shows, over one cycle of the trunk phase phi_Trunk (two steps), the leg-interface
channels of the left leg (leg angle roll, pitch, yaw, foot angle roll, pitch, leg extension
gamma) split into the gait's components, shifting, shortening, loading, swinging and balance,
with their sum and the right leg's sum; channels that stay constant in a case get a line of text
instead of a panel. Beside them, the ankle's path relative to the hip (side and front view), from
the leg interface's forward kinematics. The paper's three cases: forward a = (0, 0.25, 0),
sideways (0.0625, 0, 0) and turning (0, 0, 0.25). The curves come straight from
behaviors/body/gait_equations.py (the functions the gait behavior calls, with the departures from
the print that module documents) through behaviors/body/gait_components.py, so the figures show
what the robot does. ``jupp plot walk`` renders the Fig. 6-8 equivalents
(behaviors/body/gait_frames.py).

The gait constants are read from a robot file (the gait behavior's ``params:``); the default is
the package's robots/jupp.yaml, found next to this package, not in the current directory. A
missing or invalid robot file, or an output directory that cannot be written, is a one-line
error and exit status 1: silently plotting other constants than the robot's would mislead.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from behaviors.body.gait_components import (
    CHANNELS,
    COMPONENTS,
    components,
    foot_paths,
    one_cycle,
)
from behaviors.body.gait_equations import LEFT, RIGHT, GaitConstants
from framework import argtypes

CASES: tuple[tuple[str, str, tuple[float, float, float]], ...] = (
    ("fig3_forward", "Fig. 3: forward walking", (0.0, 0.25, 0.0)),
    ("fig4_sideways", "Fig. 4: walking to the side", (0.0625, 0.0, 0.0)),
    ("fig5_turning", "Fig. 5: turning on the spot", (0.0, 0.0, 0.25)),
)

# component colours (matplotlib's tab palette; black is the sum)
COLOURS = {"shifting": "tab:blue", "shortening": "tab:orange", "loading": "tab:green",
           "swinging": "tab:red", "balance": "tab:purple"}
# a channel or component whose range over the cycle is below this is flat (rad, or 1 for gamma)
FLAT_TOL = 1e-4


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
    """One figure: the left leg's channels over one cycle of phi_Trunk, split into components
    (the right leg's sum dashed), flat channels as a note; the feet's paths beside."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phi = one_cycle()
    comps = components(phi, a, c)
    total = comps["total"]
    shown = [(i, label) for i, (_, label) in enumerate(CHANNELS)
             if np.ptp(total[:, LEFT, i]) >= FLAT_TOL]
    flats = [(label, float(total[0, LEFT, i])) for i, (_, label) in enumerate(CHANNELS)
             if np.ptp(total[:, LEFT, i]) < FLAT_TOL]
    n = max(len(shown), 2)
    fig = plt.figure(figsize=(11, 1.9 * n + 1.6))
    grid = fig.add_gridspec(n, 2, width_ratios=[2.2, 1], hspace=0.25, wspace=0.25)
    ticks = [-math.pi, -math.pi / 2, 0.0, math.pi / 2, math.pi]
    tick_labels = [r"$-\pi$", r"$-\pi/2$", "0", r"$\pi/2$", r"$\pi$"]
    axes = []
    for row, (i, label) in enumerate(shown):
        ax = fig.add_subplot(grid[row, 0], sharex=axes[0] if axes else None)
        axes.append(ax)
        for comp in COMPONENTS:
            y = comps[comp][:, LEFT, i]
            if np.ptp(y) >= FLAT_TOL or abs(float(y[0])) >= FLAT_TOL:
                ax.plot(phi, y, color=COLOURS[comp], lw=2.4, alpha=0.85)
        # the sum on top, thinner, so a component equal to it stays visible beneath
        ax.plot(phi, total[:, LEFT, i], color="black", lw=1.1)
        ax.plot(phi, total[:, RIGHT, i], color="grey", lw=1.0, ls="--")
        ax.axhline(0.0, color="0.8", lw=0.6, zorder=0)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.3)
        ax.tick_params(labelbottom=row == len(shown) - 1)
    axes[-1].set_xticks(ticks, tick_labels)
    axes[-1].set_xlabel(r"trunk phase $\phi_{Trunk}$ (one cycle: two steps; left leg "
                        r"$\phi_{Leg} = \phi_{Trunk} + \pi/2$)")
    if flats:
        note = "flat over the cycle (left leg): " + ", ".join(
            f"{label.split(' [')[0].split(' (')[0]} = {v + 0.0:+.3g}" for label, v in flats)
        fig.text(0.02, 0.012, note, fontsize=8.5)
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=COLOURS[k], lw=2.4, alpha=0.85, label=k) for k in COMPONENTS]
    handles += [Line2D([], [], color="black", lw=1.1, label="sum, left leg"),
                Line2D([], [], color="grey", lw=1.0, ls="--", label="sum, right leg")]
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.36, 0.925), ncol=7,
               fontsize=8, frameon=False)
    feet = foot_paths(phi, a, c)
    right = grid[:, 1].subgridspec(2, 1, hspace=0.45)
    views = ((right[0], 0, r"forward $x$ [m]", "side view"),
             (right[1], 1, r"left $y$ [m]", "front view"))
    for cell, k, xlabel, view in views:
        ax = fig.add_subplot(cell)
        for leg, style, colour in ((LEFT, "-", "tab:blue"), (RIGHT, "--", "tab:red")):
            xy = feet[:, leg]
            ax.plot(xy[:, k], xy[:, 2], ls=style, color=colour,
                    label="left ankle" if leg == LEFT else "right ankle")
            j = len(phi) // 8  # an arrow: the direction of motion along the path
            ax.annotate("", xy=(xy[j + 4, k], xy[j + 4, 2]), xytext=(xy[j, k], xy[j, 2]),
                        arrowprops={"arrowstyle": "->", "color": colour})
        ax.set_xlabel(xlabel, fontsize=9)
        ax.set_ylabel(r"height $z$ [m]", fontsize=9)
        ax.set_title(f"ankle relative to the hip, {view}", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best", frameon=False)
    ar, ap, ay = a
    fig.suptitle(f"{title}: $a_{{Robot}} = (a_r, a_p, a_y) = ({ar:g}, {ap:g}, {ay:g})$, "
                 rf"$\psi$ = {c.psi:g} steps/s" f"\n(constants: {source})", fontsize=10,
                 y=0.995)
    fig.subplots_adjust(left=0.08, right=0.98, top=0.88, bottom=0.09 if flats else 0.07)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{name}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    """``jupp plot {gait,walk,all} [--robot FILE] [--out DIR]``; prints the paths it wrote.
    ``jupp plot tune STUDY`` is a gait study's figures (benchmarks/tune_plot.py)."""
    if argv and argv[0] == "tune":
        from benchmarks.tune_plot import main as tune_main

        return tune_main(argv[1:])
    from behaviors.body.gait_frames import choose_gl

    choose_gl()  # before anything imports mujoco: offscreen rendering for `walk`
    parser = argtypes.command_parser("jupp plot", __doc__)
    parser.add_argument("what", choices=["gait", "walk", "all", "tune"],
                        help="gait: the Fig. 3-5 equivalents (components over the gait phase, "
                             "foot paths); walk: the Fig. 6-8 equivalents (rendered image "
                             "sequences and GIFs of the simulated robot); all: both; tune: a "
                             "gait study's figures (see `jupp plot tune --help`)")
    parser.add_argument("--robot", type=Path, default=DEFAULT_ROBOT,
                        help="robot file whose gait params to plot (default: the package's "
                             "robots/jupp.yaml)")
    parser.add_argument("--out", type=Path, default=Path("figures"),
                        help="output directory (default ./figures)")
    parser.add_argument("--seed", type=int, default=0,
                        help="random seed of the simulated walks (default: 0)")
    args = parser.parse_args(argv)
    try:
        c, source = constants_from_robot_file(args.robot)
        root, robot = DEFAULT_ROBOT.parent.parent, args.robot.resolve()
        shown = str(robot.relative_to(root)) if robot.is_relative_to(root) else source
        from behaviors.body.gait_frames import WALKS
        from jupp.progress import Progress

        todo = ((len(CASES) if args.what in ("gait", "all") else 0)
                + (len(WALKS) if args.what in ("walk", "all") else 0))
        try:
            # the paths on stdout, the bar (one step per figure or walk) on stderr
            with Progress(todo, f"jupp plot {args.what}", unit="figures") as bar:
                if args.what in ("gait", "all"):
                    for name, title, a in CASES:
                        print(plot_case(name, title, a, c, shown, args.out), flush=True)
                        bar.update(1, name)
                if args.what in ("walk", "all"):
                    from behaviors.body.gait_frames import render_walk

                    for stem, title, a, az, el in WALKS:
                        for p in render_walk(stem, title, a, az, el, args.robot, args.out,
                                             seed=args.seed):
                            print(p, flush=True)
                        bar.update(1, stem)
        except OSError as exc:
            raise PlotError(f"cannot write the figures to {args.out}: "
                            f"{exc.strerror or exc}") from None
    except PlotError as exc:
        print(f"jupp plot {args.what}: {exc}", file=sys.stderr)
        return 1
    return 0
