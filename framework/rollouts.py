"""One runner for every batch of simulations: local worker processes, or a Ray cluster.

A batch is a list of :class:`Job` values, each naming a function by import path
(``"package.module:function"``) with JSON-able keyword arguments; :func:`run_jobs` returns their
results in job order. The runner knows nothing about robots or MuJoCo: a job is any function whose
result depends only on its arguments (it seeds itself from them), which is what makes the results
identical for any number of workers and any scheduling order.

Why not ``ProcessPoolExecutor``: when one of its workers dies (a segfault in a native library, the
out-of-memory killer) the whole pool breaks and every pending job fails with it. Here each local
worker is a process of its own with a pipe, and the dispatcher knows which job each worker holds,
so a dead worker costs only that job: a fresh worker takes its place and the job is retried up to
``retries`` times. An exception raised *by* a job is not retried (the job is deterministic, it
would raise again); it is reported as :class:`JobError` with the job's key and the worker's
traceback. Workers start with the ``forkserver`` context where the platform has it, else
``spawn``: never ``fork``, which would copy a parent's threads and native library state (MuJoCo,
Ray, BLAS pools) into the child.

With ``ray_address`` the same jobs run as Ray tasks (``ray`` is the optional extra
``jupp[cluster]``, imported only here, only then). ``"local"`` starts a local Ray runtime on this
machine (tests, the scaling bench); any other value is passed to ``ray.init(address=...)``, e.g.
``"auto"`` or ``"ray://head:10001"``, and ships this project's source tree as the tasks' working
directory. Ray's own ``max_retries`` retries a task whose worker died; at most ``workers`` tasks
are in flight at once, so a Ray run uses the same parallelism as a local one.
"""

from __future__ import annotations

import contextlib
import importlib
import multiprocessing as mp
import os
import sys
import threading
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Job:
    """One evaluation: ``fn`` is ``"package.module:function"``, called as ``fn(**kwargs)``."""

    key: str
    fn: str
    kwargs: dict[str, Any] = field(default_factory=dict)


class JobError(RuntimeError):
    """A job raised, or its worker died more often than ``retries`` allows."""

    def __init__(self, key: str, message: str):
        super().__init__(f"job {key!r}: {message}")
        self.key = key


def call(fn: str, kwargs: dict[str, Any]) -> Any:
    """Import ``fn`` ("package.module:function") and call it with ``kwargs``."""
    module, _, name = fn.partition(":")
    if not name:
        raise ValueError(f"job function {fn!r}: expected 'package.module:function'")
    return getattr(importlib.import_module(module), name)(**kwargs)


def run_jobs(jobs: Sequence[Job], *, workers: int | None = None, ray_address: str | None = None,
             retries: int = 1, progress: str | None = None) -> list:
    """Run ``jobs``; their results in job order (see the module docstring).

    ``workers=None`` uses min(len(jobs), os.cpu_count()); ``workers=1`` without Ray runs in this
    process (no worker to die, so no retries). ``progress`` labels a progress display of the
    finished jobs on stderr.
    """
    jobs = list(jobs)
    keys = [j.key for j in jobs]
    if len(set(keys)) != len(keys):
        raise ValueError("run_jobs: job keys must be unique")
    if not jobs:
        return []
    n = max(1, min(len(jobs), workers or os.cpu_count() or 1))
    tick = _progress(progress, len(jobs))
    try:
        if ray_address is not None:
            return _run_ray(jobs, n, ray_address, retries, tick)
        if n == 1:
            out = []
            for j in jobs:
                try:
                    out.append(call(j.fn, j.kwargs))
                except Exception as e:
                    raise JobError(j.key, f"{type(e).__name__}: {e}") from e
                tick(j.key)
            return out
        return _run_local(jobs, n, retries, tick)
    finally:
        tick(close=True)


# -- local worker processes -------------------------------------------------------------------


def _context() -> mp.context.BaseContext:
    methods = mp.get_all_start_methods()
    return mp.get_context("forkserver" if "forkserver" in methods else "spawn")


def _watch(alive: Connection) -> None:
    """End this worker when the dispatcher is gone (its end of ``alive`` closed), also in the
    middle of a job: an interrupted run leaves no orphans computing for nobody."""
    with contextlib.suppress(EOFError, OSError):
        alive.recv()
    os._exit(1)


def _worker(conn: Connection, alive: Connection) -> None:
    """A worker's loop: (index, fn, kwargs) in, (index, ok, result or traceback) out."""
    threading.Thread(target=_watch, args=(alive,), daemon=True).start()
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        i, fn, kwargs = msg
        try:
            conn.send((i, True, call(fn, kwargs)))
        except Exception as e:
            conn.send((i, False, f"{type(e).__name__}: {e}\n{traceback.format_exc()}"))


