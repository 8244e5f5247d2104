"""Complete vertex enumeration of W_kappa (4) with a re-checkable completeness proof.

Method (incremental convex hull, "beneath-beyond" driven by LPs):

1. :func:`~humanoid_srf.feasibility.polytope.bounding_box`: W_kappa is bounded (else stop: no finite
   vertex set) and the optimal basic solutions seed the point set.
2. :func:`~humanoid_srf.feasibility.polytope.affine_hull`: the affine hull and its dimension k.
3. In k orthonormal coordinates of the affine hull (after scaling v to the unit bounding box) compute
   the hull of the points found (qhull).  For every facet ``a^T y <= b`` not yet confirmed solve the
   LP (7) ``max a^T y`` over W.  If the optimum exceeds ``b + tol`` the basic optimal solution is a new
   point of W_kappa outside the hull: add it and recompute.  Otherwise the facet is *confirmed*: all of
   W_kappa lies below it.
4. When every facet of the hull is confirmed, ``W_kappa subset conv(points) subset W_kappa``, so the hull's
   vertices are exactly the vertices of W_kappa.  The facets with their LP maxima are the certificate:
   anyone can re-solve ``max a^T v`` over ``E x + F U <= d`` and compare with ``b``.

Tolerance: a facet is confirmed when its LP maximum is at most ``b + tol`` in units of the normalised
coordinates (unit bounding box), so W_kappa lies within ``tol`` box-units of conv(vertices).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from humanoid_srf.feasibility.polytope import (
    Block,
    SetStatus,
    affine_hull,
    bounding_box,
)

#: Default confirmation tolerance of a facet, in normalised (unit bounding box) coordinates.
HULL_TOL = 1e-8
#: Default budgets: beyond them the enumeration is refused, never answered partially.
MAX_VERTICES = 20_000
MAX_FACETS = 200_000
#: A point is on a facet when its distance is below this (normalised coordinates).
INCIDENCE_EPS = 1e-7
#: Numerical rank tolerance on normalised coordinates (facet and vertex tests).
RANK_TOL = 1e-6


@dataclass
class VertexSet:
    """Result of :func:`enumerate_vertices` for one block.

    Attributes:
        status: ``"bounded"`` (then the lists are complete), ``"empty"``, ``"unbounded"``, ``"refused"``
            or ``"error"``.
        reason: why, when not bounded.
        dim: dimension of W_kappa (of its affine hull).
        vertices: rows v = (x_b, kappa_b) in original units.
        witnesses: rows z = (x_b, U_b) with ``[E F] z <= d`` and ``z[projection] = v``.
        facet_normals, facet_offsets: ``facet_normals @ v <= facet_offsets`` on the affine hull.
        facet_lp_max: LP maximum of ``facet_normals[i] @ v`` over W (<= offset + tol * |normal|_scaled).
        hull_Q, hull_r: the affine hull ``hull_Q @ v = hull_r`` (rows confirmed by LPs).
        points: every point found (vertices or not), with witnesses, even when refused.
        lps: LPs solved.
    """

    status: str
    reason: str = ""
    dim: int = 0
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    witnesses: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    facet_normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    facet_offsets: np.ndarray = field(default_factory=lambda: np.zeros(0))
    facet_lp_max: np.ndarray = field(default_factory=lambda: np.zeros(0))
    hull_Q: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    hull_r: np.ndarray = field(default_factory=lambda: np.zeros(0))
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    point_witnesses: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    lps: int = 0

    @property
    def complete(self) -> bool:
        return self.status == SetStatus.BOUNDED


def _facet_groups(equations: np.ndarray, Y: np.ndarray, eps: float) -> np.ndarray:
    """Merge the simplices of a triangulated hull into facets.

    Two equations ``a^T y + off <= 0`` describe the same facet when the same points lie on them (within
    ``eps``); the group's representative is the normalised mean equation.  Returns one row per facet.
    """
    incidence = np.abs(Y @ equations[:, :-1].T + equations[None, :, -1]) <= eps
    groups: dict[bytes, list[int]] = {}
    for i in range(len(equations)):
        groups.setdefault(np.packbits(incidence[:, i]).tobytes(), []).append(i)
    reps = []
    k = Y.shape[1]
    for members in groups.values():
        on = Y[incidence[:, members[0]]]
        if len(on) < k:  # fewer than k points span no hyperplane: not a facet
            continue
        # qhull's triangulated output ("Qt") may contain degenerate simplices whose hyperplane only
        # supports a lower-dimensional face: they are not facets (and are implied by the true facets).
        if np.linalg.matrix_rank(on - on.mean(axis=0), tol=RANK_TOL) != k - 1:
            continue
        eq = equations[members].mean(axis=0)
        reps.append(eq / np.linalg.norm(eq[:-1]))
    return np.array(reps).reshape(-1, k + 1)


def enumerate_vertices(
    block: Block,
    tol: float = HULL_TOL,
    max_vertices: int = MAX_VERTICES,
    max_facets: int = MAX_FACETS,
) -> VertexSet:
    """All vertices of W_kappa of one block, with the facet certificate (see the module docstring)."""
    lp = block.lp()
    box = bounding_box(block, lp)
    result = VertexSet(status=box.status, reason=box.reason, lps=box.lps)
    if box.status != SetStatus.BOUNDED:
        return result
    points, witnesses = list(box.points), list(box.witnesses)
    scale = np.maximum(box.upper - box.lower, 1e-9 * max(1.0, float(np.max(np.abs(box.upper - box.lower)))))
    hull = affine_hull(block, lp, box, scale, tol, points, witnesses)
    result.lps += hull.lps
    result.dim = hull.dim
    result.hull_Q, result.hull_r = hull.Q, hull.r
    lower = box.lower

    def coords(v: np.ndarray) -> np.ndarray:
        return ((v - lower) / scale - hull.origin) @ hull.basis

    def finish_points() -> None:
        result.points = np.array(points)
        result.point_witnesses = np.array(witnesses)

    k = hull.dim
    if k == 0:
        result.vertices, result.witnesses = np.array(points[:1]), np.array(witnesses[:1])
        finish_points()
        return result
    Y = np.array([coords(p) for p in points])
    # Drop duplicates (same point from several LPs) before qhull.
    keep = _dedupe_indices(Y, tol)
    points = [points[i] for i in keep]
    witnesses = [witnesses[i] for i in keep]
    Y = Y[keep]
    confirmed: dict[tuple, float] = {}

    def key_of(eq: np.ndarray) -> tuple:
        return tuple(np.round(eq / (100 * tol)).astype(np.int64))

    while True:
        if len(points) > max_vertices:
            finish_points()
            result.status = "refused"
            result.reason = f"more than {max_vertices} points found (budget max_vertices)"
            return result
        equations, message = _hull_equations(Y, k)
        if equations is None:
            finish_points()
            result.status = "refused"
            result.reason = (
                f"exact enumeration refused in dimension {k}: qhull failed on the {len(points)} points "
                f"found ({message[:160]})"
            )
            return result
        if len(equations) > max_facets:
            finish_points()
            result.status = "refused"
            result.reason = f"the hull of the found points has > {max_facets} facets (budget max_facets)"
            return result
        facets = _facet_groups(equations, Y, INCIDENCE_EPS)
        new_found = False
        for eq in facets:
            key = key_of(eq)
            if key in confirmed:
                continue
            a, off = eq[:-1], eq[-1]  # a^T y + off <= 0, |a| = 1
            direction = (hull.basis @ a) / scale  # a^T y = direction^T v + constant
            res = lp.solve(block.cost_on_v(-direction))
            result.lps += 1
            if not res.optimal:
                finish_points()
                result.status, result.reason = "error", f"facet LP failed: {res.status.value}"
                return result
            v = res.z[block.projection]
            y = coords(v)
            value = float(a @ y + off)
            if value > tol:
                if np.min(np.max(np.abs(Y - y[None, :]), axis=1)) <= tol:
                    continue  # found already in this round by another facet's LP
                points.append(v)
                witnesses.append(res.z)
                Y = np.vstack([Y, y])
                new_found = True
            else:
                confirmed[key] = value
        if not new_found:
            break
    # Every facet of conv(points) is confirmed: conv(points) = W_kappa (within tol).
    A_y, off_y = facets[:, :-1], facets[:, -1]
    # Facets in original coordinates: a^T y + off <= 0  <=>  normal @ v <= offset.
    normals = (A_y @ hull.basis.T) / scale[None, :]
    offsets = -off_y + normals @ lower + A_y @ (hull.basis.T @ hull.origin)
    result.facet_normals, result.facet_offsets = normals, offsets
    result.facet_lp_max = np.array([confirmed[key_of(eq)] for eq in facets]) + offsets
    # Vertex test by facet incidence: a vertex lies on facets whose normals span all k directions.
    incident = np.abs(Y @ A_y.T + off_y[None, :]) <= INCIDENCE_EPS
    is_vertex = np.array([np.linalg.matrix_rank(A_y[incident[i]], tol=RANK_TOL) == k for i in range(len(Y))])
    result.vertices = np.array(points)[is_vertex]
    result.witnesses = np.array(witnesses)[is_vertex]
    finish_points()
    return result


def _dedupe_indices(Y: np.ndarray, tol: float) -> list[int]:
    keep: list[int] = []
    for i, y in enumerate(Y):
        if all(np.max(np.abs(y - Y[j])) > tol for j in keep):
            keep.append(i)
    return keep


def _hull_equations(Y: np.ndarray, k: int) -> tuple[np.ndarray | None, str]:
    """Facet equations ``a^T y + off <= 0`` (unit a) of conv(Y) in dimension k >= 1, or ``None`` and
    qhull's message (e.g. a topology error on the highly degenerate hull of a product in 8-10 dims)."""
    if k == 1:
        lo, hi = float(Y[:, 0].min()), float(Y[:, 0].max())
        return np.array([[1.0, -hi], [-1.0, lo]]), ""
    try:
        return ConvexHull(Y).equations, ""
    except QhullError as exc:
        text = str(exc).strip()
        return None, text.splitlines()[0] if text else "QhullError"
