"""Turn walking records into a headless Rerun ``.rrd`` file (Rerun 0.41): the recorder.

What is drawn, entity by entity, is in the module that draws it:

* :mod:`~humanoid_srf.recording.scene3d` -- the 3-D scene under ``world`` (robot meshes and poses,
  balance points, support polygon, plans, push arrows, the box the 3-D eye tracks);
* :mod:`~humanoid_srf.recording.topdown` -- the top view under ``topdown`` (footsteps planned and
  measured, support polygon, CoP / ZMP, CoM, DCM);
* :mod:`~humanoid_srf.recording.plots` -- the time series under ``plots`` (velocity, CoP and bounds,
  DCM and ZMP per axis, timings);
* ``certificate`` -- static markdown ``TextDocument``;
* :mod:`~humanoid_srf.recording.blueprint` -- the layout the file opens on.

:class:`WalkRecorder` only buffers records while the simulation runs (``add_frame`` costs a list append
and a name check) and writes every time series with one ``send_columns`` call per entity at
:meth:`WalkRecorder.close`.  This package knows nothing about the controller: it imports only numpy,
rerun and the record dataclasses.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from types import TracebackType

import rerun as rr

from humanoid_srf.recording.blueprint import default_blueprint
from humanoid_srf.recording.columns import TIMELINE
from humanoid_srf.recording.geometry import (
    body_entity,
    closed_strip,
    entity_part,
    footprint,
    quat_wxyz_to_xyzw,
    rotation_matrix,
)
from humanoid_srf.recording.plots import send_scalars
from humanoid_srf.recording.scene3d import log_floor, log_meshes, send_frames_3d, send_plans
from humanoid_srf.recording.topdown import log_grid, send_frames_topdown, send_plans_topdown
from humanoid_srf.records import FrameRecord, MeshGeometry, PlanRecord, SceneConfig

__all__ = [
    "TIMELINE",
    "WalkRecorder",
    "body_entity",
    "closed_strip",
    "default_blueprint",
    "entity_part",
    "footprint",
    "log_certificate",
    "quat_wxyz_to_xyzw",
    "record_walk",
    "rotation_matrix",
    "send_frames",
]


def log_certificate(rec: rr.RecordingStream, text: str) -> None:
    """The certificate summary as a static markdown document."""
    rec.log(
        "certificate",
        rr.TextDocument(text or "(no certificate)", media_type=rr.MediaType.MARKDOWN),
        static=True,
    )


def send_frames(rec: rr.RecordingStream, frames: Sequence[FrameRecord], scene: SceneConfig) -> None:
    """All per-frame time series: 3-D scene, top view, plots (nothing when there are no frames)."""
    send_frames_3d(rec, frames, scene)
    send_frames_topdown(rec, frames, scene)
    send_scalars(rec, frames)


def send_all_plans(rec: rr.RecordingStream, plans: Sequence[PlanRecord], scene: SceneConfig) -> None:
    """The plans in the 3-D scene and in the top view."""
    send_plans(rec, plans, scene)
    send_plans_topdown(rec, plans, scene)


# ----------------------------------------------------------------------------------------- recorders


class WalkRecorder:
    """Incremental recorder: static scene at construction, records buffered, time series written at close.

    Usage::

        with WalkRecorder(path, meshes, scene) as recorder:
            for ...:
                recorder.add_frame(FrameRecord(...))
                recorder.add_plan(PlanRecord(...))     # whenever the MPC re-plans
            recorder.set_certificate(text)
        # the file is complete (footer written) here
    """

    def __init__(
        self,
        path: str | Path,
        meshes: Sequence[MeshGeometry],
        scene: SceneConfig,
        *,
        certificate_text: str = "",
        app_id: str = "humanoid_srf",
    ) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.scene = scene
        self._certificate = certificate_text
        self._frames: list[FrameRecord] = []
        self._plans: list[PlanRecord] = []
        self._body_names: tuple[str, ...] | None = None
        self._closed = False
        self._rec = rr.RecordingStream(app_id)
        self._rec.save(self.path, default_blueprint=default_blueprint(scene))
        log_floor(self._rec, scene)
        log_meshes(self._rec, meshes)
        log_grid(self._rec, scene)

    @property
    def num_frames(self) -> int:
        """Frames buffered so far."""
        return len(self._frames)

    @property
    def num_plans(self) -> int:
        """Plans buffered so far."""
        return len(self._plans)

    def add_frame(self, frame: FrameRecord) -> None:
        """Buffer one frame; every frame must carry the same ``body_names`` as the first."""
        self._check_open()
        names = frame.body_names
        if self._body_names is None:
            self._body_names = names
        elif names is not self._body_names and names != self._body_names:
            raise ValueError("FrameRecord.body_names changed during the recording")
        self._frames.append(frame)

    def add(self, record: FrameRecord | PlanRecord) -> None:
        """Buffer a frame or a plan (a sink for the walking loop)."""
        if isinstance(record, PlanRecord):
            self.add_plan(record)
        else:
            self.add_frame(record)

    def add_plan(self, plan: PlanRecord) -> None:
        """Buffer one MPC plan."""
        self._check_open()
        self._plans.append(plan)

    def set_certificate(self, text: str) -> None:
        """Replace the certificate summary written at close."""
        self._certificate = text

    def close(self) -> Path:
        """Write the buffered time series and the certificate, then close the file (idempotent)."""
        if not self._closed:
            self._closed = True
            try:
                send_frames(self._rec, self._frames, self.scene)
                send_all_plans(self._rec, self._plans, self.scene)
                log_certificate(self._rec, self._certificate)
            finally:
                self._rec.disconnect()
        return self.path

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("WalkRecorder is closed")

    def __enter__(self) -> WalkRecorder:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


def record_walk(
    path: str | Path,
    meshes: Sequence[MeshGeometry],
    frames: Sequence[FrameRecord],
    plans: Sequence[PlanRecord],
    certificate_text: str,
    *,
    scene: SceneConfig,
    app_id: str = "humanoid_srf",
) -> Path:
    """Write a whole walk to ``path`` in one go; returns the path of the closed ``.rrd`` file."""
    recorder = WalkRecorder(path, meshes, scene, certificate_text=certificate_text, app_id=app_id)
    try:
        for frame in frames:
            recorder.add_frame(frame)
        for plan in plans:
            recorder.add_plan(plan)
    finally:
        recorder.close()
    return recorder.path
