"""Support-polygon geometry of the walking loop (pure functions of sole centres, world frame)."""

from __future__ import annotations

import numpy as np


def sole_rectangle(centre: np.ndarray, half_length: float, half_width: float, yaw: float = 0.0) -> np.ndarray:
    """Corners (4, 2), counter-clockwise, of a sole centred at ``centre`` and turned by ``yaw`` [rad]
    (aligned with x for ``yaw == 0``, exactly)."""
    corners = np.array([[half_length, half_width], [-half_length, half_width], [-half_length, -half_width]])
    corners = np.vstack([corners, [half_length, -half_width]])
    if yaw != 0.0:
        c, s = np.cos(yaw), np.sin(yaw)
        corners = corners @ np.array([[c, s], [-s, c]])
    return np.asarray(centre, dtype=float)[:2] + corners


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (counter-clockwise, no repeated vertex) of 2-D points, by Andrew's monotone chain."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))
    if len(pts) <= 2:
        return np.array(pts)

    def turn(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        """z of (a - o) x (b - o): > 0 for a counter-clockwise turn."""
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def chain(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and turn(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = chain(pts), chain(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def support_polygon(
    centres: list[np.ndarray], half_length: float, half_width: float, yaws: list[float] | None = None
) -> np.ndarray:
    """Convex hull (counter-clockwise) of the soles in contact, given their centres (and yaws [rad])."""
    if not centres:
        raise ValueError("no sole in contact")
    yaws = [0.0] * len(centres) if yaws is None else yaws
    rectangles = [sole_rectangle(c, half_length, half_width, y) for c, y in zip(centres, yaws, strict=True)]
    return convex_hull(np.vstack(rectangles))


def polygon_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance [m] between two convex polygons (counter-clockwise vertices); 0 when they overlap.

    Separated convex polygons are closest at a vertex of one and an edge of the other, and they overlap
    exactly when no edge normal of either separates them (the separating axis theorem)."""

    def separated() -> bool:
        for poly, other in ((a, b), (b, a)):
            edges = np.roll(poly, -1, axis=0) - poly
            normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
            for n, p in zip(normals, poly, strict=True):
                if np.all((other - p) @ n > 0.0):
                    return True
        return False

    if not separated():
        return 0.0

    def point_segment(p: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> float:
        d = s1 - s0
        t = float(np.clip((p - s0) @ d / (d @ d), 0.0, 1.0))
        return float(np.linalg.norm(p - (s0 + t * d)))

    return min(
        point_segment(p, s0, s1)
        for poly, other in ((a, b), (b, a))
        for p in poly
        for s0, s1 in zip(other, np.roll(other, -1, axis=0), strict=True)
    )


def outside_distance(point: np.ndarray, polygon: np.ndarray) -> float:
    """How far ``point`` lies outside the convex polygon (counter-clockwise vertices) [m]; 0 inside."""
    point = np.asarray(point, dtype=float)[:2]
    worst = -np.inf
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        worst = max(worst, float(normal @ (point - a)))
    return max(worst, 0.0)


def clamp_to_polygon(point: np.ndarray, polygon: np.ndarray, margin: float) -> np.ndarray:
    """``point`` moved into the convex polygon (counter-clockwise (k, 2)) shrunk by ``margin``: the
    closest point of that region when outside (by alternating projections on the violated edges),
    ``point`` itself when inside.  A polygon too small for the margin shrinks to its centroid."""
    point = np.asarray(point, dtype=float).copy()
    centre = polygon.mean(axis=0)
    if outside_distance(point, polygon) == 0.0 and margin == 0.0:
        return point
    edges = np.roll(polygon, -1, axis=0) - polygon
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1) / np.linalg.norm(edges, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, polygon) - margin
    if np.any(normals @ centre > offsets):
        return centre
    for _ in range(20):
        excess = normals @ point - offsets
        worst = int(np.argmax(excess))
        if excess[worst] <= 1e-12:
            break
        point -= excess[worst] * normals[worst]
    return point
