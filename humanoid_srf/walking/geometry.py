"""Support-polygon geometry of the walking loop (pure functions of sole centres, world frame)."""

from __future__ import annotations

import numpy as np


def sole_rectangle(centre: np.ndarray, half_length: float, half_width: float) -> np.ndarray:
    """Corners (4, 2), counter-clockwise, of a sole aligned with x and centred at ``centre``."""
    corners = np.array([[half_length, half_width], [-half_length, half_width], [-half_length, -half_width]])
    corners = np.vstack([corners, [half_length, -half_width]])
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


def support_polygon(centres: list[np.ndarray], half_length: float, half_width: float) -> np.ndarray:
    """Convex hull (counter-clockwise) of the soles in contact, given their centres."""
    if not centres:
        raise ValueError("no sole in contact")
    return convex_hull(np.vstack([sole_rectangle(c, half_length, half_width) for c in centres]))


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
