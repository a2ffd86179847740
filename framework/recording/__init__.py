"""Rerun recording of the agent hierarchy: every layer, on its own ticks, in one file.

Robot-agnostic: this package knows agents, layers, values and behaviors, never a simulator; the
3D world comes in through the small ``WorldLog`` protocol (``sim/rerun_world.py`` implements it
for MuJoCo). Modules, one concept each:

- ``paths``     entity path scheme and the ``sim_time`` timeline (exact ns from the scheduler)
- ``layout``    ``AgentInfo``: what the recording knows of each agent; layers (robot, body part,
  joint); the logged entities of each agent (``AgentInfo.entities``)
- ``families``  quantity families: which series share a plot (one unit per plot)
- ``buffers``   preallocated column blocks sent with ``rr.send_columns`` (no per-value calls)
- ``detail``    the ``default`` and ``full`` detail levels
- ``graph``     the hierarchy graph with active behaviors
- ``blueprint`` the default viewer layout (overview, robot, one tab per body-part kind, joints,
  the other leaves; the 3D world beside every tab)
- ``unit``      one ticking layer's block and how a tick fills its row
- ``recorder``  the runtime observer that fills the blocks
- ``sinks``     .rrd file, native viewer, localhost web viewer

Usage::

    rec = rr.RecordingStream("jupp")
    recorder = Recorder(runtime, rec, detail="default", world=world_log)
    open_recording(rec, recorder.blueprint, rrd="out/run.rrd")
    recorder.attach()
    runtime.run(10.0)
    recorder.detach()
    close_recording(rec)
"""

from framework.recording.detail import Detail
from framework.recording.recorder import Recorder, describe, record_runtime
from framework.recording.sinks import NoDisplayError, close_recording, open_recording

__all__ = [
    "Detail",
    "NoDisplayError",
    "Recorder",
    "close_recording",
    "describe",
    "open_recording",
    "record_runtime",
]
