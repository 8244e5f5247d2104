"""Turn walking records into a headless Rerun ``.rrd`` file (Rerun 0.41).

Layout of the recording (timeline ``sim_time``, a duration in seconds):

* ``world`` -- static view coordinates (right-handed, z up); ``world/floor`` -- static flat box;
* ``world/robot/<body>/<mesh>`` -- static ``Mesh3D`` per visual mesh (its local pose baked into the
  vertices); ``world/robot/<body>`` -- the body pose, a ``Transform3D`` time series;
* ``world/com``, ``world/com_reference``, ``world/cop``, ``world/capture_point``, ``world/feet`` --
  ``Points3D`` time series; ``world/support_polygon`` -- closed ``LineStrips3D``;
* ``world/plan/footsteps`` (support foot plus planned steps as rectangles), ``world/plan/com``,
  ``world/plan/cop`` -- ``LineStrips3D`` at the plan times;
* ``plots/velocity/{command_x,actual_x,command_y,actual_y}``, ``plots/cop/{x,x_min,x_max,y,y_min,y_max}``,
  ``plots/timing/{mpc_ms,ik_ms}`` -- ``Scalars``;
* ``certificate`` -- static markdown ``TextDocument``;
* a default blueprint (3-D view of ``world``, one time-series view per plot group, the certificate).

:class:`WalkRecorder` only buffers records while the simulation runs (``add_frame`` costs a list append
and a name check) and writes every time series with one ``send_columns`` call per entity at
:meth:`WalkRecorder.close`.  This module knows nothing about the controller: it imports only numpy,
rerun and the record dataclasses.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from humanoid_srf.records import FrameRecord, MeshGeometry, PlanRecord, SceneConfig

TIMELINE = "sim_time"

# Colours (RGBA, 0-255) and point radii [m].
_COLORS: dict[str, tuple[int, int, int, int]] = {
    "com": (230, 60, 40, 255),
    "com_reference": (240, 170, 30, 255),
    "cop": (40, 110, 230, 255),
    "capture_point": (170, 60, 200, 255),
    "feet": (40, 40, 40, 255),
    "support_polygon": (30, 160, 80, 255),
    "support_foot": (30, 160, 80, 255),
    "footstep": (240, 140, 20, 255),
    "plan_com": (230, 60, 40, 255),
    "plan_cop": (40, 110, 230, 255),
    "floor": (200, 200, 205, 255),
}
_RADII: dict[str, float] = {
    "com": 0.025,
    "com_reference": 0.02,
    "cop": 0.02,
    "capture_point": 0.02,
    "feet": 0.012,
}
_LINE_RADIUS = 0.004

# Time-series entities: path -> (display name, colour).
_SERIES: dict[str, tuple[str, tuple[int, int, int, int]]] = {
    "plots/velocity/command_x": ("command vx", (120, 120, 120, 255)),
    "plots/velocity/actual_x": ("CoM vx", (230, 60, 40, 255)),
    "plots/velocity/command_y": ("command vy", (170, 170, 170, 255)),
    "plots/velocity/actual_y": ("CoM vy", (40, 110, 230, 255)),
    "plots/cop/x": ("CoP x", (230, 60, 40, 255)),
    "plots/cop/x_min": ("x min", (240, 160, 150, 255)),
    "plots/cop/x_max": ("x max", (240, 160, 150, 255)),
    "plots/cop/y": ("CoP y", (40, 110, 230, 255)),
    "plots/cop/y_min": ("y min", (150, 180, 240, 255)),
    "plots/cop/y_max": ("y max", (150, 180, 240, 255)),
    "plots/timing/mpc_ms": ("MPC [ms]", (230, 60, 40, 255)),
    "plots/timing/ik_ms": ("IK [ms]", (40, 110, 230, 255)),
}


# --------------------------------------------------------------------------------------------- helpers


def entity_part(name: str) -> str:
    """A body or mesh name as one safe entity-path part (anything but ``[A-Za-z0-9_.-]`` becomes ``_``)."""
    part = re.sub(r"[^A-Za-z0-9_.\-]", "_", name)
    return part or "_"


def body_entity(body: str) -> str:
    """Entity path of a body frame."""
    return f"world/robot/{entity_part(body)}"


def quat_wxyz_to_xyzw(quats: np.ndarray) -> np.ndarray:
    """Reorder scalar-first quaternions ``(..., 4)`` to Rerun's scalar-last order."""
    return np.ascontiguousarray(np.roll(quats, -1, axis=-1))


