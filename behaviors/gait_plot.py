"""``jupp plot gait``: figures corresponding to Fig. 3-5 of Behnke (ICRA 2006).

Each figure shows, over two gait cycles of the trunk clock, the leg extension gamma, the leg
angle (roll, pitch, yaw) and the foot angle (roll, pitch) of both legs, for the paper's three
cases: forward a = (0, 0.25, 0), sideways (0.0625, 0, 0) and turning (0, 0, 0.25). The curves
come straight from behaviors/gait_equations.py (the same functions the gait behavior calls), with
the departures from the print that module documents, so the figures show what the robot does.

The gait constants are read from a robot file (default robots/jupp.yaml, the gait behavior's
``params:``) when it exists and parses; otherwise the printed defaults are used, and the figure
title says which.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from behaviors.gait_equations import (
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


def constants_from_robot_file(path: Path) -> tuple[GaitConstants, str]:
    """The gait params of a robot file, or the printed defaults if it has none."""
    from behaviors.gait_config import gait_constants_from_file

    try:
        return gait_constants_from_file(path)[0], str(path)
    except FileNotFoundError:
        return GaitConstants(), "printed defaults"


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
    """``jupp plot gait [--robot FILE] [--out DIR]``; prints the paths it wrote."""
    parser = argparse.ArgumentParser(prog="jupp plot", description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["gait"], help="which figures to write")
    parser.add_argument("--robot", type=Path, default=Path("robots/jupp.yaml"),
                        help="robot file whose gait params to plot (default robots/jupp.yaml)")
    parser.add_argument("--out", type=Path, default=Path("figures"),
                        help="output directory (default ./figures)")
    args = parser.parse_args(argv)
    c, source = constants_from_robot_file(args.robot)
    for name, title, a in CASES:
        print(plot_case(name, title, a, c, source, args.out))
    return 0
