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

This is the axis-wise method (per-axis blocks of dimension 4-5, rectangular regions: fast, qhull is
reliable there).  Coupled blocks (rotated or chamfered regions, dimension 8-10) go to
:mod:`~humanoid_srf.feasibility.coupled`, which builds no hull of points.

Tolerance chain (what can and cannot hide a violation):

* Within the loop a facet is accepted when its LP maximum is at most ``b + tol`` (normalised units,
  ``tol = HULL_TOL``); a facet tested in an earlier round is skipped by a rounded key, a speed-up only:
  the *final* hull's facets are every one confirmed again by its own LP (:func:`_confirm_every_facet`)
  and ``facet_lp_max`` is that LP's value.
* The verdict does not rest on ``tol``: :func:`~humanoid_srf.feasibility.coupled.outer_vertices`
  moves every final facet out to its LP maximum (``W_kappa`` is inside that *LP-proven outer
  polytope*), enumerates the outer polytope's vertices exactly, and the verifier computes the margin
  of (6) at each of them.  The margin is convex in v, so their maximum bounds the margin over
  W_kappa from above; the transition holds only if that bound is ``<= --tol`` (else "refused": every
  vertex found satisfies (6), the bound does not).
* The margins themselves are the largest residual of the rows of t+1 at the U' found (never below
  the LP value), so the LP solver's feasibility tolerance cannot lower them either.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from humanoid_srf.feasibility.lp import LinearProgram
from humanoid_srf.feasibility.polytope import (
    AffineHull,
    Block,
    BoundingBox,
    Chart,
    SetStatus,
    affine_hull,
    bounding_box,
)

#: Default confirmation tolerance of a facet, in normalised (unit bounding box) coordinates.
HULL_TOL = 1e-8
#: Default budgets: beyond them the enumeration is refused, never answered partially.
MAX_VERTICES = 200_000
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
        hull_lp: ``(min, max)`` of ``hull_Q[i] @ v`` over W by those LPs (within ``tol`` of ``hull_r``).
        points: every point found (vertices or not), with witnesses, even when refused.
        lps: LPs solved.
        member_residuals: coupled method only: per vertex, the largest violation of (2) by its witness.
        chart: the k coordinates of the affine hull the facets were computed in (bounded sets only).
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
    hull_lp: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    point_witnesses: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    lps: int = 0
    member_residuals: np.ndarray = field(default_factory=lambda: np.zeros(0))
    chart: Chart | None = None

    @property
    def complete(self) -> bool:
        """True when the vertex set is complete (status bounded)."""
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
    search = _start_search(block, lp, box, tol, result)
    result.chart = Chart.of(box, search.frame.scale, search.frame.hull)
    if search.frame.dim == 0:
        result.vertices, result.witnesses = np.array(search.points[:1]), np.array(search.witnesses[:1])
        _finish_points(search)
        return result
    _drop_duplicates(search)
    try:
        facets = _beneath_beyond(search, max_vertices, max_facets)
    except _EnumerationStopError as stop:
        _finish_points(search)
        result.status, result.reason = stop.status, stop.reason
        return result
    # Every facet of conv(points) is confirmed: conv(points) = W_kappa (within tol).
    _store_facet_certificate(search, facets)
    is_vertex = _vertex_mask(search.Y, facets, search.frame.dim)
    result.vertices = np.array(search.points)[is_vertex]
    result.witnesses = np.array(search.witnesses)[is_vertex]
    _finish_points(search)
    return result


class _EnumerationStopError(Exception):
    """The enumeration stops without a complete vertex set: ``status`` ("refused"/"error") and why."""

    def __init__(self, status: str, reason: str) -> None:
        super().__init__(reason)
        self.status, self.reason = status, reason


@dataclass
class _Frame:
    """The k orthonormal coordinates of step 3: ``y = ((v - lower) / scale - origin) @ basis``.

    ``(v - lower) / scale`` maps the bounding box (step 1) to the unit box; ``origin`` and ``basis``
    span the affine hull (step 2) in those coordinates.
    """

    lower: np.ndarray
    scale: np.ndarray
    hull: AffineHull

    @property
    def dim(self) -> int:
        """Dimension k of the affine hull of W_kappa."""
        return self.hull.dim

    def coords(self, v: np.ndarray) -> np.ndarray:
        """Hull coordinates y of a point v (original units)."""
        return ((v - self.lower) / self.scale - self.hull.origin) @ self.hull.basis

    def direction(self, a: np.ndarray) -> np.ndarray:
        """The ``direction`` with ``a^T y = direction^T v + constant``."""
        return (self.hull.basis @ a) / self.scale


