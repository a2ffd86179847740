"""``jupp bench match [--json] [--matches N] [--first-seed S] [--workers N]``: 2 vs 2 matches.

Plays N seeded matches of benchmarks/scenarios/match_vs_baseline.yaml: the team layer (red:
Jupp and Sepp with behaviors/team/ above their robot agents, attacking the yellow goal) against a
baseline team of the same robots without a team layer (blue: each robot runs the striker skills
alone), with the game controller of behaviors/world/game_controller.py (two halves of
``--half-s``, default 3 minutes). Each match is one :class:`framework.rollouts.Job`
(:func:`play_match`, seeded from its arguments only), so the results are identical for any
number of workers.

Figures:

- **win rate**: matches the team layer won (more goals), drew and lost; goals for and against;
  own goals, and own goals by the team layer's goalkeeper (the robot nearest its goal);
- **speed** (``--speed``): one match's first ``--speed-s`` simulated seconds headless without
  recording, with the default recording (as ``jupp run --rrd`` records), and bare ``mj_step`` of
  the same four-robot world, in one run: simulated s per CPU s (the machine is shared, so CPU
  time, not wall time);
- **soak** (``--soak S``): S simulated seconds of match play in one session: errors logged
  and the process's RSS every 300 simulated seconds (flat memory: no growth after the first
  sample);
- **scaling** (``--scaling``): matches per hour of wall time with 2 workers against 1 (the same
  matches), and whether the results are identical.
"""

from __future__ import annotations

import json
import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from framework import argtypes
from framework.rollouts import Job, run_jobs

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "benchmarks" / "scenarios" / "match_vs_baseline.yaml"
TEAM, BASELINE = "red", "blue"


def _composition(half_s: float) -> Any:
    """The scenario, loaded, with halves of ``half_s`` (the game controller's param; its
    Params model validates it when the session builds)."""
    from framework.composition import load_composition

    comp = load_composition(SCENARIO)
    gc = comp.decl.world_agents["game_controller"]
    gc.params = {**gc.params, "half_s": float(half_s)}
    return comp


def match_duration_s(session: Any) -> float:
    """Initial state plus two halves (the game controller's clock runs from the first ready)."""
    gc = session.world_runtime.agents["game_controller"]
    return float(gc.params.initial_s + 2 * gc.params.half_s + 0.1)


def play_match(seed: int, half_s: float = 180.0) -> dict:
    """One seeded match; the score, goals and per-robot figures (JSON-able)."""
    from sim.session import Session
    from sim.world_match import MatchWatch

    session = Session(SCENARIO, seed=seed, composition=_composition(half_s))
    watch = MatchWatch(session)
    c0 = time.process_time()
    dur = match_duration_s(session)
    session.run(dur)
    cpu = time.process_time() - c0
    rep = watch.report()
    gf, ga = rep["score"].get(TEAM, 0), rep["score"].get(BASELINE, 0)
    own = [g for g in rep["goals"] if g["own_goal"] and g["scorer_team"] == TEAM]
    return dict(seed=seed, goals_for=gf, goals_against=ga,
                result="win" if gf > ga else "draw" if gf == ga else "loss",
                own_goals=len(own), keeper_own_goals=sum(g["keeper_own_goal"] for g in own),
                goals=rep["goals"], robots=rep["robots"], sim_s=round(dur, 2),
                cpu_s=round(cpu, 1))


def tournament(matches: int, workers: int | None, half_s: float, seed0: int = 0) -> dict:
    jobs = [Job(f"match {seed0 + k}", "benchmarks.match:play_match",
                {"seed": seed0 + k, "half_s": half_s}) for k in range(matches)]
    t0 = time.perf_counter()
    rows = run_jobs(jobs, workers=workers, progress="matches")
    wall = time.perf_counter() - t0
    wins = sum(r["result"] == "win" for r in rows)
    return dict(
        matches=matches, half_s=half_s, wins=wins,
        draws=sum(r["result"] == "draw" for r in rows),
        losses=sum(r["result"] == "loss" for r in rows),
        win_rate=round(wins / max(matches, 1), 3),
        goals_for=sum(r["goals_for"] for r in rows),
        goals_against=sum(r["goals_against"] for r in rows),
        own_goals=sum(r["own_goals"] for r in rows),
        keeper_own_goals=sum(r["keeper_own_goals"] for r in rows),
        wall_s=round(wall, 1), rows=rows)


def speed(sim_s: float, seed: int = 0) -> dict:
    """Simulated s per CPU s: headless, with the default recording, bare mj_step (one run)."""
    import mujoco
    import rerun as rr

    from sim.rerun_session import SessionRecording
    from sim.session import Session

    def timed(fn) -> float:
        c0 = time.process_time()
        fn()
        return time.process_time() - c0

    out: dict[str, Any] = {"sim_s": sim_s}
    s = Session(SCENARIO, seed=seed)
    out["headless_x"] = round(sim_s / timed(lambda: s.run(sim_s)), 2)
    from framework.recording import close_recording, open_recording

    with tempfile.TemporaryDirectory() as tmp:
        s = Session(SCENARIO, seed=seed)
        for rt in s.runtimes:  # as `jupp run --rrd`: per-layer tick cost in the recording
            rt.timing = True

        def recorded() -> None:
            rec = rr.RecordingStream("jupp_bench_match")
            recorder = SessionRecording(s, rec)  # every robot, as `jupp run --rrd` records
            open_recording(rec, recorder.blueprint, rrd=Path(tmp) / "match.rrd")
            recorder.attach()
            s.run(sim_s)
            recorder.detach()
            close_recording(rec)

        out["recorded_x"] = round(sim_s / timed(recorded), 2)
    w = Session(SCENARIO, seed=seed, agents=False).sim.world
    w.reset(seed)
    n = round(sim_s * w.rate)
    out["bare_mj_step_x"] = round(sim_s / timed(lambda: mujoco.mj_step(w.model, w.data, nstep=n)),
                                  2)
    return out