class _Worker:
    def __init__(self, ctx: mp.context.BaseContext):
        self.conn, child = ctx.Pipe()
        alive_r, self._alive = ctx.Pipe(duplex=False)
        self.proc = ctx.Process(target=_worker, args=(child, alive_r), daemon=True)
        self.proc.start()
        child.close()
        alive_r.close()
        self.job: int | None = None

    def stop(self) -> None:
        with contextlib.suppress(BrokenPipeError, OSError):
            self.conn.send(None)
        self.proc.join(timeout=5)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join()
        self.conn.close()
        self._alive.close()


def _run_local(jobs: list[Job], n: int, retries: int, tick: Callable[..., None]) -> list:
    ctx = _context()
    results: list[Any] = [None] * len(jobs)
    done = [False] * len(jobs)
    deaths = [0] * len(jobs)
    queue = list(range(len(jobs)))  # job indices still to run, lowest first
    pool = [_Worker(ctx) for _ in range(n)]
    try:
        while not all(done):
            for w in pool:
                if w.job is None and queue:
                    w.job = queue.pop(0)
                    j = jobs[w.job]
                    w.conn.send((w.job, j.fn, j.kwargs))
            busy = [w for w in pool if w.job is not None]
            ready = wait([w.conn for w in busy] + [w.proc.sentinel for w in busy])
            for k, w in enumerate(pool):
                if w.job is None:
                    continue
                dead = w.proc.sentinel in ready
                if w.conn in ready:
                    try:
                        i, ok, value = w.conn.recv()
                    except (EOFError, OSError):
                        dead = True  # the pipe closed: the worker is gone or going
                    else:
                        if not ok:
                            raise JobError(jobs[i].key, value)
                        results[i], done[i], w.job = value, True, None
                        tick(jobs[i].key)
                        continue
                if dead:
                    i = w.job
                    deaths[i] += 1
                    w.job = None
                    w.stop()
                    code = w.proc.exitcode
                    if deaths[i] > retries:
                        raise JobError(jobs[i].key, f"its worker died {deaths[i]} times "
                                                    f"(last exit code {code})")
                    print(f"rollouts: worker died (exit code {code}) in job {jobs[i].key!r}; "
                          f"retrying ({deaths[i]} of {retries})", file=sys.stderr)
                    queue.insert(0, i)
                    pool[k] = _Worker(ctx)
    finally:
        for w in pool:
            w.stop()
    return results


# -- Ray ----------------------------------------------------------------------------------------


def _run_ray(jobs: list[Job], n: int, address: str, retries: int,
             tick: Callable[..., None]) -> list:
    try:
        import ray
    except ImportError as e:  # the optional extra
        raise RuntimeError("ray_address needs Ray: pip install 'jupp[cluster]'") from e
    if not ray.is_initialized():
        # local Ray workers import what this process imports: its sys.path, the project first
        pythonpath = os.pathsep.join(dict.fromkeys(p for p in (str(ROOT), *sys.path) if p))
        if address == "local":
            ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False,
                     logging_level="WARNING", configure_logging=False,
                     runtime_env={"env_vars": {"PYTHONPATH": pythonpath}})
        else:
            ray.init(address=address, log_to_driver=False, logging_level="WARNING",
                     runtime_env={"working_dir": str(ROOT),
                                  "excludes": [".git", ".venv", "out", "*.rrd"]})
    remote = ray.remote(num_cpus=1, max_retries=retries, retry_exceptions=False)(call)
    results: list[Any] = [None] * len(jobs)
    pending: dict[Any, int] = {}
    nxt = 0
    while nxt < len(jobs) or pending:
        while nxt < len(jobs) and len(pending) < n:
            pending[remote.remote(jobs[nxt].fn, jobs[nxt].kwargs)] = nxt
            nxt += 1
        ready, _ = ray.wait(list(pending), num_returns=1)
        for ref in ready:
            i = pending.pop(ref)
            try:
                results[i] = ray.get(ref)
            except ray.exceptions.RayTaskError as e:
                raise JobError(jobs[i].key, str(e)) from None
            except ray.exceptions.RayError as e:  # the worker died more often than retries
                raise JobError(jobs[i].key, f"{type(e).__name__}: {e}") from None
            tick(jobs[i].key)
    return results


# -- progress -----------------------------------------------------------------------------------


def _progress(label: str | None, total: int) -> Callable[..., None]:
    """A callable that counts finished jobs (``tick(key)``; ``tick(close=True)`` ends it) on
    jupp's progress display (jupp/progress.py: stderr, a bar on a terminal, plain lines in a
    log); quiet without a label or without that module (the runner is usable on its own)."""
    try:
        from jupp.progress import Progress
    except ImportError:
        Progress = None
    if label is None or Progress is None:
        return lambda key="", close=False: None
    bar = Progress(total, label, unit="job")

    def tick(key: str = "", close: bool = False) -> None:
        if close:
            bar.close()
        else:
            bar.update(1, key)

    return tick
