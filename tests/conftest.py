"""Test-suite settings shared by every test.

Every runtime a test builds is a strict run (framework/strict_reads.py): reading a value that
the code does not declare in ``config_reads`` / ``sensor_reads`` raises, so the scenario tests
(walking, kicks, falls, get-ups, soccer) also prove that the declarations are complete for
every code path they take. Subprocesses (``jupp run`` in a test) inherit the setting.

Progress output is off (``jupp -q``), so a test that checks a command's stderr sees its
messages only; the progress tests (tests/cli) set the verbosity they test.
"""

import os

from framework.strict_reads import ENV
from jupp.progress import QUIET, VERBOSITY_ENV

os.environ.setdefault(ENV, "1")
os.environ.setdefault(VERBOSITY_ENV, str(QUIET))
