"""Recording a walk to a headless Rerun file: plain records in, ``.rrd`` out.

The walking loop fills :class:`FrameRecord` / :class:`PlanRecord` and hands them, with the robot's
:class:`MeshGeometry` list and a :class:`SceneConfig`, to :class:`WalkRecorder` (incremental) or
:func:`record_walk` (all at once).  One module per job: ``rerun_log`` (the recorder), ``scene3d`` (the
3-D scene), ``topdown`` (the top view), ``plots`` (time series), ``blueprint`` (the layout),
``columns`` (timeline and per-frame columns), ``geometry`` and ``style`` (numpy helpers, colours).
Reading a file back (for tests and sanity checks, needs ``pyarrow``) is
:mod:`humanoid_srf.recording.readback`, which this package does not import.
"""

from humanoid_srf.recording.rerun_log import TIMELINE, WalkRecorder, default_blueprint, record_walk
from humanoid_srf.records import FrameRecord, MeshGeometry, PlanRecord, SceneConfig

__all__ = [
    "TIMELINE",
    "FrameRecord",
    "MeshGeometry",
    "PlanRecord",
    "SceneConfig",
    "WalkRecorder",
    "default_blueprint",
    "record_walk",
]
