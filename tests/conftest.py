"""Test-suite settings shared by every test.

Every runtime a test builds is a strict run (framework/strict_reads.py): reading a value that
the code does not declare in ``config_reads`` / ``sensor_reads`` raises, so the scenario tests
(walking, kicks, falls, get-ups, soccer) also prove that the declarations are complete for
every code path they take. Subprocesses (``jupp run`` in a test) inherit the setting.
"""

import os

from framework.strict_reads import ENV

os.environ.setdefault(ENV, "1")