@dataclass
class _Search:
    """State of the incremental hull (step 3): the points of W_kappa found so far, with their witnesses
    and hull coordinates ``Y``, the facets tested in earlier rounds, the LP (7) values of the final
    facets and the result being filled (its ``lps`` counts every LP)."""

    block: Block
    lp: LinearProgram
    frame: _Frame
    tol: float
    result: VertexSet
    points: list[np.ndarray]
    witnesses: list[np.ndarray]
    Y: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    values: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tested: set[tuple] = field(default_factory=set)


def normalising_scale(box: BoundingBox) -> np.ndarray:
    """Width of the bounding box per coordinate, floored at 1e-9 of the largest width (or of 1)."""
    width = box.upper - box.lower
    return np.maximum(width, 1e-9 * max(1.0, float(np.max(np.abs(width)))))


def _start_search(
    block: Block, lp: LinearProgram, box: BoundingBox, tol: float, result: VertexSet
) -> _Search:
    """Steps 1-2: seed the points with the bounding box's optima, then compute the affine hull (its
    LPs may add points) and record its dimension and equations in ``result``."""
    points, witnesses = list(box.points), list(box.witnesses)
    scale = normalising_scale(box)
    hull = affine_hull(block, lp, box, scale, tol, points, witnesses)
    result.lps += hull.lps
    result.dim = hull.dim
    result.hull_Q, result.hull_r = hull.Q, hull.r
    # The affine hull LPs report q^T (v - lower) / scale; in original units Q v = that + Q lower.
    result.hull_lp = hull.checks + (hull.Q @ box.lower)[:, None] if len(hull.Q) else np.zeros((0, 2))
    return _Search(block, lp, _Frame(box.lower, scale, hull), tol, result, points, witnesses)


def _finish_points(search: _Search) -> None:
    """Store every point found (vertex or not) and its witness in the result."""
    search.result.points = np.array(search.points)
    search.result.point_witnesses = np.array(search.witnesses)


def _drop_duplicates(search: _Search) -> None:
    """Hull coordinates of the points, without duplicates (same point from several LPs) before qhull."""
    Y = np.array([search.frame.coords(p) for p in search.points])
    keep = _dedupe_indices(Y, search.tol)
    search.points = [search.points[i] for i in keep]
    search.witnesses = [search.witnesses[i] for i in keep]
    search.Y = Y[keep]


def _beneath_beyond(search: _Search, max_vertices: int, max_facets: int) -> np.ndarray:
    """Steps 3-4: recompute the hull and test its facets until no LP finds a point beyond one; returns
    the facets of that last hull (rows ``(a, off)``, ``a^T y + off <= 0``).  Within the loop a facet
    already tested in an earlier round is skipped (a speed-up only); the last hull's facets are then
    *every one* confirmed by its own LP (:func:`_confirm_every_facet`), which is the certificate.
    Raises :class:`_EnumerationStopError` when a budget is exceeded, qhull fails or an LP fails."""
    while True:
        facets = _hull_facets(search, max_vertices, max_facets)
        if _test_facets(search, facets):
            continue
        if not _confirm_every_facet(search, facets):
            return facets


def _facet_key(eq: np.ndarray, tol: float) -> tuple:
    """Identifies a facet equation across hull recomputations (rounded to ``100 * tol``): only to skip
    re-testing it within the loop, never to confirm it (see :func:`_confirm_every_facet`)."""
    return tuple(np.round(eq / (100 * tol)).astype(np.int64))


def _confirm_every_facet(search: _Search, facets: np.ndarray) -> bool:
    """The LP (7) of every facet of the final hull, its value kept in ``search.values``; a maximiser
    beyond a facet (by more than ``tol``) is added and ``True`` returned (the loop goes on)."""
    values = np.zeros(len(facets))
    found = False
    for i, eq in enumerate(facets):
        v, z, y, values[i] = _facet_lp(search, eq)
        if values[i] > search.tol and np.min(np.max(np.abs(search.Y - y[None, :]), axis=1)) > search.tol:
            search.points.append(v)
            search.witnesses.append(z)
            search.Y = np.vstack([search.Y, y])
            found = True
    search.values = values
    return found


