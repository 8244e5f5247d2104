"""Support-polygon geometry of the walking loop (pure functions of sole centres, world frame).

The loop calls these at every control tick, so the distances work on whole polygons, or batches of
them, at once (no Python loop over vertices or edges) while computing each number exactly as the
one-edge-at-a-time formulas do: every per-edge dot product is the same BLAS ``dot`` (``np.vecdot``, a
batched ``@``) on the same operands, so the results are the same to the last bit
(``tests/test_geometry.py`` checks this against the scalar formulas on random polygons).  The clamp of
one point into one small polygon, where numpy's per-call cost is most of the time, runs on Python
floats instead (:func:`clamp_to_polygon`).
"""

from __future__ import annotations

import functools
import math

import numpy as np


@functools.lru_cache(maxsize=8)
def _corners(half_length: float, half_width: float) -> np.ndarray:
    """Corners (4, 2) of an unturned sole centred at the origin, counter-clockwise (read-only)."""
    corners = np.array([[half_length, half_width], [-half_length, half_width], [-half_length, -half_width]])
    corners = np.vstack([corners, [half_length, -half_width]])
    corners.flags.writeable = False
    return corners


def sole_axes(yaw: float) -> np.ndarray:
    """The axes (2, 2) of a sole turned by ``yaw`` [rad], as rows in the world: ``u`` along the foot and
    ``v`` to its left, ``[[cos, sin], [-sin, cos]]``.  Read-only and shared: the last few yaws are kept
    (the loop asks for each sole's axes several times per tick: its rectangle, its torques, the
    wrench distribution)."""
    return _sole_axes(float(yaw), math.copysign(1.0, yaw))


@functools.lru_cache(maxsize=8)
def _sole_axes(yaw: float, sign: float) -> np.ndarray:
    """:func:`sole_axes` (``sign``: of ``yaw``, so that -0.0 and 0.0, equal as keys, are kept apart)."""
    c, s = np.cos(yaw), np.sin(yaw)
    axes = np.array([[c, s], [-s, c]])
    axes.flags.writeable = False
    return axes


def sole_rectangle(centre: np.ndarray, half_length: float, half_width: float, yaw: float = 0.0) -> np.ndarray:
    """Corners (4, 2), counter-clockwise, of a sole centred at ``centre`` and turned by ``yaw`` [rad]
    (aligned with x for ``yaw == 0``, exactly)."""
    corners = _corners(half_length, half_width)
    if yaw != 0.0:
        corners = corners @ sole_axes(yaw)
    return np.asarray(centre, dtype=float)[:2] + corners


def _next_vertices(polygon: np.ndarray) -> np.ndarray:
    """The vertices one step on (``np.roll(polygon, -1, axis=-2)``) of a polygon (k, 2) or a batch of
    them (B, k, 2): edge ``i`` runs from vertex ``i`` to row ``i`` of this."""
    return np.concatenate((polygon[..., 1:, :], polygon[..., :1, :]), axis=-2)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (counter-clockwise, no repeated vertex) of 2-D points, by Andrew's monotone chain
    (on Python floats: the same IEEE arithmetic as on numpy scalars, several times faster)."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float).tolist()))
    if len(pts) <= 2:
        return np.array(pts)
    return np.array(_chain(pts)[:-1] + _chain(pts[::-1])[:-1])