def _rss_mib() -> float:
    """This process's resident set size (MiB), from /proc (Linux)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def soak(sim_s: float, every_s: float = 300.0, seed: int = 0) -> dict:
    """``sim_s`` of match play in one session (halves of ``sim_s / 2``): exceptions (the run
    raises on none: ``on_error`` stays the composition's ``log``, errors are counted) and the
    RSS every ``every_s`` simulated seconds."""
    from sim.session import Session
    from sim.world_match import MatchWatch

    session = Session(SCENARIO, seed=seed, composition=_composition(sim_s / 2))
    watch = MatchWatch(session)
    rss = [(0.0, round(_rss_mib(), 1))]
    c0 = time.process_time()
    t = 0.0
    while t < sim_s - 1e-9:
        step = min(every_s, sim_s - t)
        session.run(step)
        t += step
        rss.append((round(t, 1), round(_rss_mib(), 1)))
    rep = watch.report()
    errors = sum(len(rt.events.of(level="error")) for rt in session.all_runtimes)
    return dict(sim_s=sim_s, cpu_s=round(time.process_time() - c0, 1), rss_mib=rss,
                rss_growth_mib=round(rss[-1][1] - rss[1][1], 1) if len(rss) > 2 else 0.0,
                errors=errors, score=rep["score"], goals=len(rep["goals"]))


def scaling(matches: int, half_s: float) -> dict:
    """Matches per wall hour with 1 and 2 workers, same matches; identical results?"""
    one = tournament(matches, 1, half_s)
    two = tournament(matches, 2, half_s)
    strip = [{k: v for k, v in r.items() if k != "cpu_s"} for r in one["rows"]]
    same = strip == [{k: v for k, v in r.items() if k != "cpu_s"} for r in two["rows"]]
    per_h = [round(3600 * matches / t["wall_s"], 1) for t in (one, two)]
    return dict(matches=matches, half_s=half_s, matches_per_hour_1=per_h[0],
                matches_per_hour_2=per_h[1], speedup=round(per_h[1] / per_h[0], 2),
                identical=same)


def main(argv: list[str] | None = None) -> int:
    ap = argtypes.command_parser("jupp bench match", __doc__)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--matches", type=argtypes.int_at_least(1), default=20,
                    help="seeded matches to play (default 20)")
    ap.add_argument("--first-seed", type=argtypes.int_at_least(0), default=0,
                    help="seed of the first match; the others follow (default 0)")
    ap.add_argument("--workers", type=int, default=None,
                    help="worker processes (default: one per core)")
    ap.add_argument("--half-s", type=argtypes.seconds, default=180.0,
                    help="length of a half in simulated seconds (default 180)")
    ap.add_argument("--speed", action="store_true",
                    help="also measure the speed of a match against bare mj_step (default off)")
    ap.add_argument("--speed-s", type=argtypes.seconds, default=60.0,
                    help="simulated seconds of the speed runs (default 60)")
    ap.add_argument("--scaling", type=int, default=0, metavar="N",
                    help="also play N matches with 1 and with 2 workers (default 0: skip)")
    ap.add_argument("--soak", type=argtypes.seconds_or_zero, default=0.0, metavar="S",
                    help="also play S simulated seconds in one session, with RSS (default 0)")
    args = ap.parse_args(argv)
    out = tournament(args.matches, args.workers, args.half_s, args.first_seed)
    if args.speed:
        out["speed"] = speed(args.speed_s)
    if args.scaling:
        out["scaling"] = scaling(args.scaling, args.half_s)
    if args.soak:
        out["soak"] = soak(args.soak)
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    print(f"{out['matches']} matches of 2 x {args.half_s:g} s, team layer ({TEAM}) against the "
          f"baseline ({BASELINE}): won {out['wins']}, drew {out['draws']}, lost {out['losses']} "
          f"(win rate {100 * out['win_rate']:.0f} %)")
    print(f"goals for {out['goals_for']}, against {out['goals_against']}; own goals "
          f"{out['own_goals']}, by the goalkeeper {out['keeper_own_goals']}")
    for r in out["rows"]:
        print(f"  seed {r['seed']:>3}: {r['goals_for']}:{r['goals_against']} {r['result']:<5}"
              f" cpu {r['cpu_s']:.0f} s")
    cpu = [r["cpu_s"] for r in out["rows"]]
    print(f"median {out['rows'][0]['sim_s'] / statistics.median(cpu):.2f}x real time per CPU "
          f"second (headless), wall {out['wall_s']:.0f} s")
    if "speed" in out:
        sp = out["speed"]
        print(f"speed ({sp['sim_s']:g} s): headless {sp['headless_x']}x, default recording "
              f"{sp['recorded_x']}x, bare mj_step {sp['bare_mj_step_x']}x real time per CPU s")
    if "soak" in out:
        so = out["soak"]
        print(f"soak {so['sim_s']:g} s: {so['errors']} errors, RSS {so['rss_mib'][1][1]} -> "
              f"{so['rss_mib'][-1][1]} MiB ({so['rss_growth_mib']:+} MiB after the first "
              f"sample), {so['goals']} goals, cpu {so['cpu_s']:.0f} s")
    if "scaling" in out:
        sc = out["scaling"]
        print(f"scaling ({sc['matches']} matches): {sc['matches_per_hour_1']} matches/h with 1 "
              f"worker, {sc['matches_per_hour_2']} with 2 ({sc['speedup']}x); identical results: "
              f"{sc['identical']}")
    return 0