def rotation_matrix(quat_wxyz: np.ndarray) -> np.ndarray:
    """3x3 rotation matrix of a (normalised) scalar-first quaternion."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float) / np.linalg.norm(quat_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals of a triangle mesh (zero for unreferenced vertices)."""
    v = vertices.astype(np.float64)
    tri = v[faces]
    face_normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normals = np.zeros_like(v)
    for corner in range(3):
        np.add.at(normals, faces[:, corner], face_normals)
    norms = np.linalg.norm(normals, axis=1, keepdims=True)
    return (normals / np.where(norms > 0, norms, 1.0)).astype(np.float32)


def rgba8(rgba: np.ndarray) -> np.ndarray:
    """Colour in ``[0, 1]`` floats to 0-255 bytes."""
    return np.clip(np.round(np.asarray(rgba) * 255.0), 0, 255).astype(np.uint8)


def footprint(center_xy: np.ndarray, yaw: float, length: float, width: float, z: float) -> np.ndarray:
    """Closed rectangle ``(5, 3)``: a ``length x width`` sole centred at ``center_xy``, turned by ``yaw``."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]], dtype=float) * [length / 2, width / 2]
    c, s = np.cos(yaw), np.sin(yaw)
    xy = half @ np.array([[c, s], [-s, c]]) + np.asarray(center_xy, dtype=float)
    return np.column_stack([xy, np.full(5, z)])


def closed_strip(vertices: np.ndarray) -> np.ndarray:
    """A polygon's vertices with the first repeated at the end (an empty polygon stays empty)."""
    return np.vstack([vertices, vertices[:1]]) if len(vertices) else vertices


def _with_z(xy: np.ndarray, z: float) -> np.ndarray:
    """Horizontal points ``(n, 2)`` lifted to height ``z``."""
    return np.column_stack([xy, np.full(len(xy), z)])


