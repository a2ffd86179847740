"""``jupp tune gait ROBOT``: tune a robot file's gait constants with CMA-ES in simulation.

The paper: "it should be possible to devise an automatic framework for parameter adjustment, e.g.
by using evolutionary ... techniques". This is that framework, kept small:

- **Optimiser**: CMA-ES (pycma, ``cma``) in the unit cube of the bounds, started at the robot
  file's own values (for Jupp the paper's) with a step of ``SIGMA0`` of each bound's width, a
  whole generation asked at once so that it runs as one batch. (Optuna's own CMA-ES sampler
  would need the ``cmaes`` package as well; pycma is already there.)
- **Free parameters**: ``SPACE``: the step frequency and the constants that shape the lateral
  sway, the leg shortening, the loading, the swing timing and the balance terms, i.e. those
  eqs (5)-(22) scale with speed; their bounds bracket the paper's values. The envelope is not free:
  each candidate walks at the envelope that aims at the target speeds at its own psi
  (benchmarks/tune_objective.py, which also documents the objective).
- **Evaluations**: every candidate on ``--seeds`` seeds (the objective is their mean), a
  generation's candidates x seeds as one batch through the rollout runner (framework/rollouts.py:
  local worker processes, or ``--ray ADDRESS``).
- **Storage**: every evaluated candidate is a complete trial of an Optuna study in a journal
  file (``--study``), with its generation, its point in the unit cube and its per-seed results.
  Running the same command again resumes: pycma is deterministic for its seed, so replaying the
  stored generations (ask, then tell the stored points and values) rebuilds the optimiser's state
  exactly, and the run continues with the generation an interruption cut short (bit for bit the
  same study as an uninterrupted one). The first trial is the robot file's own values (or
  ``--start FILE``'s, to refine an earlier result under a changed objective), the baseline every
  result is compared with. What the replay depends on is stored with the study when it is
  created (start, ``--sigma``, the objective's options), so a resumed run cannot drift from it.
- ``--write OUT.yaml`` writes the best trial as an overlay robot file (benchmarks/tune_write.py).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from framework import argtypes
from framework.rollouts import Job, run_jobs

ROOT = Path(__file__).resolve().parent.parent
# name -> (low, high): bounds of the free gait params (behaviors/body/gait_equations.py)
SPACE: dict[str, tuple[float, float]] = {
    "psi": (1.2, 2.0),             # steps/s; the paper's 1.573, Max's 1.4
    "a_shift_0": (0.06, 0.2),      # eq (5), rad
    "a_shift_speed": (0.0, 0.3),
    "a_shift_lateral": (0.3, 1.2),
    "foot_shift": (-1.0, 0.0),     # eq (7)
    "a_short_0": (0.1, 0.4),       # leg shortening, eq (8)
    "a_short_speed": (1.0, 3.0),
    "a_load_speed": (0.0, 1.0),    # eq (10)
    "o_swing": (-0.4, 0.1),        # eq (12), rad of phase
    "foot_bal_p_speed": (0.0, 0.3),  # eq (20)
    "leg_bal_r_lateral": (0.5, 1.5),  # eq (22)
    "trunk_pitch_0": (-0.1, 0.2),  # rad, trunk joint while walking (lean forward > 0)
}
SIGMA0 = 0.12           # initial CMA step, fraction of each bound's width
TUNING_SEEDS = 1000     # seeds 1000, 1001, ...: verification runs use others (bench walk: 0)
OBJECTIVE = "benchmarks.tune_objective:evaluate"


def start_values(robot: Path) -> dict[str, float]:
    """The robot file's own values of the free params (its merged gait params, else the paper's
    defaults), clipped into ``SPACE``."""
    from benchmarks.walk_sim import WalkRig

    c = WalkRig(robot).constants
    return {k: min(max(float(getattr(c, k)), lo), hi) for k, (lo, hi) in SPACE.items()}


def open_study(path: Path, robot: Path, target_scale: float = 1.0, start: Path | None = None,
               sigma: float = SIGMA0, objective: dict[str, float] | None = None):
    """The study in the journal file ``path`` (created, or loaded to resume: then its own
    ``target_scale``, start values, ``sigma`` and ``objective`` options hold). ``start``: a
    robot file whose values of the free params the study starts from (default ``robot``'s);
    ``objective``: keyword options of benchmarks/tune_objective.py ``evaluate``."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    path.parent.mkdir(parents=True, exist_ok=True)
    storage = JournalStorage(JournalFileBackend(str(path)))
    study = optuna.create_study(study_name=f"gait-{robot.stem}", storage=storage,
                                direction="minimize", load_if_exists=True)
    if "robot" not in study.user_attrs:
        study.set_user_attr("robot", _shown(robot))
        study.set_user_attr("space", {k: list(v) for k, v in SPACE.items()})
        study.set_user_attr("start", start_values(start or robot))
        study.set_user_attr("start_file", _shown(start or robot))
        study.set_user_attr("target_scale", target_scale)
        study.set_user_attr("sigma0", sigma)
        study.set_user_attr("objective", dict(objective or {}))
    return study


def _params(u: Sequence[float]) -> dict[str, float]:
    """A point of the unit cube -> gait params inside ``SPACE``."""
    return {k: lo + min(max(float(x), 0.0), 1.0) * (hi - lo)
            for x, (k, (lo, hi)) in zip(u, SPACE.items(), strict=True)}


def _unit(params: dict[str, float]) -> list[float]:
    return [(params[k] - lo) / (hi - lo) for k, (lo, hi) in SPACE.items()]


def run_study(study, robot: Path, evaluations: int, seeds: int, *, popsize: int = 8,
              seed: int = 0, workers: int | None = None, ray_address: str | None = None,
              run_s: float | None = None, transition_s: float | None = None,
              log: Callable[[str], None] | None = None) -> None:
    """Evaluate until the study holds ``evaluations`` trials (the baseline and whole
    generations), replaying the stored ones first (see the module docstring)."""
    import cma
    import optuna
    from optuna.distributions import FloatDistribution

    extra = {k: v for k, v in (("run_s", run_s), ("transition_s", transition_s)) if v is not None}
    extra.update(study.user_attrs.get("objective", {}))  # the study's own options win
    extra["target_scale"] = study.user_attrs.get("target_scale", 1.0)
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    dists = {k: FloatDistribution(lo, hi) for k, (lo, hi) in SPACE.items()}
    x0 = [float(x) for x in study.user_attrs["start"].values()]
    sigma0 = study.user_attrs.get("sigma0", SIGMA0)
    es = cma.CMAEvolutionStrategy(_unit(dict(zip(SPACE, x0, strict=True))), sigma0, {
        "bounds": [0.0, 1.0], "popsize": popsize, "seed": seed + 1,  # cma: seed 0 = random
        "verbose": -9})
    stored: dict[int, dict[int, Any]] = {}
    for t in study.get_trials(deepcopy=False):
        stored.setdefault(t.user_attrs["generation"], {})[t.user_attrs["index"]] = t

    def evaluate(gen: int, points: list[list[float]]) -> list[float]:
        """Run the missing candidates of a generation; every candidate's value, in order."""
        have = stored.get(gen, {})
        todo = [i for i in range(len(points)) if i not in have]
        jobs = [Job(f"generation {gen} candidate {i} seed {s}", OBJECTIVE,
                    {"robot": str(robot), "params": _params(points[i]), "seed": s, **extra})
                for i in todo for s in range(TUNING_SEEDS, TUNING_SEEDS + seeds)]
        results = run_jobs(jobs, workers=workers, ray_address=ray_address,
                           progress=f"tune: generation {gen}")
        for k, i in enumerate(todo):
            rows = results[k * seeds:(k + 1) * seeds]
            value = sum(r["cost"] for r in rows) / seeds
            study.add_trial(optuna.trial.create_trial(
                params=_params(points[i]), distributions=dists, value=value,
                user_attrs={"generation": gen, "index": i, "x": [float(x) for x in points[i]],
                            "seeds": rows}))
            have[i] = study.trials[-1]
        stored[gen] = have
        return [have[i].value for i in range(len(points))]

    evaluate(-1, [_unit(dict(zip(SPACE, x0, strict=True)))])  # the baseline
    gen = 0
    while len(study.trials) < evaluations:
        points = [list(map(float, x)) for x in es.ask()]
        replayed = gen in stored and len(stored[gen]) == popsize
        if gen in stored:
            for i, t in stored[gen].items():
                if t.user_attrs["x"] != points[i]:
                    raise RuntimeError(f"study {study.study_name}: generation {gen} does not "
                                       "replay (other --popsize or --seed than it was run with?)")
        es.tell(points, evaluate(gen, points))
        if not replayed:
            best = study.best_trial
            log(f"tune: generation {gen}, {len(study.trials)}/{evaluations} trials, best "
                f"objective {best.value:.4f} (trial {best.number}; baseline "
                f"{study.trials[0].value:.4f})")
        gen += 1


def _shown(p: Path) -> str:
    p = p.resolve()
    return str(p.relative_to(ROOT)) if p.is_relative_to(ROOT) else str(p)


def main(argv: list[str] | None = None) -> int:
    if argv and argv[0] == "check":  # `jupp tune check ROBOT`: benchmarks/tune_check.py
        from benchmarks.tune_check import main as check_main

        return check_main(argv[1:])
    ap = argtypes.command_parser("jupp tune", __doc__)
    ap.add_argument("what", choices=["gait", "check"],
                    help="gait: tune ROBOT's gait; check: what ROBOT sustains "
                         "(`jupp tune check --help`)")
    ap.add_argument("robot", type=Path, help="robot file whose gait to tune")
    ap.add_argument("--study", type=Path, default=None,
                    help="the study's journal file (default out/tune/ROBOT.journal); "
                         "an existing one is resumed")
    ap.add_argument("--evaluations", type=int, default=120,
                    help="complete trials to reach (default 120)")
    ap.add_argument("--seeds", type=int, default=3, help="seeds per candidate (default 3)")
    ap.add_argument("--popsize", type=int, default=8, help="CMA-ES population (default 8)")
    ap.add_argument("--seed", type=int, default=0, help="the sampler's seed (default 0)")
    ap.add_argument("--workers", type=int, default=None,
                    help="local worker processes (default one per core)")
    ap.add_argument("--ray", default=None, metavar="ADDRESS",
                    help="evaluate on a Ray cluster ('local': a local Ray runtime; default: "
                    "local worker processes)")
    ap.add_argument("--run-s", type=float, default=None,
                    help="seconds per direction run (default the objective's 15)")
    ap.add_argument("--transition-s", type=float, default=None,
                    help="seconds of random commands (default the objective's 30)")
    ap.add_argument("--combined-s", type=float, default=0.0,
                    help="seconds of each combined run on the envelope's surface, for a new "
                         "study (default 0: none)")
    ap.add_argument("--start", type=Path, default=None, metavar="FILE",
                    help="robot file whose gait values a new study starts from (default ROBOT)")
    ap.add_argument("--sigma", type=float, default=SIGMA0,
                    help=f"initial CMA-ES step of a new study, fraction of each bound's width "
                         f"(default {SIGMA0})")
    ap.add_argument("--target-scale", type=float, default=1.0,
                    help="scale of the objective's target speeds, for a new study (default 1: "
                         "Jupp's targets)")
    ap.add_argument("--write", type=Path, default=None, metavar="OUT.yaml",
                    help="write the best trial as an overlay robot file (default: nothing written)")
    ap.add_argument("--verify-s", type=float, default=60.0,
                    help="with --write: seconds each raised limit must walk (default 60)")
    args = ap.parse_args(argv)
    robot = args.robot.resolve()
    if not robot.is_file():
        print(f"jupp tune: no robot file {args.robot}", file=sys.stderr)
        return 2
    study_path = args.study or ROOT / "out" / "tune" / f"{robot.stem}.journal"
    objective = {k: v for k, v in (("run_s", args.run_s), ("transition_s", args.transition_s),
                                   ("combined_s", args.combined_s)) if v}
    study = open_study(study_path, robot, args.target_scale,
                       start=args.start.resolve() if args.start else None, sigma=args.sigma,
                       objective=objective)
    run_study(study, robot, args.evaluations, args.seeds, popsize=args.popsize, seed=args.seed,
              workers=args.workers, ray_address=args.ray, run_s=args.run_s,
              transition_s=args.transition_s)
    print(f"study {study_path}: best objective {study.best_value:.4f} "
          f"(trial {study.best_trial.number}), baseline {study.trials[0].value:.4f}")
    if args.write is not None:
        from benchmarks.tune_write import write_overlay

        written = write_overlay(study, study_path, robot, args.write, verify_s=args.verify_s,
                                workers=args.workers, ray_address=args.ray)
        print(f"wrote {written}")
    return 0
