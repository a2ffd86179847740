#!/usr/bin/env python3
"""One entry point for a fresh clone: set up a virtual environment, then run the demo or the tests.

    python3 dev.py demo   # set up, run the striker demo headless, save a Rerun recording
    python3 dev.py test   # set up, run ruff and the test suite (what .ci/run calls)

Only the standard library is used here, so this runs with nothing but Python and pip.
The environment lives in .venv/ and is reinstalled only when pyproject.toml changes.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
STAMP = VENV / ".jupp-installed"


def _venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def setup() -> Path:
    """Create .venv and install jupp (editable, with test extras) unless already current."""
    want = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    py = _venv_python()
    if not py.exists():
        print("dev.py: creating .venv", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    if not STAMP.exists() or STAMP.read_text() != want:
        print("dev.py: installing jupp and its dependencies into .venv", flush=True)
        subprocess.run([py, "-m", "pip", "install", "-q", "--upgrade", "pip"], check=True)
        subprocess.run([py, "-m", "pip", "install", "-q", "-e", f"{ROOT}[test]"], check=True)
        STAMP.write_text(want)
    return py


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in ("demo", "test"):
        print(__doc__)
        return 2
    py = setup()
    env = dict(os.environ, PYTHONHASHSEED="0")
    if argv[0] == "demo":
        cmd = [py, "-m", "jupp", "run", "demos/striker.yaml", "--rrd", "out/striker.rrd", *argv[1:]]
        return subprocess.run(cmd, cwd=ROOT, env=env).returncode
    lint = subprocess.run([py, "-m", "ruff", "check", "."], cwd=ROOT, env=env).returncode
    tests = subprocess.run([py, "-m", "pytest", "-q", *argv[1:]], cwd=ROOT, env=env).returncode
    return tests or lint


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
