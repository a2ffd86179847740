"""Screenshots of every tab of the Rerun web viewer, as a user sees ``jupp run --serve``.

    python scripts/viewer_screenshots.py [--out docs/screenshots] [--duration 8]

Steps: install Debian's ``chromium`` if it is missing (``apt-get``, as root), run
``jupp run demos/striker.yaml --serve``, wait until the run is over (the server keeps the whole
recording), open the viewer in headless Chromium, then for every tab of the recording's blueprint
make that tab the active one and save a PNG of the window. The script fails (exit status 1) when
a page stays blank or unloaded, judged from pixel statistics (``judge``), or when switching tabs
leaves the picture unchanged.

Design decisions:

- Chromium is driven over the DevTools protocol (``scripts/cdp.py``, standard library only),
  not with ``--screenshot``: the viewer is a WebAssembly app that streams the recording after
  the page's load event, so one waits for the picture, not for the page.
- The viewer draws its tabs on a canvas; there is no DOM to click. A tab is selected by sending
  the recording's own blueprint again with ``active_tab`` set (``make_active``) to the same
  server, so every screenshot shows exactly the layout ``jupp run`` sends.
- WebGL without a GPU: Chromium renders it with SwiftShader, which recent versions enable only
  with ``--enable-unsafe-swiftshader`` (safe here: the page is our own localhost viewer).
"""

from __future__ import annotations

import argparse
import io
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from cdp import Page  # noqa: E402  (the script's own directory, see above)

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--enable-unsafe-swiftshader", "--hide-scrollbars", "--mute-audio",
]
# A loaded tab draws plot lines, the robot's colours and the green of active behaviors: at
# least this fraction of its pixels is coloured (saturation and value both > 0.35). Measured:
# the viewer's loading screen and an empty viewer are grey (< 0.05 %), the emptiest of our
# tabs still about 1 %. Chosen an order of magnitude below that.
MIN_COLOURED = 0.002
# A loaded tab is not flat: grey-level standard deviation above this (an unloaded white or
# black page is ~0).
MIN_STD = 12.0
# Two tabs must differ in at least this mean absolute grey level, else the switch failed.
MIN_TAB_DIFF = 2.0
# The tab bar: pixel rows of the viewer's tab labels (below the 34 px top panel; the viewer's
# UI is not scaled with the window), and how many of its pixels must change when another tab
# becomes active (its label is drawn highlighted: a few hundred pixels).
TAB_BAR_ROWS = (40, 60)
MIN_TAB_BAR_PIXELS = 30
# The viewer has caught up when two screenshots STEADY_S apart differ by less than this mean
# absolute grey level (a moving time cursor and a growing plot differ by more).
STEADY_S = 2.0
MAX_STEADY_DIFF = 0.5


class ScreenshotError(RuntimeError):
    """A step failed; the message says which and why."""


def ensure_chromium() -> str:
    """The chromium binary, installed from Debian's archive if it is missing."""
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found:
        return found
    if os.geteuid() != 0:
        raise ScreenshotError("chromium is not installed and this is not root: "
                              "run `apt-get install chromium` first")
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    for cmd in (["apt-get", "update"], ["apt-get", "install", "-y", "chromium"]):
        print("viewer_screenshots:", " ".join(cmd), file=sys.stderr, flush=True)
        subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    found = shutil.which("chromium")
    if not found:
        raise ScreenshotError("apt-get installed chromium, but it is not on PATH")
    return found


def judge(png: bytes) -> tuple[bool, dict[str, float]]:
    """Whether a screenshot shows a loaded viewer; the statistics it is judged by."""
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    hsv = np.asarray(img.convert("HSV"), dtype=np.float64) / 255.0
    grey = np.asarray(img.convert("L"), dtype=np.float64)
    coloured = float(np.mean((hsv[..., 1] > 0.35) & (hsv[..., 2] > 0.35)))
    stats = {"coloured": coloured, "std": float(grey.std())}
    return coloured >= MIN_COLOURED and stats["std"] >= MIN_STD, stats


def _grey(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=np.float64)


