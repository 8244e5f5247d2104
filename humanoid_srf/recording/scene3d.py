"""The 3-D scene under ``world``: floor and robot meshes (static), body poses, balance points, support
polygon, MPC plans, pushes, and the invisible box the 3-D eye tracks.

Entities (timeline ``sim_time``):

* ``world`` -- static view coordinates (right-handed, z up); ``world/floor`` -- static flat box;
* ``world/robot/<body>/<mesh>`` -- static ``Mesh3D`` per visual mesh (its local pose baked into the
  vertices); ``world/robot/<body>`` -- the body pose, a ``Transform3D`` time series;
* ``world/com``, ``world/com_reference``, ``world/cop``, ``world/capture_point`` -- ``Points3D``;
  ``world/feet`` -- both measured soles, closed ``LineStrips3D`` turned by their measured yaws;
  ``world/support_polygon`` -- closed ``LineStrips3D``;
* ``world/plan/footsteps`` (support foot plus planned steps as rectangles), ``world/plan/com``,
  ``world/plan/cop`` -- ``LineStrips3D`` at the plan times;
* ``world/push`` -- ``Arrows3D``, the force on the pelvis while a push acts, labelled with its size:
  the arrow points at the pelvis and stops :data:`~humanoid_srf.recording.style.PUSH_ARROW_STANDOFF_M`
  short of it (outside the body), :data:`~humanoid_srf.recording.style.PUSH_ARROW_M_PER_N` long; an
  empty row when the push stops;
* ``world/follow_target`` -- ``Points3D``, two corners (radius 0, transparent) of a box of half size
  :data:`FOLLOW_HALF_EXTENT` around the smoothed CoM: the entity the 3-D eye tracks.  Rerun's eye
  follows a tracked entity's bounding-box centre and starts at 1.5 times its bounding radius from it,
  so this box sets both what the camera follows and how far from the robot it stays.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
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
from humanoid_srf.recording.geometry import (
    body_entity,
    entity_part,
    footprints_xy,
    quat_wxyz_to_xyzw,
    rgba8,
    rotation_matrix,
    vertex_normals,
    with_z,
)
from humanoid_srf.recording.style import (
    ARROW_RADIUS,
    COLORS,
    LINE_RADIUS,
    PUSH_ARROW_M_PER_N,
    PUSH_ARROW_STANDOFF_M,
    RADII,
)
from humanoid_srf.records import FrameRecord, MeshGeometry, PlanRecord, SceneConfig

FOLLOW_ENTITY = "world/follow_target"
#: Half size of the tracked box [m]: the eye starts 1.5 * |h| = 2.8 m from the robot.
FOLLOW_HALF_EXTENT = np.array([1.08, 1.08, 1.08])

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
            colors=[COLORS["floor"]],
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


# ---------------------------------------------------------------------------------------- time series


def send_body_poses(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """One ``Transform3D`` column per body over all frames."""
    index = time_index(frame_times(frames))
    positions = stacked(frames, "body_positions")  # (n, nb, 3)
    quats = quat_wxyz_to_xyzw(stacked(frames, "body_quats_wxyz"))  # (n, nb, 4)
    for j, body in enumerate(frames[0].body_names):
        rec.send_columns(
            body_entity(body),
            indexes=index,
            columns=rr.Transform3D.columns(translation=positions[:, j], quaternion=quats[:, j]),
        )


def _points_style(rec: rr.RecordingStream, path: str, name: str) -> None:
    rec.log(path, rr.Points3D.from_fields(radii=RADII[name], colors=COLORS[name]), static=True)


def send_points(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """CoM, reference CoM, measured CoP (frames that have one) and capture point."""
    index = time_index(frame_times(frames))
    for name in ("com", "com_reference", "capture_point"):
        _points_style(rec, f"world/{name}", name)
        rec.send_columns(
            f"world/{name}", indexes=index, columns=rr.Points3D.columns(positions=stacked(frames, name))
        )
    cop = sparse(frames, "cop_measured")
    if cop is not None:
        _points_style(rec, "world/cop", "cop")
        rec.send_columns(
            "world/cop", indexes=time_index(cop.times), columns=rr.Points3D.columns(positions=cop.values)
        )


def send_measured_soles(rec: rr.RecordingStream, frames: Sequence[FrameRecord], scene: SceneConfig) -> None:
    """Both measured soles of each frame as closed outlines at their height, turned by their measured
    yaws (two strips per frame, drawn like the planned footsteps)."""
    centers = np.stack([stacked(frames, "left_foot"), stacked(frames, "right_foot")], axis=1).reshape(-1, 3)
    yaws = np.array([(f.left_foot_yaw, f.right_foot_yaw) for f in frames]).reshape(-1)
    outlines = footprints_xy(centers[:, :2], yaws, scene.sole_length, scene.sole_width)
    heights = np.repeat(centers[:, 2], outlines.shape[1])[:, None]
    vertices = np.hstack([outlines.reshape(-1, 2), heights])
    rec.log("world/feet", rr.LineStrips3D.from_fields(radii=LINE_RADIUS, colors=COLORS["feet"]), static=True)
    rec.send_columns(
        "world/feet",
        indexes=time_index(frame_times(frames)),
        columns=rr.LineStrips3D.columns(
            strips=strips(vertices, np.full(len(centers), outlines.shape[1]), 3)
        ).partition(np.full(len(frames), 2)),
    )


def send_support_polygons(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """The support polygon of each frame as one closed strip."""
    rec.log(
        "world/support_polygon",
        rr.LineStrips3D.from_fields(radii=LINE_RADIUS, colors=COLORS["support_polygon"]),
        static=True,
    )
    vertices, lengths = closed_polygons([f.support_polygon for f in frames])
    rec.send_columns(
        "world/support_polygon",
        indexes=time_index(frame_times(frames)),
        columns=rr.LineStrips3D.columns(strips=strips(vertices, lengths, 3)).partition(
            np.ones(len(frames), dtype=int)
        ),
    )


def send_pushes(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """The push force as an arrow pointing at the pelvis in the frames where a push acts (nothing at
    all when no frame has one)."""
    force, point = sparse(frames, "push_force"), sparse(frames, "push_point")
    if force is None or point is None:
        return
    rows = active_rows(force.mask)
    vectors = force.values * PUSH_ARROW_M_PER_N
    norms = np.linalg.norm(force.values, axis=1, keepdims=True)
    tips = point.values - PUSH_ARROW_STANDOFF_M * force.values / np.where(norms > 0, norms, 1.0)
    rec.log("world/push", rr.Arrows3D.from_fields(radii=ARROW_RADIUS, colors=COLORS["push"]), static=True)
    rec.send_columns(
        "world/push",
        indexes=time_index(frame_times(frames)[rows]),
        columns=rr.Arrows3D.columns(
            vectors=vectors,
            origins=tips - vectors,
            labels=[f"{np.linalg.norm(f):.0f} N" for f in force.values],
        ).partition(force.mask[rows].astype(np.int64)),
    )


def send_follow_target(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """Two opposite corners of the box the 3-D eye tracks, around the smoothed CoM of each frame."""
    center = follow_track(frames)
    corners = np.stack([center - FOLLOW_HALF_EXTENT, center + FOLLOW_HALF_EXTENT], axis=1).reshape(-1, 3)
    rec.log(FOLLOW_ENTITY, rr.Points3D.from_fields(radii=0.0, colors=(0, 0, 0, 0)), static=True)
    rec.send_columns(
        FOLLOW_ENTITY,
        indexes=time_index(frame_times(frames)),
        columns=rr.Points3D.columns(positions=corners).partition(np.full(len(frames), 2)),
    )


def send_frames_3d(rec: rr.RecordingStream, frames: Sequence[FrameRecord], scene: SceneConfig) -> None:
    """Every per-frame time series of the 3-D scene (nothing when there are no frames)."""
    if not frames:
        return
    send_body_poses(rec, frames)
    send_points(rec, frames)
    send_measured_soles(rec, frames, scene)
    send_support_polygons(rec, frames)
    send_pushes(rec, frames)
    send_follow_target(rec, frames)


# ---------------------------------------------------------------------------------------------- plans


@dataclass(frozen=True)
class PlanRectangles:
    """The sole rectangles of a sequence of plans: each plan's support foot, then its planned steps.

    Attributes:
        corners: ``(K, 5, 2)`` closed rectangles on the floor [m], all plans one after the other.
        counts: ``(n_plans,)`` rectangles per plan.
        colors: ``(K, 4)`` RGBA bytes, support foot green, planned steps orange.
    """

    corners: np.ndarray
    counts: np.ndarray
    colors: np.ndarray


def plan_rectangles(plans: Sequence[PlanRecord], scene: SceneConfig) -> PlanRectangles:
    """The rectangles of every plan, computed at once."""
    centers = [np.vstack([p.support_foot, p.footsteps]) for p in plans]
    yaws = [
        np.r_[p.support_yaw, p.footstep_yaws if p.footstep_yaws is not None else np.zeros(len(p.footsteps))]
        for p in plans
    ]
    counts = np.array([len(c) for c in centers])
    corners = footprints_xy(
        np.concatenate(centers), np.concatenate(yaws), scene.sole_length, scene.sole_width
    )
    colors = np.tile(np.array(COLORS["footstep"], dtype=np.uint8), (len(corners), 1))
    colors[np.concatenate([[0], np.cumsum(counts)[:-1]])] = COLORS["support_foot"]
    return PlanRectangles(corners, counts, colors)


def send_plans(rec: rr.RecordingStream, plans: Sequence[PlanRecord], scene: SceneConfig) -> None:
    """Planned footsteps as rectangles and the predicted CoM / CoP curves, one row per plan."""
    if not plans:
        return
    index = time_index(np.array([p.time for p in plans]))
    rects = plan_rectangles(plans, scene)
    flat = rects.corners.reshape(-1, 2)
    rec.log("world/plan/footsteps", rr.LineStrips3D.from_fields(radii=LINE_RADIUS), static=True)
    rec.send_columns(
        "world/plan/footsteps",
        indexes=index,
        columns=rr.LineStrips3D.columns(
            strips=strips(with_z(flat, scene.floor_z), np.full(len(rects.corners), 5), 3), colors=rects.colors
        ).partition(rects.counts),
    )
    z = scene.floor_z
    curves = {
        "world/plan/com": [
            with_z(p.predicted_com, z if p.com_height is None else p.com_height) for p in plans
        ],
        "world/plan/cop": [with_z(p.predicted_cop, z) for p in plans],
    }
    ones = np.ones(len(plans), dtype=int)
    for (path, points), key in zip(curves.items(), ("plan_com", "plan_cop"), strict=True):
        column = strips(np.concatenate(points), np.array([len(c) for c in points]), 3)
        rec.log(path, rr.LineStrips3D.from_fields(radii=LINE_RADIUS, colors=COLORS[key]), static=True)
        rec.send_columns(path, indexes=index, columns=rr.LineStrips3D.columns(strips=column).partition(ones))