def default_blueprint() -> rrb.Blueprint:
    """The layout the file opens on: 3-D scene left; velocity, CoP, timing plots and certificate right."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="Walk"),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="plots/velocity", name="Velocity [m/s]"),
                rrb.TimeSeriesView(origin="plots/cop", name="CoP and bounds [m]"),
                rrb.TimeSeriesView(origin="plots/timing", name="Computation [ms]"),
                rrb.TextDocumentView(origin="certificate", name="Certificate"),
                row_shares=[1, 1, 1, 1],
            ),
            column_shares=[3, 2],
        ),
    )


# ------------------------------------------------------------------------------------------ static data


def log_floor(rec: rr.RecordingStream, scene: SceneConfig) -> None:
    """World axes (right-handed, z up) and a static flat box whose top face is the floor surface."""
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    thickness = 0.01
    rec.log(
        "world/floor",
        rr.Boxes3D(
            half_sizes=[[scene.floor_half_extent, scene.floor_half_extent, thickness / 2]],
            centers=[[0.0, 0.0, scene.floor_z - thickness / 2 - 1e-3]],
            colors=[_COLORS["floor"]],
            fill_mode="solid",
        ),
        static=True,
    )


def log_meshes(rec: rr.RecordingStream, meshes: Sequence[MeshGeometry]) -> None:
    """Each mesh once, static, under its body, with its local pose baked into the vertices."""
    seen: set[str] = set()
    for mesh in meshes:
        path = f"{body_entity(mesh.body)}/{entity_part(mesh.name)}"
        if path in seen:
            raise ValueError(f"two meshes map to the entity {path!r}: mesh names must be unique per body")
        seen.add(path)
        vertices = mesh.vertices @ rotation_matrix(mesh.local_quat_wxyz).T.astype(np.float32)
        vertices = (vertices + mesh.local_position.astype(np.float32)).astype(np.float32)
        rec.log(
            path,
            rr.Mesh3D(
                vertex_positions=vertices,
                triangle_indices=mesh.faces,
                vertex_normals=vertex_normals(vertices, mesh.faces),
                albedo_factor=rgba8(mesh.rgba),
            ),
            static=True,
        )


def log_styles(rec: rr.RecordingStream) -> None:
    """Static colours / radii of the points and lines, and names / colours of the time series."""
    for name, radius in _RADII.items():
        rec.log(f"world/{name}", rr.Points3D.from_fields(radii=radius, colors=_COLORS[name]), static=True)
    rec.log(
        "world/support_polygon",
        rr.LineStrips3D.from_fields(radii=_LINE_RADIUS, colors=_COLORS["support_polygon"]),
        static=True,
    )
    for path, key in (("world/plan/com", "plan_com"), ("world/plan/cop", "plan_cop")):
        rec.log(path, rr.LineStrips3D.from_fields(radii=_LINE_RADIUS, colors=_COLORS[key]), static=True)
    rec.log("world/plan/footsteps", rr.LineStrips3D.from_fields(radii=_LINE_RADIUS), static=True)
    for path, (label, color) in _SERIES.items():
        rec.log(path, rr.SeriesLines(names=label, colors=color), static=True)


def log_certificate(rec: rr.RecordingStream, text: str) -> None:
    """The certificate summary as a static markdown document."""
    rec.log(
        "certificate",
        rr.TextDocument(text or "(no certificate)", media_type=rr.MediaType.MARKDOWN),
        static=True,
    )


# ---------------------------------------------------------------------------------------- time series


def _time(times: np.ndarray) -> list[rr.TimeColumn]:
    """The ``sim_time`` index column for ``times`` [s]."""
    return [rr.TimeColumn(TIMELINE, duration=times)]


def send_body_poses(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """One ``Transform3D`` column per body over all frames."""
    times = np.array([f.time for f in frames])
    positions = np.stack([f.body_positions for f in frames])  # (n, nb, 3)
    quats = quat_wxyz_to_xyzw(np.stack([f.body_quats_wxyz for f in frames]))  # (n, nb, 4)
    for j, body in enumerate(frames[0].body_names):
        rec.send_columns(
            body_entity(body),
            indexes=_time(times),
            columns=rr.Transform3D.columns(translation=positions[:, j], quaternion=quats[:, j]),
        )


def send_points(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """CoM, reference CoM, measured CoP (frames that have one), capture point and both feet."""
    times = np.array([f.time for f in frames])
    for name in ("com", "com_reference", "capture_point"):
        positions = np.stack([getattr(f, name) for f in frames])
        rec.send_columns(
            f"world/{name}", indexes=_time(times), columns=rr.Points3D.columns(positions=positions)
        )
    with_cop = [f for f in frames if f.cop_measured is not None]
    if with_cop:
        rec.send_columns(
            "world/cop",
            indexes=_time(np.array([f.time for f in with_cop])),
            columns=rr.Points3D.columns(positions=np.stack([f.cop_measured for f in with_cop])),
        )
    feet = np.stack([np.stack([f.left_foot, f.right_foot]) for f in frames]).reshape(-1, 3)
    rec.send_columns(
        "world/feet",
        indexes=_time(times),
        columns=rr.Points3D.columns(positions=feet).partition(np.full(len(frames), 2)),
    )


def send_support_polygons(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """The support polygon of each frame as one closed strip."""
    strips = [closed_strip(f.support_polygon) for f in frames]
    rec.send_columns(
        "world/support_polygon",
        indexes=_time(np.array([f.time for f in frames])),
        columns=rr.LineStrips3D.columns(strips=strips).partition(np.ones(len(frames), dtype=int)),
    )


def _scalar_series(frames: Sequence[FrameRecord]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every plotted series as ``path -> (times, values)``."""
    times = np.array([f.time for f in frames])
    velocity = np.stack([f.com_velocity for f in frames])
    command = np.stack([f.velocity_command for f in frames])
    bounds = np.stack([f.cop_bounds for f in frames])  # (n, 2, 2)
    series = {
        "plots/velocity/command_x": (times, command[:, 0]),
        "plots/velocity/actual_x": (times, velocity[:, 0]),
        "plots/velocity/command_y": (times, command[:, 1]),
        "plots/velocity/actual_y": (times, velocity[:, 1]),
        "plots/cop/x_min": (times, bounds[:, 0, 0]),
        "plots/cop/x_max": (times, bounds[:, 0, 1]),
        "plots/cop/y_min": (times, bounds[:, 1, 0]),
        "plots/cop/y_max": (times, bounds[:, 1, 1]),
        "plots/timing/mpc_ms": (times, np.array([f.mpc_ms for f in frames])),
        "plots/timing/ik_ms": (times, np.array([f.ik_ms for f in frames])),
    }
    with_cop = [f for f in frames if f.cop_measured is not None]
    if with_cop:
        cop_times = np.array([f.time for f in with_cop])
        cop = np.stack([f.cop_measured for f in with_cop])
        series["plots/cop/x"] = (cop_times, cop[:, 0])
        series["plots/cop/y"] = (cop_times, cop[:, 1])
    return series