def _chain(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """One half of Andrew's monotone chain over sorted ``points``: a point is dropped while the last two
    kept and it do not turn counter-clockwise, ``(a - o) x (p - o) <= 0`` (the cross product written
    out: this loop runs for every vertex of every support polygon)."""
    out: list[tuple[float, float]] = []
    for p in points:
        px, py = p
        while len(out) >= 2:
            (ox, oy), (ax, ay) = out[-2], out[-1]
            if not (ax - ox) * (py - oy) - (ay - oy) * (px - ox) <= 0:
                break
            out.pop()
        out.append(p)
    return out


def support_polygon(
    centres: list[np.ndarray], half_length: float, half_width: float, yaws: list[float] | None = None
) -> np.ndarray:
    """Convex hull (counter-clockwise) of the soles in contact, given their centres (and yaws [rad])."""
    if not centres:
        raise ValueError("no sole in contact")
    yaws = [0.0] * len(centres) if yaws is None else yaws
    rectangles = [sole_rectangle(c, half_length, half_width, y) for c, y in zip(centres, yaws, strict=True)]
    return convex_hull(np.vstack(rectangles))


#: ``_outward`` multiplies the swapped edge by this: exact, the same as ``(e_y, -e_x)`` built by parts.
_FLIP = np.array([1.0, -1.0])
_FLIP.flags.writeable = False


def _outward(edges: np.ndarray) -> np.ndarray:
    """The outward normals ``(e_y, -e_x)`` (not unit) of the edges ``e`` (..., 2) of counter-clockwise
    polygons (``np.stack([e[..., 1], -e[..., 0]], axis=-1)``, in one product by +-1)."""
    return edges[..., ::-1] * _FLIP


def _separated(polygons: np.ndarray, others: np.ndarray) -> np.ndarray:
    """For each batch item (B,), whether an edge normal of ``polygons[i]`` (convex, counter-clockwise,
    (B, k, 2)) separates it strictly from ``others[i]`` (B, m, 2): all their vertices lie ahead of
    that edge (the separating axis theorem)."""
    normals = _outward(_next_vertices(polygons) - polygons)
    # (other - p_i) @ n_i for every vertex p_i: one (m, 2) @ (2,) product per edge, as a batch.
    ahead = (others[:, None, :, :] - polygons[:, :, None, :]) @ normals[..., None]
    return (ahead[..., 0] > 0.0).all(axis=2).any(axis=1)


def _nearest_vertex_segment(points: np.ndarray, polygons: np.ndarray) -> np.ndarray:
    """For each batch item (B,), the smallest distance from one of ``points[i]`` (B, k, 2) to an edge
    (segment) of ``polygons[i]`` (B, m, 2): ``|p - (s0 + t d)|`` with ``t = clip((p - s0) . d /
    (d . d), 0, 1)``, ``d = s1 - s0``."""
    starts = polygons[:, None, :, :]
    d = _next_vertices(polygons) - polygons
    rel = points[:, :, None, :] - starts
    with np.errstate(invalid="ignore", divide="ignore"):  # a point-like edge: 0 / 0, as one pair would
        t = (np.vecdot(rel, d[:, None, :, :]) / np.vecdot(d, d)[:, None, :]).clip(0.0, 1.0)
    gap = points[:, :, None, :] - (starts + t[..., None] * d[:, None, :, :])
    return np.sqrt(np.vecdot(gap, gap)).min(axis=(1, 2))


def polygon_distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances (B,) [m] between the convex polygons (counter-clockwise vertices) ``a[i]`` (B, k, 2)
    and ``b[i]`` (B, m, 2); 0 where they overlap (:func:`polygon_distance` of each pair, to the bit).

    Separated convex polygons are closest at a vertex of one and an edge of the other, and they overlap
    exactly when no edge normal of either separates them (the separating axis theorem)."""
    if a.shape == b.shape:  # both directions as one batch (two soles)
        polygons, others = np.concatenate((a, b)), np.concatenate((b, a))
        separated, nearest = _separated(polygons, others), _nearest_vertex_segment(polygons, others)
        separated, nearest = separated[: len(a)] | separated[len(a) :], nearest.reshape(2, -1).min(axis=0)
    else:
        separated = _separated(a, b) | _separated(b, a)
        nearest = np.minimum(_nearest_vertex_segment(a, b), _nearest_vertex_segment(b, a))
    return np.where(separated, nearest, 0.0)


def polygon_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance [m] between two convex polygons (counter-clockwise vertices); 0 when they overlap
    (:func:`polygon_distances`)."""
    return float(polygon_distances(a[None], b[None])[0])


def outside_distances(points: np.ndarray, polygons: np.ndarray) -> np.ndarray:
    """For each batch item (B,), how far ``points[i]`` (B, 2) lies outside the convex polygon
    ``polygons[i]`` (B, k, 2) [m]; 0 inside (:func:`outside_distance` of each, to the bit)."""
    edges = _next_vertices(polygons) - polygons
    normals = _outward(edges) / np.sqrt(np.vecdot(edges, edges))[..., None]
    return np.maximum(np.vecdot(normals, points[:, None, :] - polygons).max(axis=1), 0.0)


def outside_distance(point: np.ndarray, polygon: np.ndarray) -> float:
    """How far ``point`` lies outside the convex polygon (counter-clockwise vertices) [m]; 0 inside:
    the largest signed distance of ``point`` to an edge line, ``n_i . (point - a_i)`` with ``n_i`` the
    unit outward normal of edge ``i``."""
    point = np.asarray(point, dtype=float)[:2]
    return float(outside_distances(point[None], polygon[None])[0])


def clamp_to_polygon(point: np.ndarray, polygon: np.ndarray, margin: float) -> np.ndarray:
    """``point`` moved into the convex polygon (counter-clockwise (k, 2)) shrunk by ``margin``: the
    closest point of that region when outside (by alternating projections on the violated edges),
    ``point`` itself when inside.  A polygon too small for the margin shrinks to its centroid.

    On Python floats (the stabilizer clamps twice per control tick, into polygons of 4 to 8 vertices,
    where numpy's per-call cost is most of the time): the centroid summed vertex by vertex, each edge's
    unit outward normal ``(e_y, -e_x) / |e|`` and offset ``n . a - margin``, the violations ``n . p -
    offset`` written out (the same numbers as the array expressions, to the last bit or the last one;
    ``tests/test_geometry.py``)."""
    vertices = np.asarray(polygon, dtype=float).tolist()
    px, py = (float(v) for v in np.asarray(point, dtype=float)[:2])
    count = len(vertices)
    cx, cy = vertices[0]
    for x, y in vertices[1:]:
        cx, cy = cx + x, cy + y
    cx, cy = cx / count, cy / count
    edges = []  # (n_x, n_y, offset) of each edge
    for (x, y), (x_next, y_next) in zip(vertices, vertices[1:] + vertices[:1], strict=True):
        ex, ey = x_next - x, y_next - y
        length = math.sqrt(ex * ex + ey * ey)
        nx, ny = ey / length, -ex / length
        edges.append((nx, ny, nx * x + ny * y - margin))
    if margin == 0.0 and all(nx * px + ny * py - offset <= 0.0 for nx, ny, offset in edges):
        return np.array([px, py])
    if any(nx * cx + ny * cy > offset for nx, ny, offset in edges):
        return np.array([cx, cy])
    for _ in range(20):
        excess, worst = -math.inf, edges[0]  # the most violated edge, the first of equals
        for edge in edges:
            violation = edge[0] * px + edge[1] * py - edge[2]
            if violation > excess:
                excess, worst = violation, edge
        if excess <= 1e-12:
            break
        px, py = px - excess * worst[0], py - excess * worst[1]
    return np.array([px, py])
