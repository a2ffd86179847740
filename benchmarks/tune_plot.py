"""``jupp plot tune STUDY``: a gait study's convergence and parameter trajectories as PNGs.

STUDY is the journal file ``jupp tune gait`` keeps (benchmarks/tune.py). Two figures:

- ``<study>_convergence.png``: every trial's objective by trial number, the best so far as a
  step line, the robot file's own values (trial 0) as a dashed line; lower is better.
- ``<study>_params.png``: one panel per free param, every trial's value (in the param's units,
  the panel spans its bounds), the best-so-far trial's value as a step line and the start value
  dashed, so one sees where the optimiser moved each constant and when.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


def load_study(path: Path):
    """The one study in the journal file ``path``."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    if not path.is_file():
        raise FileNotFoundError(f"no study file {path}")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(path)))
    names = [s.study_name for s in optuna.get_all_study_summaries(storage)]
    if len(names) != 1:
        raise ValueError(f"{path}: expected one study, found {len(names)}")
    return optuna.load_study(study_name=names[0], storage=storage)


def plot(study, out_dir: Path, stem: str) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    trials = [t for t in study.trials if t.value is not None]
    if not trials:
        raise ValueError(f"study {study.study_name}: no complete trials yet")
    n = np.array([t.number for t in trials])
    v = np.array([t.value for t in trials])
    best_idx = np.array([int(np.argmin(v[:k + 1])) for k in range(len(v))])
    out_dir.mkdir(parents=True, exist_ok=True)
    robot = study.user_attrs.get("robot", "?")

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(n, v, "o", ms=3, alpha=0.5, label="trial")
    ax.step(n, v[best_idx], where="post", lw=2, label="best so far")
    ax.axhline(v[0], ls="--", c="gray", label=f"robot file's own values ({v[0]:.3f})")
    ax.set(xlabel="trial", ylabel="objective (lower is better)",
           title=f"{study.study_name} ({robot}): best {v.min():.3f} at trial {n[v.argmin()]}")
    ax.legend()
    ax.grid(alpha=0.3)
    conv = out_dir / f"{stem}_convergence.png"
    fig.tight_layout()
    fig.savefig(conv, dpi=110)
    plt.close(fig)

    space = study.user_attrs.get("space") or {k: None for k in trials[0].params}
    start = study.user_attrs.get("start", {})
    cols = 4
    rows = math.ceil(len(space) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.4 * rows), squeeze=False)
    for ax, (name, bounds) in zip(axes.flat, space.items(), strict=False):
        p = np.array([t.params.get(name, np.nan) for t in trials])
        ax.plot(n, p, ".", ms=3, alpha=0.4)
        ax.step(n, p[best_idx], where="post", lw=1.8, c="C3")
        if name in start:
            ax.axhline(start[name], ls="--", c="gray", lw=1)
        if bounds:
            ax.set_ylim(*bounds)
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(space):]:
        ax.axis("off")
    fig.suptitle(f"{study.study_name}: parameter trajectories (dots: trials, red: best so far, "
                 "dashed: start)", fontsize=10)
    fig.tight_layout()
    traj = out_dir / f"{stem}_params.png"
    fig.savefig(traj, dpi=110)
    plt.close(fig)
    return [conv, traj]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="jupp plot tune", description=__doc__.splitlines()[0])
    ap.add_argument("study", type=Path, help="the study's journal file (jupp tune gait --study)")
    ap.add_argument("--out", type=Path, default=Path("figures"),
                    help="output directory (default ./figures)")
    args = ap.parse_args(argv)
    try:
        for p in plot(load_study(args.study), args.out, args.study.stem):
            print(p)
    except (OSError, ValueError) as exc:
        print(f"jupp plot tune: {exc}", file=sys.stderr)
        return 1
    return 0
