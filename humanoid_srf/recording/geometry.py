"""Numpy geometry the recorder draws with: entity names, quaternions, mesh normals, sole rectangles,
the top-down mapping and the smoothed track the views follow.  No Rerun here."""

from __future__ import annotations

import re

import numpy as np

from humanoid_srf.tolerances import TIME_TOL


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


def footprints_xy(centers: np.ndarray, yaws: np.ndarray, length: float, width: float) -> np.ndarray:
    """Closed sole rectangles ``(n, 5, 2)``: ``length x width`` centred at ``centers`` ``(n, 2)``, turned
    by ``yaws`` ``(n,)`` [rad] (first corner repeated at the end)."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]], dtype=float) * [length / 2, width / 2]
    c, s = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
    x = c * half[:, 0] - s * half[:, 1]
    y = s * half[:, 0] + c * half[:, 1]
    return np.stack([x, y], axis=-1) + np.asarray(centers, dtype=float)[:, None, :]


def footprint(center_xy: np.ndarray, yaw: float, length: float, width: float, z: float) -> np.ndarray:
    """Closed rectangle ``(5, 3)``: a ``length x width`` sole centred at ``center_xy``, turned by ``yaw``."""
    xy = footprints_xy(np.reshape(center_xy, (1, 2)), np.array([yaw]), length, width)[0]
    return np.column_stack([xy, np.full(5, z)])


def closed_strip(vertices: np.ndarray) -> np.ndarray:
    """A polygon's vertices with the first repeated at the end (an empty polygon stays empty)."""
    return np.vstack([vertices, vertices[:1]]) if len(vertices) else vertices


def with_z(xy: np.ndarray, z: float) -> np.ndarray:
    """Horizontal points ``(n, 2)`` lifted to height ``z``."""
    return np.column_stack([xy, np.full(len(xy), z)])


def topdown(xy: np.ndarray) -> np.ndarray:
    """World ``(..., 2+)`` points seen from above in a 2-D view, whose second axis points down: ``(x, -y)``
    (x to the right, the robot's left up)."""
    xy = np.asarray(xy, dtype=float)
    return np.stack([xy[..., 0], -xy[..., 1]], axis=-1)


def moving_average(times: np.ndarray, values: np.ndarray, window: float) -> np.ndarray:
    """Centred moving average of ``values`` ``(n, d)`` sampled at increasing ``times`` ``(n,)`` [s]: the
    mean over the samples within ``window / 2`` of each time, as many on each side (so a straight line
    is kept, up to the ends, where the window shrinks)."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return values
    half = window / 2 + TIME_TOL  # samples exactly half a window away count on both sides
    index = np.arange(len(values))
    lo = np.searchsorted(times, times - half, side="left")
    hi = np.searchsorted(times, times + half, side="right") - 1
    reach = np.minimum(index - lo, hi - index)
    sums = np.vstack([np.zeros((1, values.shape[1])), np.cumsum(values, axis=0)])
    return (sums[index + reach + 1] - sums[index - reach]) / (2 * reach + 1)[:, None]
