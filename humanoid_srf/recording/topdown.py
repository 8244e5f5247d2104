"""The top view under ``topdown``: footsteps, support polygon, CoP / ZMP, CoM and DCM seen from above,
in 2-D coordinates ``(x, -y)`` [m] (a 2-D view's second axis points down: x to the right, the robot's
left up), drawn relative to the smoothed CoM so that the view frames the robot all along the walk.

Entities (timeline ``sim_time``):

* ``topdown/world`` -- ``Transform3D``: the translation that puts the smoothed CoM
  (:func:`~humanoid_srf.recording.columns.follow_track`) at the view's origin; everything below is
  logged in world coordinates and moves with it;
* ``topdown/world/grid`` -- static ``LineStrips2D``, 0.5 m floor grid (shows the motion);
* ``topdown/world/plan/footsteps`` -- the support foot (green) and the planned footsteps (orange) of
  each plan; ``topdown/world/plan/cop``, ``topdown/world/plan/com`` -- the predicted curves;
* ``topdown/world/feet`` -- both measured soles (wide grey outlines under the plan's thin ones, aligned
  with x: a frame records the sole centres, not their yaw); ``topdown/world/support_polygon`` -- closed
  strip;
* ``Points2D``: ``topdown/world/com``, ``topdown/world/dcm`` (measured capture point),
  ``topdown/world/dcm_reference``, ``topdown/world/cop`` (measured ZMP), ``topdown/world/zmp_reference``,
  ``topdown/world/zmp_desired``; an optional field absent from every frame logs no entity, absent from
  some frames logs an empty row there (the point disappears);
* ``topdown/world/push`` -- ``Arrows2D``, the horizontal push force while a push acts.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyarrow as pa
import rerun as rr

from humanoid_srf.recording.columns import (
    active_rows,
    closed_polygons,
    follow_track,
    frame_times,
    sparse,
    stacked,
    strips,
    time_index,
)
from humanoid_srf.recording.geometry import footprints_xy, topdown
from humanoid_srf.recording.scene3d import plan_rectangles
from humanoid_srf.recording.style import (
    ARROW_RADIUS,
    COLORS,
    LINE_RADIUS,
    PUSH_ARROW_M_PER_N,
    RADII,
    THIN_LINE_RADIUS,
    WIDE_LINE_RADIUS,
)
from humanoid_srf.records import FrameRecord, PlanRecord, SceneConfig

ORIGIN = "topdown"
FRAME = "topdown/world"
#: What the view shows around the smoothed CoM, in view coordinates [m]: 0.8 m behind to 1 m ahead
#: (the planned steps and the predicted CoP), 0.45 m to either side.
VISUAL_X_RANGE = (-0.8, 1.0)
VISUAL_Y_RANGE = (-0.45, 0.45)
GRID_SPACING = 0.5

#: Point entities of the top view: entity name -> (FrameRecord field, style key).
POINTS: dict[str, tuple[str, str]] = {
    "com": ("com", "com"),
    "dcm": ("capture_point", "capture_point"),
    "dcm_reference": ("dcm_reference", "dcm_reference"),
    "cop": ("cop_measured", "cop"),
    "zmp_reference": ("zmp_reference", "zmp_reference"),
    "zmp_desired": ("zmp_desired", "zmp_desired"),
}

# Draw order: grid, measured soles, planned footsteps, polygon, predicted curves, points on top.
_ORDER = {"grid": 0.0, "feet": 5.0, "plan": 10.0, "polygon": 15.0, "curves": 18.0, "points": 30.0}


def log_grid(rec: rr.RecordingStream, scene: SceneConfig) -> None:
    """A static floor grid every :data:`GRID_SPACING` over the floor, in the moving frame."""
    half = scene.floor_half_extent
    ticks = np.arange(-half, half + 1e-9, GRID_SPACING)
    lines = [[[t, -half], [t, half]] for t in ticks] + [[[-half, t], [half, t]] for t in ticks]
    rec.log(
        f"{FRAME}/grid",
        rr.LineStrips2D(
            np.array(lines), radii=THIN_LINE_RADIUS / 2, colors=COLORS["grid"], draw_order=_ORDER["grid"]
        ),
        static=True,
    )


def _send_strips(
    rec: rr.RecordingStream, path: str, times: np.ndarray, column: pa.Array, per_row: np.ndarray
) -> None:
    """``column`` (:func:`~humanoid_srf.recording.columns.strips`), ``per_row`` strips at each time."""
    rec.send_columns(
        path, indexes=time_index(times), columns=rr.LineStrips2D.columns(strips=column).partition(per_row)
    )


def _strip_style(rec: rr.RecordingStream, path: str, color: str, order: str, radius: float) -> None:
    rec.log(
        path,
        rr.LineStrips2D.from_fields(radii=radius, colors=COLORS[color], draw_order=_ORDER[order]),
        static=True,
    )


def send_frame_transform(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """The translation of ``topdown/world`` that keeps the smoothed CoM at the view's origin."""
    center = topdown(follow_track(frames)[:, :2])
    translation = np.column_stack([-center, np.zeros(len(frames))])
    rec.send_columns(
        FRAME,
        indexes=time_index(frame_times(frames)),
        columns=rr.Transform3D.columns(translation=translation),
    )