def send_scalars(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """Velocity, CoP-with-bounds and timing plots."""
    for path, (times, values) in _scalar_series(frames).items():
        rec.send_columns(path, indexes=_time(times), columns=rr.Scalars.columns(scalars=values))


def send_frames(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """All per-frame time series (nothing when there are no frames)."""
    if not frames:
        return
    send_body_poses(rec, frames)
    send_points(rec, frames)
    send_support_polygons(rec, frames)
    send_scalars(rec, frames)


def _plan_footprints(plan: PlanRecord, scene: SceneConfig) -> list[np.ndarray]:
    """Support foot rectangle first, then one rectangle per planned footstep."""
    yaws = plan.footstep_yaws if plan.footstep_yaws is not None else np.zeros(len(plan.footsteps))
    rects = [
        footprint(plan.support_foot, plan.support_yaw, scene.sole_length, scene.sole_width, scene.floor_z)
    ]
    rects += [
        footprint(step, yaw, scene.sole_length, scene.sole_width, scene.floor_z)
        for step, yaw in zip(plan.footsteps, yaws, strict=True)
    ]
    return rects


def send_plans(rec: rr.RecordingStream, plans: Sequence[PlanRecord], scene: SceneConfig) -> None:
    """Planned footsteps as rectangles and the predicted CoM / CoP curves, one row per plan."""
    if not plans:
        return
    index = _time(np.array([p.time for p in plans]))
    rects = [_plan_footprints(p, scene) for p in plans]
    colors = [[_COLORS["support_foot"]] + [_COLORS["footstep"]] * (len(r) - 1) for r in rects]
    lengths = np.array([len(r) for r in rects])
    rec.send_columns(
        "world/plan/footsteps",
        indexes=index,
        columns=rr.LineStrips3D.columns(
            strips=[s for r in rects for s in r],
            colors=np.array([c for cs in colors for c in cs], dtype=np.uint8),
        ).partition(lengths),
    )
    z = scene.floor_z
    com = [_with_z(p.predicted_com, z if p.com_height is None else p.com_height) for p in plans]
    cop = [_with_z(p.predicted_cop, z) for p in plans]
    ones = np.ones(len(plans), dtype=int)
    rec.send_columns(
        "world/plan/com", indexes=index, columns=rr.LineStrips3D.columns(strips=com).partition(ones)
    )
    rec.send_columns(
        "world/plan/cop", indexes=index, columns=rr.LineStrips3D.columns(strips=cop).partition(ones)
    )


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
        self._rec.save(self.path, default_blueprint=default_blueprint())
        log_floor(self._rec, scene)
        log_meshes(self._rec, meshes)
        log_styles(self._rec)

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
                send_frames(self._rec, self._frames)
                send_plans(self._rec, self._plans, self.scene)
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