def _other_tab(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two screenshots show different tabs: the tab bar's highlight moved (its pixels,
    not the data, which keeps arriving while the viewer ingests the run) and the pictures
    differ."""
    strip = slice(*TAB_BAR_ROWS)
    moved = int(np.sum(np.abs(a[strip] - b[strip]) > 40)) >= MIN_TAB_BAR_PIXELS
    return moved and float(np.abs(a - b).mean()) >= MIN_TAB_DIFF


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def start_run(composition: str, duration: float, seed: int,
              rrd: Path) -> tuple[subprocess.Popen, str, str]:
    """``jupp run --serve --rrd``; returns (process, web viewer URL, gRPC URL) once the run is
    over (the file is then complete)."""
    cmd = [sys.executable, "-m", "jupp", "run", composition, "--serve", "--serve-seconds", "900",
           "--duration", f"{duration:g}", "--seed", str(seed), "--rrd", str(rrd)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True,
                            env=dict(os.environ, PYTHONHASHSEED="0"))
    web = grpc = None
    assert proc.stdout is not None
    for line in proc.stdout:
        m = re.search(r"web viewer \(localhost only\): (\S+).*--connect (\S+)\)", line)
        if m:
            web, grpc = m.group(1), m.group(2)
        if line.startswith("serving the recording at"):
            return proc, web or "", grpc or ""
    err = proc.stderr.read() if proc.stderr else ""
    raise ScreenshotError(f"jupp run ended before serving (status {proc.wait()}): {err.strip()}")


def ranges_from_rrd(path: Path) -> dict[str, tuple[float, float]]:
    """Entity path -> (min, max) of its scalars in the recording: what ``Recorder.ranges``
    gave ``jupp run`` for the blueprint it sent at the end, read back from the file."""
    import pyarrow as pa
    from rerun.chunk import RrdReader

    lo: dict[str, float] = {}
    hi: dict[str, float] = {}
    for chunk in RrdReader(path).stream():
        rb = chunk.to_record_batch()
        if "Scalars:scalars" not in rb.schema.names:
            continue
        col = rb.column("Scalars:scalars")
        flat = col.flatten() if pa.types.is_list(col.type) else col
        v = np.asarray(flat.to_numpy(zero_copy_only=False), dtype=np.float64)
        v = v[np.isfinite(v)]
        if not v.size:
            continue
        ent = chunk.entity_path.lstrip("/")
        lo[ent] = min(lo.get(ent, np.inf), float(v.min()))
        hi[ent] = max(hi.get(ent, -np.inf), float(v.max()))
    return {e: (lo[e], hi[e]) for e in lo}


def blueprints(composition: str, seed: int,
               ranges: dict[str, tuple[float, float]] | None = None) -> list:
    """The blueprint ``jupp run`` sends at the end of its run (``ranges``: the recorded data's,
    for the plots' y axes), once per tab with that tab active."""
    from framework.recording.blueprint import build_blueprint, tab_names
    from framework.recording.layout import describe
    from sim.rerun_world import MujocoWorldLog
    from sim.session import Session

    session = Session(ROOT / composition, seed=seed)
    agents = describe(session.runtimes[0])
    world = MujocoWorldLog(session.sim.world.model, session.sim.world.data)
    names = tab_names(agents)
    return [(n, build_blueprint(agents, focus=world.focus_path, active_tab=i, ranges=ranges))
            for i, n in enumerate(names)]


def _slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


def _wait_loaded(page: Page, timeout_s: float, settle_s: float,
                 unlike: Sequence[np.ndarray] = ()) -> bytes:
    """A screenshot judged loaded, and steady: two in a row, ``STEADY_S`` apart, alike (the
    viewer has caught up with the stream; the time cursor moves while it ingests). It must
    also differ from every picture in ``unlike`` (the other tabs: the switch took effect).
    Raises if none comes in ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    time.sleep(settle_s)
    last, why = None, "no screenshot"
    while True:
        try:
            png = page.screenshot_png()
        except TimeoutError:  # a browser starved of CPU by other processes: ask again
            if time.monotonic() > deadline:
                raise ScreenshotError(f"the browser gave no screenshot within {timeout_s:g} s"
                                      ) from None
            continue
        ok, stats = judge(png)
        grey = _grey(png)
        steady = last is not None and float(np.abs(grey - last).mean()) < MAX_STEADY_DIFF
        new = all(_other_tab(grey, u) for u in unlike)
        if ok and steady and new:
            return png
        if ok and new and time.monotonic() > deadline:
            # loaded and switched, but something keeps moving (a live time cursor): take it
            print(f"viewer_screenshots: not steady after {timeout_s:g} s, taking it as it is",
                  file=sys.stderr, flush=True)
            return png
        why = (f"coloured {stats['coloured']:.4f}, std {stats['std']:.1f}" if not ok
               else "the picture kept changing" if not steady
               else "it looks like another tab")
        if time.monotonic() > deadline:
            raise ScreenshotError(f"the viewer did not show a loaded, steady new tab within "
                                  f"{timeout_s:g} s ({why})")
        last = grey
        time.sleep(STEADY_S)


def take(out: Path, composition: str, duration: float, seed: int, width: int, height: int,
         timeout_s: float) -> list[Path]:
    import rerun as rr

    chromium = ensure_chromium()
    profile = tempfile.mkdtemp(prefix="jupp_chromium_")
    rrd = Path(profile) / "run.rrd"
    run, web_url, grpc_url = start_run(composition, duration, seed, rrd)
    tabs = blueprints(composition, seed, ranges_from_rrd(rrd))
    port = _free_port()
    browser = subprocess.Popen(
        [chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
         f"--remote-debugging-port={port}", f"--window-size={width},{height}", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )
    written: list[Path] = []
    try:
        page = Page.first(port)
        page.call("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)
        page.call("Page.navigate", url=web_url)
        # the first load streams the whole run into the viewer: wait until it has caught up
        # (steady), else a tab switch queues behind the data
        first = _wait_loaded(page, timeout_s * 5, settle_s=5.0)
        # the run's own recording (jupp run names it <composition stem>-<seed>): another id
        # would open a second, empty recording in the viewer
        rec = rr.RecordingStream("jupp", recording_id=f"{Path(composition).stem}-{seed}")
        rec.connect_grpc(grpc_url)
        out.mkdir(parents=True, exist_ok=True)
        # the overview as the run's last blueprint shows it (the y ranges of its data): until
        # the viewer has applied that one, it may replace a tab sent before it; a tab that
        # still looks like this picture was not switched to and is sent again
        rec.send_blueprint(tabs[0][1], make_active=True)
        rec.flush()
        overview = _wait_loaded(page, timeout_s, settle_s=STEADY_S)
        seen = {0: _grey(overview)}
        if float(np.abs(_grey(first) - seen[0]).mean()) >= MIN_TAB_DIFF:
            seen[-1] = _grey(first)  # the layout before the data's ranges: not a tab either
        # the overview (shown first) last: by then the viewer has ingested the whole run, which
        # on a loaded machine takes longer than the first picture does
        for i in [*range(1, len(tabs)), 0]:
            name, bp = tabs[i]
            others = [g for j, g in seen.items() if j not in (i, -1) or (i != 0 and j == -1)]
            for attempt in (1, 2):  # a viewer still ingesting may drop a blueprint: send again
                rec.send_blueprint(bp, make_active=True)
                rec.flush()
                try:
                    png = _wait_loaded(page, timeout_s, settle_s=2.0, unlike=others)
                    break
                except ScreenshotError:
                    if attempt == 2:
                        raise
            seen[i] = _grey(png)
            path = out / f"{i}_{_slug(name)}.png"
            path.write_bytes(png)
            written.append(path)
            print(f"viewer_screenshots: {path} ({name})", file=sys.stderr, flush=True)
        page.close()
    finally:
        for proc in (browser, run):
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGTERM)
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
        shutil.rmtree(profile, ignore_errors=True)
    return written


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "screenshots",
                    help="directory for the PNGs (default: docs/screenshots)")
    ap.add_argument("--composition", default="demos/striker.yaml",
                    help="composition to run (default: demos/striker.yaml)")
    ap.add_argument("--duration", type=float, default=8.0,
                    help="simulated seconds of the run (default: 8)")
    ap.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    ap.add_argument("--size", default="1600x1000",
                    help="window size WIDTHxHEIGHT in pixels (default: 1600x1000)")
    ap.add_argument("--timeout", type=float, default=90.0,
                    help="wall seconds a tab may take to load (default: 90)")
    args = ap.parse_args(argv)
    width, height = (int(x) for x in args.size.lower().split("x"))
    try:
        take(args.out, args.composition, args.duration, args.seed, width, height, args.timeout)
    except (ScreenshotError, subprocess.CalledProcessError) as exc:
        print(f"viewer_screenshots: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