def _hull_facets(search: _Search, max_vertices: int, max_facets: int) -> np.ndarray:
    """Facets of the hull of the points found (qhull, step 3), within the budgets."""
    if len(search.points) > max_vertices:
        raise _EnumerationStopError("refused", f"more than {max_vertices} points found (budget max_vertices)")
    k = search.frame.dim
    equations, message = _hull_equations(search.Y, k)
    if equations is None:
        raise _EnumerationStopError(
            "refused",
            f"exact enumeration refused in dimension {k}: qhull failed on the {len(search.points)} points "
            f"found ({message[:160]})",
        )
    if len(equations) > max_facets:
        raise _EnumerationStopError(
            "refused", f"the hull of the found points has > {max_facets} facets (budget max_facets)"
        )
    return _facet_groups(equations, search.Y, INCIDENCE_EPS)


def _test_facets(search: _Search, facets: np.ndarray) -> bool:
    """One round of step 3: the LP (7) ``max a^T y`` over W at every facet not tested before.

    A maximiser beyond the facet (by more than ``tol``) is a new point of W_kappa outside the hull and
    is added; otherwise the facet is remembered as tested.  Returns whether a point was added.
    """
    new_found = False
    for eq in facets:
        key = _facet_key(eq, search.tol)
        if key in search.tested:
            continue
        v, z, y, value = _facet_lp(search, eq)
        if value > search.tol:
            if np.min(np.max(np.abs(search.Y - y[None, :]), axis=1)) <= search.tol:
                continue  # found already in this round by another facet's LP
            search.points.append(v)
            search.witnesses.append(z)
            search.Y = np.vstack([search.Y, y])
            new_found = True
        else:
            search.tested.add(key)
    return new_found


def _facet_lp(search: _Search, eq: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The LP (7) maximising ``a^T y`` over W for the facet ``a^T y + off <= 0`` (unit a).

    Returns the maximiser ``v``, its witness ``z``, its hull coordinates ``y`` and ``a^T y + off``
    (> 0: beyond the facet).  Raises :class:`_EnumerationStopError` ("error") when the LP fails.
    """
    a, off = eq[:-1], eq[-1]  # a^T y + off <= 0, |a| = 1
    res = search.lp.solve(search.block.cost_on_v(-search.frame.direction(a)))
    search.result.lps += 1
    if not res.optimal:
        raise _EnumerationStopError("error", f"facet LP failed: {res.status.value}")
    v = res.point[search.block.projection]
    y = search.frame.coords(v)
    return v, res.point, y, float(a @ y + off)


def _store_facet_certificate(search: _Search, facets: np.ndarray) -> None:
    """Step 4: the confirmed facets in original coordinates with their LP maxima (the certificate)."""
    frame, result = search.frame, search.result
    A_y, off_y = facets[:, :-1], facets[:, -1]
    # Facets in original coordinates: a^T y + off <= 0  <=>  normal @ v <= offset.
    normals = (A_y @ frame.hull.basis.T) / frame.scale[None, :]
    offsets = -off_y + normals @ frame.lower + A_y @ (frame.hull.basis.T @ frame.hull.origin)
    result.facet_normals, result.facet_offsets = normals, offsets
    result.facet_lp_max = search.values + offsets


def _vertex_mask(Y: np.ndarray, facets: np.ndarray, k: int) -> np.ndarray:
    """Vertex test by facet incidence: a vertex lies on facets whose normals span all k directions."""
    A_y, off_y = facets[:, :-1], facets[:, -1]
    incident = np.abs(Y @ A_y.T + off_y[None, :]) <= INCIDENCE_EPS
    return np.array([np.linalg.matrix_rank(A_y[incident[i]], tol=RANK_TOL) == k for i in range(len(Y))])


def _dedupe_indices(Y: np.ndarray, tol: float) -> list[int]:
    """Indices of the first occurrence of each row of Y (rows equal within ``tol``, max norm)."""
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