def send_feet_and_polygon(rec: rr.RecordingStream, frames: Sequence[FrameRecord], scene: SceneConfig) -> None:
    """Both measured soles (turned by their measured yaws) and the support polygon of each frame."""
    times, n = frame_times(frames), len(frames)
    centers = np.stack([stacked(frames, "left_foot"), stacked(frames, "right_foot")], axis=1)[:, :, :2]
    yaws = np.array([(f.left_foot_yaw, f.right_foot_yaw) for f in frames]).reshape(-1)
    soles = footprints_xy(centers.reshape(-1, 2), yaws, scene.sole_length, scene.sole_width)
    _strip_style(rec, f"{FRAME}/feet", "measured_feet", "feet", WIDE_LINE_RADIUS)
    column = strips(soles.reshape(-1, 2), np.full(2 * n, 5), 2, from_above=True)
    _send_strips(rec, f"{FRAME}/feet", times, column, np.full(n, 2))
    vertices, lengths = closed_polygons([f.support_polygon for f in frames])
    _strip_style(rec, f"{FRAME}/support_polygon", "support_polygon", "polygon", LINE_RADIUS)
    column = strips(vertices, lengths, 2, from_above=True)
    _send_strips(rec, f"{FRAME}/support_polygon", times, column, np.ones(n, dtype=np.int64))


def send_points(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """CoM, DCM and ZMP points, measured and references (each only if some frame has it)."""
    times = frame_times(frames)
    for name, (field, style) in POINTS.items():
        column = sparse(frames, field)
        if column is None:
            continue
        path = f"{FRAME}/{name}"
        rec.log(
            path,
            rr.Points2D.from_fields(radii=RADII[style], colors=COLORS[style], draw_order=_ORDER["points"]),
            static=True,
        )
        rec.send_columns(
            path,
            indexes=time_index(times),
            columns=rr.Points2D.columns(positions=topdown(column.values[:, :2])).partition(column.lengths()),
        )


def send_pushes(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """The horizontal push force as an arrow ending at the pelvis while a push acts."""
    force, point = sparse(frames, "push_force"), sparse(frames, "push_point")
    if force is None or point is None:
        return
    rows = active_rows(force.mask)
    vectors = topdown(force.values[:, :2] * PUSH_ARROW_M_PER_N)
    path = f"{FRAME}/push"
    rec.log(
        path,
        rr.Arrows2D.from_fields(radii=ARROW_RADIUS, colors=COLORS["push"], draw_order=_ORDER["points"]),
        static=True,
    )
    rec.send_columns(
        path,
        indexes=time_index(frame_times(frames)[rows]),
        columns=rr.Arrows2D.columns(
            vectors=vectors, origins=topdown(point.values[:, :2]) - vectors
        ).partition(force.mask[rows].astype(np.int64)),
    )


def send_frames_topdown(rec: rr.RecordingStream, frames: Sequence[FrameRecord], scene: SceneConfig) -> None:
    """Every per-frame time series of the top view (nothing when there are no frames)."""
    if not frames:
        return
    send_frame_transform(rec, frames)
    send_feet_and_polygon(rec, frames, scene)
    send_points(rec, frames)
    send_pushes(rec, frames)


def send_plans_topdown(rec: rr.RecordingStream, plans: Sequence[PlanRecord], scene: SceneConfig) -> None:
    """The footsteps and predicted CoM / CoP of each plan, seen from above."""
    if not plans:
        return
    times = np.array([p.time for p in plans])
    rects = plan_rectangles(plans, scene)
    path = f"{FRAME}/plan/footsteps"
    rec.log(path, rr.LineStrips2D.from_fields(radii=LINE_RADIUS, draw_order=_ORDER["plan"]), static=True)
    column = strips(rects.corners.reshape(-1, 2), np.full(len(rects.corners), 5), 2, from_above=True)
    rec.send_columns(
        path,
        indexes=time_index(times),
        columns=rr.LineStrips2D.columns(strips=column, colors=rects.colors).partition(rects.counts),
    )
    ones = np.ones(len(plans), dtype=np.int64)
    for name, field, color in (("cop", "predicted_cop", "plan_cop"), ("com", "predicted_com", "plan_com")):
        path = f"{FRAME}/plan/{name}"
        curves = [getattr(p, field) for p in plans]
        column = strips(np.concatenate(curves), np.array([len(c) for c in curves]), 2, from_above=True)
        _strip_style(rec, path, color, "curves", THIN_LINE_RADIUS)
        _send_strips(rec, path, times, column, ones)
