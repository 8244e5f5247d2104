"""Recording a walk to a headless Rerun file: plain records in, ``.rrd`` out.

The walking loop fills :class:`FrameRecord` / :class:`PlanRecord` and hands them, with the robot's
:class:`MeshGeometry` list and a :class:`SceneConfig`, to :class:`WalkRecorder` (incremental) or
:func:`record_walk` (all at once).  :func:`read_recording` summarises a file for tests.
"""

from humanoid_srf.recording.readback import (
    EntityContents,
    RecordingContents,
    read_recording,
    rerun_executable,
    verify_recording,
)
from humanoid_srf.recording.rerun_log import TIMELINE, WalkRecorder, default_blueprint, record_walk
from humanoid_srf.records import FrameRecord, MeshGeometry, PlanRecord, SceneConfig

__all__ = [
    "TIMELINE",
    "EntityContents",
    "FrameRecord",
    "MeshGeometry",
    "PlanRecord",
    "RecordingContents",
    "SceneConfig",
    "WalkRecorder",
    "default_blueprint",
    "read_recording",
    "record_walk",
    "rerun_executable",
    "verify_recording",
]
