"""Exact vertex enumeration of W_kappa (4) when the axes do not decouple (rotated or chamfered regions).

A hull of the points found (:mod:`~humanoid_srf.feasibility.exact`, qhull) breaks on the coupled
sets: in dimension 8-10 they are nearly products of the per-axis polytopes, with many vertices and
few facets, each facet carrying dozens of nearly coplanar points, where qhull and cdd in floating point
fail (the certificate page of the docs).
This module never builds a hull of points.  It works from the outside, with an *exact* polytope:

1. :func:`~humanoid_srf.feasibility.polytope.bounding_box` and
   :func:`~humanoid_srf.feasibility.polytope.affine_hull` as in the axis-wise method; in the k
   coordinates ``y`` of a chart of the affine hull (k of the unit-box coordinates) the outer polytope
   ``P`` starts as the LP-proven bounding box.
2. ``P`` is an :class:`~humanoid_srf.feasibility.exact_dd.ExactPolytope`: integer rows, rational
   vertices, its vertex set kept exactly by the double-description method as rows are added.
3. At every vertex ``u`` of ``P`` not yet decided, the *membership LP*
   ``t*(u) = min_{U, t} t  s.t.  E x + F U <= d + t 1,  (x, kappa) = u`` (U free but kappa).
   ``t* <= MEMBER_TOL``: ``u`` is in W_kappa (its witness U satisfies (2) within ``t*`` metres).
   Otherwise the LP's dual ``lambda >= 0`` (``lambda^T F_rest = 0``, ``sum lambda = 1``) gives a row
   ``lambda^T [E F_kappa] v <= lambda^T d`` valid on W_kappa and violated by ``t*`` at ``u``
   (Farkas/Fourier-Motzkin): its normal, rounded to a dyadic grid, is a *cut*.
4. Each cut's offset is the maximum of its normal over W, by its own LP (7), made rigorous by the LP's
   dual certificate: for ``lambda >= 0``, every ``z`` in W has
   ``c^T z <= lambda^T d + sum_j |c - A^T lambda|_j max|z_j|`` (the ``max|z_j|`` from LPs over W),
   rounded *up* to the grid.  So ``W_kappa subset P`` holds whatever the LP solver's tolerances.
5. Repeat 3-4 until every vertex of ``P`` is a member: then ``P = W_kappa`` up to ``MEMBER_TOL``
   (every vertex of P lies within it of W_kappa, and W_kappa lies in P).

The tolerance chain (see also the certificate page of the docs): the margins of (6) are computed at
*every vertex of P*, the LP-proven outer polytope, so their maximum bounds the margin over W_kappa
from above (the margin is convex in v) -- no facet tolerance can hide a violation.  ``MEMBER_TOL``
only says how far outside W_kappa (in metres of the rows (2)) a vertex reported as a point of W_kappa
may be; it never enters the upper bound.  The grid rounding (``2**-40`` relative) and the float image
of an exact vertex (1e-16 relative) move the margins by far less than the verdict tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.feasibility.exact import VertexSet, normalising_scale
from humanoid_srf.feasibility.exact_dd import (
    GRID_BITS,
    ExactPolytope,
    VertexBudgetError,
    dyadic_normal,
    dyadic_offset,
)
from humanoid_srf.feasibility.lifted import LiftedSet
from humanoid_srf.feasibility.lp import SOLVER_TOLERANCE, LinearProgram, LPStatus
from humanoid_srf.feasibility.polytope import Block, Chart, SetStatus, affine_hull, bounding_box
from humanoid_srf.tolerances import STRICT_LP_TOL

#: A vertex of the outer polytope is a point of W_kappa when its membership LP relaxes the rows (2) by
#: at most this [m].
MEMBER_TOL = 1e-9
#: A cut never removes a vertex by less than this (chart units, normals of max-norm 1): its offset is
#: raised instead, so that no cluster of vertices ``1e-12`` apart replaces a degenerate vertex.
LOOSEN_TOL = 1e-10
LOOSEN = max(1, int(LOOSEN_TOL * 2**GRID_BITS))
#: The box that starts the double description lies this far outside W_kappa's bounding box (chart units).
BOX_SLACK = 1e-6
#: A cut is dropped as no facet when raising it by this (chart units) makes it implied by the others.
PRUNE_TOL = 1e-9
#: Vertex budget of the outer polytope (beyond it the transition is refused).
MAX_OUTER_VERTICES = 200_000
#: A vertex of P that no rigorous cut removes (its dual bound is looser than its distance to W_kappa)
#: is kept when it lies at most this far outside W_kappa [m] (its membership residual): P still contains
#: W_kappa, so the verdict on P's vertices stays sound; only such a vertex's witness is this inexact
#: (reported as ``member_residuals``).  Seen on turned switch transitions, ~1e-9 m.
STALL_TOL = 1e-7
#: HiGHS feasibility tolerance of the LPs over W after a cut failed to remove its vertex
#: (:meth:`_Oracle.tighten`; the default is :data:`~humanoid_srf.feasibility.lp.SOLVER_TOLERANCE`):
#: :data:`~humanoid_srf.tolerances.STRICT_LP_TOL`.
STRICT_LP_TOLERANCE = STRICT_LP_TOL
#: Most rounds of cuts before the enumeration is refused.
MAX_ROUNDS = 200


class CoupledStopError(Exception):
    """The enumeration cannot finish: ``status`` (``"refused"``/``"error"``) and why."""

    def __init__(self, status: str, reason: str) -> None:
        super().__init__(reason)
        self.status, self.reason = status, reason


@dataclass
class _Oracle:
    """The LPs over W of one block: rigorous maxima (step 4, :meth:`LiftedSet.maximum
    <humanoid_srf.feasibility.lifted.LiftedSet.maximum>`) and membership with cuts (step 3)."""

    block: Block
    lifted: LiftedSet
    chart: Chart
    member: LinearProgram = field(init=False)
    lps: int = 0
    strict: bool = False
    offset_slack: float = 0.0
    """Added to every cut's offset (chart units): P then lies at least this far outside W_kappa."""

    def __post_init__(self) -> None:
        self._start = self.lifted.solves
        b = self.block
        self.A = np.hstack([b.E, b.F])
        self.rest = np.setdiff1d(np.arange(b.n_z), b.projection)
        self.member = self._member_lp(SOLVER_TOLERANCE)

    def _member_lp(self, tolerance: float) -> LinearProgram:
        """The membership LP ``min t  s.t.  [E F]_rest z_rest - t <= d - [E F]_v v`` (rhs set per v)."""
        d = self.block.d
        cost = np.zeros(len(self.rest) + 1)
        cost[-1] = 1.0
        rows = np.hstack([self.A[:, self.rest], -np.ones((len(d), 1))])
        return LinearProgram(rows, d, cost, strategy="dual", tolerance=tolerance)

    def tighten(self) -> bool:
        """Solve the LPs over W from now on at :data:`STRICT_LP_TOLERANCE` (fresh HiGHS instances);
        False when already done.  A rigorous cut can fail to remove its vertex when the duals of a
        1e-9-tolerance solve are too loose (seen once in 802 turning transitions: 2.2e-6 m outside W)."""
        if self.strict:
            return False
        self.strict = True
        self.lps = self.spent()
        self._start = 0
        zmax = self.lifted.z_bounds()
        self.lifted = LiftedSet(self.A, self.block.d, self.block.n_state, STRICT_LP_TOLERANCE)
        self.lifted.assume_bounds(zmax)
        self.member = self._member_lp(STRICT_LP_TOLERANCE)
        return True

    def spent(self) -> int:
        """LPs solved by this oracle: memberships, and the maxima over W since it started."""
        return self.lps + self.lifted.solves - self._start

    def upper_bound(self, a: np.ndarray) -> tuple[float, float]:
        """``(bound, lp_max)``: ``max a . y`` over W by the LP (7) and its rigorous dual upper bound."""
        c_v, c0 = self.chart.cost(a)
        found = self.lifted.maximum(self.block.cost_on_v(c_v))
        if not np.isfinite(found.bound):
            raise CoupledStopError("error", "no finite dual bound for a facet LP (W unbounded in U)")
        return found.bound + c0, found.value + c0

    def membership(self, v: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """``(t*, z, n_v)``: the membership LP at v (step 3), a witness z (``z[projection] = v``) and
        the cut normal ``lambda^T [E F_kappa]`` (in v coordinates)."""
        b, lp = self.block, self.member
        A_v = self.A[:, b.projection]
        lp.set_row_upper(b.d - A_v @ v)
        res = lp.solve()
        self.lps += 1
        z = np.zeros(b.n_z)
        z[b.projection] = v
        if res.status is LPStatus.UNBOUNDED:
            return -np.inf, z, np.zeros(len(v))
        if not res.optimal:
            raise CoupledStopError("error", f"membership LP failed: {res.status.value}")
        z[self.rest] = res.point[:-1]
        lam = np.maximum(-lp.row_duals(), 0.0)
        return float(res.value), z, lam @ A_v


def enumerate_coupled(
    block: Block,
    tol: float = 1e-8,
    member_tol: float = MEMBER_TOL,
    max_vertices: int = MAX_OUTER_VERTICES,
    lifted: LiftedSet | None = None,
    offset_slack: float = 0.0,
) -> VertexSet:
    """All vertices of W_kappa of a coupled block with an exact outer-polytope certificate (module
    docstring).  ``tol`` is the affine-hull tolerance of
    :func:`~humanoid_srf.feasibility.polytope.affine_hull` (normalised units); ``lifted`` the block's W
    when it is shared with other proofs (its LPs and bounds are then reused); ``offset_slack`` (chart
    units) raises every cut above its bound, so that P strictly contains W_kappa (its vertices are then
    members within ``member_tol`` of a slightly larger set)."""
    if lifted is None:
        lifted = LiftedSet(np.hstack([block.E, block.F]), block.d, block.n_state)
    lp = lifted.lp
    box = bounding_box(block, lp)
    result = VertexSet(status=box.status, reason=box.reason, lps=box.lps)
    if box.status != SetStatus.BOUNDED:
        return result
    scale = normalising_scale(box)
    points, witnesses = list(box.points), list(box.witnesses)
    hull = affine_hull(block, lp, box, scale, tol, points, witnesses)
    result.lps += hull.lps
    result.dim, result.hull_Q, result.hull_r = hull.dim, hull.Q, hull.r
    result.hull_lp = hull.checks + (hull.Q @ box.lower)[:, None] if len(hull.Q) else np.zeros((0, 2))
    result.chart = Chart.of(box, scale, hull)
    oracle = _Oracle(block, lifted, result.chart, offset_slack=offset_slack)
    try:
        polytope, members, lp_max = _outer_loop(oracle, member_tol, max_vertices)
    except VertexBudgetError as exc:
        result.status, result.reason = (
            "refused",
            f"refused: the outer polytope has {exc} (budget max_vertices)",
        )
    except CoupledStopError as stop:
        result.status, result.reason = stop.status, stop.reason
    else:
        _store(result, oracle, polytope, members, lp_max)
    result.lps += oracle.spent()
    if not result.complete:
        result.points, result.point_witnesses = np.array(points), np.array(witnesses)
    return result


def _start(oracle: _Oracle, max_vertices: int) -> tuple[ExactPolytope, list[float]]:
    """The chart's unit box as an exact polytope: each side at its rigorous LP bound plus
    :data:`BOX_SLACK`, so that the box only starts the double description and is never a facet (a
    side through a single vertex of W_kappa would leave a sliver of vertices along it)."""
    k = oracle.chart.k
    lo, hi, lp_max = [], [], []
    for i in range(k):
        e = np.zeros(k)
        e[i] = 1.0
        upper, top = oracle.upper_bound(e)
        lower, bottom = oracle.upper_bound(-e)
        hi.append(dyadic_offset(upper + BOX_SLACK))
        lo.append(-dyadic_offset(lower + BOX_SLACK))
        lp_max.extend([top, bottom])
    return ExactPolytope(k, lo, hi, max_vertices=max_vertices), lp_max


def _outer_loop(
    oracle: _Oracle, member_tol: float, max_vertices: int
) -> tuple[ExactPolytope, dict, list[float]]:
    """Steps 3-5: cut the outer polytope until every vertex is a member of W_kappa; then drop the
    cuts that are not facets (:func:`_prune`), rebuild and cut again until every vertex is a member."""
    polytope, lp_max = _start(oracle, max_vertices)
    members: dict = {}
    _cut_until_members(oracle, polytope, members, lp_max, member_tol)
    rows, tops = _prune(polytope, lp_max)
    polytope, lp_max = _start(oracle, max_vertices)
    for (A, B), top in zip(rows, tops, strict=True):
        if polytope.add(A, B, loosen=LOOSEN):
            lp_max.append(top)
    _cut_until_members(oracle, polytope, members, lp_max, member_tol)
    return polytope, members, lp_max


def _cut_until_members(
    oracle: _Oracle, polytope: ExactPolytope, members: dict, lp_max: list[float], member_tol: float
) -> None:
    """Rounds of step 3-4 until every vertex of ``polytope`` is a member (``members``: key -> the
    membership LP's answer, shared across rebuilds: a vertex is identified by its exact coordinates)."""
    for _ in range(MAX_ROUNDS):
        cuts = []
        for key, y in zip(polytope.vertex_keys(), polytope.vertices(), strict=True):
            if key not in members:
                members[key] = oracle.membership(oracle.chart.point(y))
            t, _, n_v = members[key]
            if t > member_tol:
                cuts.append((t, key, n_v))
        if not cuts:
            return
        if not _apply_cuts(oracle, polytope, lp_max, cuts):
            worst = max(c[0] for c in cuts)
            if worst <= STALL_TOL:
                return  # P (still outside W_kappa: every cut is valid) is kept as the outer polytope
            if oracle.tighten():  # once: the same vertices' memberships and cuts at strict tolerances
                for _, key, _ in cuts:
                    members.pop(key, None)
                continue
            raise CoupledStopError(
                "error", f"a cut from the membership LP did not cut off its vertex ({worst:.3g} m outside W)"
            )
    raise CoupledStopError("refused", f"refused: more than {MAX_ROUNDS} rounds of cuts")


def _prune(polytope: ExactPolytope, lp_max: list[float]) -> tuple[list, list[float]]:
    """The cut rows (box excluded) that are facets: a row that the others imply once it is raised by
    :data:`PRUNE_TOL` is dropped (a cut through a lower-dimensional face of W_kappa, whose thin facet
    of P carries a cluster of vertices).  Dropping rows only enlarges the polytope; the rebuilt one is
    cut again until its vertices are members, so the choice is a heuristic that cannot break a proof."""
    grid = 2.0**GRID_BITS
    first = 2 * polytope.k
    rows = polytope.rows[first:]
    A = np.array([r[0] for r in rows], dtype=float) / grid
    b = np.array([r[1] for r in rows], dtype=float) / grid
    keep = np.ones(len(rows), dtype=bool)
    if not len(rows):
        return [], []
    Y = polytope.vertices()
    lo, hi = Y.min(axis=0) - 1.0, Y.max(axis=0) + 1.0
    # One model for every row: the row tested and the rows dropped before it are switched off.
    lp = LinearProgram(A, b, col_lower=lo, col_upper=hi, strategy="dual")
    for i in range(len(rows)):
        others = keep.copy()
        others[i] = False
        lp.set_row_upper(np.where(others, b, np.inf))
        res = lp.solve(-A[i])
        if res.optimal and -res.value <= b[i] + PRUNE_TOL:
            keep[i] = False
    return [r for r, k in zip(rows, keep, strict=True) if k], [
        t for t, k in zip(lp_max[first:], keep, strict=True) if k
    ]


def _apply_cuts(oracle: _Oracle, polytope: ExactPolytope, lp_max: list[float], cuts: list) -> bool:
    """Add the cuts, most violated first, skipping those whose vertex an earlier cut removed; returns
    whether any cut off a vertex."""
    grid = 2.0**GRID_BITS
    cut_any = False
    present = set(polytope.vertex_keys())
    for _, key, n_v in sorted(cuts, key=lambda c: -c[0]):
        if key not in present:
            continue
        A = dyadic_normal(oracle.chart.normal(n_v))
        bound, top = oracle.upper_bound(np.array(A, dtype=float) / grid)
        if polytope.add(A, dyadic_offset(bound + oracle.offset_slack), loosen=LOOSEN):
            lp_max.append(top)
            cut_any = True
            present = set(polytope.vertex_keys())
    return cut_any


def _store(result: VertexSet, oracle: _Oracle, polytope: ExactPolytope, members: dict, lp_max: list) -> None:
    """The vertices (points of P, members of W_kappa), their witnesses and P's facets in v units."""
    chart = oracle.chart
    Y = polytope.vertices()
    result.vertices = np.array([chart.point(y) for y in Y]).reshape(-1, len(chart.lower))
    result.witnesses = np.array([members[key][1] for key in polytope.vertex_keys()])
    result.member_residuals = np.array([members[key][0] for key in polytope.vertex_keys()])
    grid = 2.0**GRID_BITS
    facet = np.count_nonzero(polytope.tight, axis=0) >= chart.k
    normals, offsets, tops = [], [], []
    for (A, B), top, keep in zip(polytope.rows, lp_max, facet, strict=True):
        if keep:
            c, c0 = chart.cost(np.array(A, dtype=float) / grid)
            normals.append(c)
            offsets.append(B / grid - c0)
            tops.append(top - c0)
    result.facet_normals = np.array(normals).reshape(-1, len(chart.lower))
    result.facet_offsets = np.array(offsets)
    result.facet_lp_max = np.array(tops)
    result.points, result.point_witnesses = result.vertices, result.witnesses


def outer_vertices(block: Block, found: VertexSet) -> np.ndarray:
    """The vertices (v units) of the LP-proven outer polytope of an axis-wise enumeration.

    The facets of the hull of the points found (:mod:`~humanoid_srf.feasibility.exact`) are confirmed
    by their own LPs only within the hull tolerance.  Here each one is moved out to its LP maximum
    (``facet_lp_max``, plus the effect of rounding its normal to the dyadic grid, at most
    ``k 2**-40`` on the unit box), and the polytope these rows bound inside the bounding box is
    enumerated exactly (no further LP).  The margins at its vertices bound the margin over W_kappa from
    above whatever the hull tolerance (the LP maxima are the solver's optimal values).
    """
    chart = found.chart
    if chart is None:
        raise ValueError("outer_vertices needs the chart of a bounded enumeration")
    k = chart.k
    slack = dyadic_offset(BOX_SLACK)
    polytope = ExactPolytope(k, [-slack] * k, [(1 << GRID_BITS) + slack] * k, max_vertices=MAX_OUTER_VERTICES)
    for n_v, top_v in zip(found.facet_normals, found.facet_lp_max, strict=True):
        a = chart.normal(n_v)
        # On the hull a . y = n_v . v + const (see Chart.point).
        const = (
            -float(n_v @ chart.lower)
            - float((chart.scale * n_v) @ chart.origin)
            + float(a @ chart.origin[chart.cols])
        )
        size = float(np.max(np.abs(a)))
        # The rounded normal A / 2**bits = a / size + e with |e_i| <= 2**-(bits+1), y in the box.
        bound = (float(top_v) + const) / size + k * 2.0**-GRID_BITS * (1.0 + BOX_SLACK)
        polytope.add(dyadic_normal(a), dyadic_offset(bound), loosen=LOOSEN)
    return np.array([chart.point(y) for y in polytope.vertices()]).reshape(-1, block.dim_v)


__all__ = ["MAX_OUTER_VERTICES", "MEMBER_TOL", "enumerate_coupled", "outer_vertices"]
