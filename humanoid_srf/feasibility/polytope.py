"""Structure of the sets of Definition 1: independent blocks, boundedness and affine hull of W_kappa.

A *block* is a sub-problem of one transition whose rows touch only its own columns, both at time t
(``E x + F U <= d``, (2)-(3)) and at time t+1, and whose successor map does not mix in other columns.
With rectangular regions (10)-(12) the x and y axes are two such blocks and

    W_kappa = W_kappa^x  x  W_kappa^y          (product of the projections (4) of each axis),

so the vertices of W_kappa are the pairs of per-axis vertices, and the uniform relaxation margin of
(8) at a pair is the larger of the two per-axis margins (the rows of t+1 split the same way).  When
rows couple the axes (non-rectangular regions) :func:`decompose` returns one block with everything.

:func:`bounding_box` proves boundedness (or reports the first unbounded coordinate) and
:func:`affine_hull` finds the affine hull of W_kappa together with a certificate: equations
``q^T v = r`` each confirmed by a min and a max LP.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from humanoid_srf.constraints import Transition
from humanoid_srf.feasibility.lifted import SetStatus
from humanoid_srf.feasibility.lp import SOLVER_TOLERANCE, LinearProgram, LPFailedError, LPStatus
from humanoid_srf.lipm import STATE_DIM

#: Names of the coordinates of x (16).
STATE_NAMES = ("c_x", "dc_x", "ddc_x", "c_y", "dc_y", "ddc_y")


@dataclass(frozen=True)
class Block:
    """An independent part of one transition.

    ``v = (x[state_cols], U[u_cols][kappa_local])`` is the block's part of ``(x, kappa)``; it sits at
    positions ``v_positions`` of the full vector ``concat(x, kappa)``.

    Attributes:
        name: ``"x"``, ``"y"`` or ``"full"``.
        state_cols: columns of x (and of x_next) that belong to the block.
        u_cols: columns of U at time t; ``kappa_local[i]`` is the position in ``u_cols`` of the i-th
            kappa entry of the block.
        u_next_cols: columns of U' at time t+1.
        E, F, d: rows of (2) at time t restricted to the block (equalities as two rows).
        E_next, F_next, d_next: the same at time t+1.
        M, c: ``x_next[state_cols] = M @ v + c``.
        v_positions: positions of v in ``concat(x, kappa)``.
        coordinate_names: a name per entry of v.
        rows, rows_next: the rows of the transition's inequality form (at t and t+1) the block holds.
    """

    name: str
    state_cols: np.ndarray
    u_cols: np.ndarray
    kappa_local: np.ndarray
    u_next_cols: np.ndarray
    E: np.ndarray
    F: np.ndarray
    d: np.ndarray
    E_next: np.ndarray
    F_next: np.ndarray
    d_next: np.ndarray
    M: np.ndarray
    c: np.ndarray
    v_positions: np.ndarray
    coordinate_names: tuple[str, ...]
    rows: np.ndarray | None = None
    rows_next: np.ndarray | None = None

    @property
    def n_state(self) -> int:
        return len(self.state_cols)

    @property
    def n_z(self) -> int:
        """Variables ``z = (x_b, U_b)`` of the block's LPs (7)."""
        return self.n_state + len(self.u_cols)

    @functools.cached_property
    def projection(self) -> np.ndarray:
        """Indices of z forming v = (x_b, kappa_b)."""
        return np.r_[np.arange(self.n_state), self.n_state + self.kappa_local].astype(int)

    @property
    def dim_v(self) -> int:
        return len(self.v_positions)

    @property
    def z_columns(self) -> np.ndarray:
        """Columns of the transition's ``z = (x, U)`` (state first) that form the block's z."""
        return np.r_[self.state_cols, STATE_DIM + self.u_cols].astype(int)

    def lp(self, tolerance: float = SOLVER_TOLERANCE) -> LinearProgram:
        """LP over W restricted to the block, ``[E F] z <= d`` (primal simplex: only costs change), at
        HiGHS feasibility tolerance ``tolerance``."""
        return LinearProgram(np.hstack([self.E, self.F]), self.d, strategy="primal", tolerance=tolerance)

    def cost_on_v(self, direction: np.ndarray) -> np.ndarray:
        """Cost vector on z that equals ``direction^T v``."""
        cost = np.zeros(self.n_z)
        cost[self.projection] = direction
        return cost


def kappa_names(transition: Transition) -> tuple[str, ...]:
    layout = transition.current.layout
    names = []
    for col in transition.kappa_idx:
        axis = "x" if col in layout.axis_columns(0) else "y"
        names.append(f"s1_{axis}" if col >= 2 * layout.horizon else f"u0_{axis}")
    return tuple(names)


def full_block(transition: Transition) -> Block:
    """The whole transition as one block (no structure assumed)."""
    E, F, d = transition.current.as_inequalities()
    En, Fn, dn = transition.following.as_inequalities()
    n_kappa = len(transition.kappa_idx)
    return Block(
        name="full",
        state_cols=np.arange(STATE_DIM),
        u_cols=np.arange(F.shape[1]),
        kappa_local=np.asarray(transition.kappa_idx, dtype=int),
        u_next_cols=np.arange(Fn.shape[1]),
        E=E,
        F=F,
        d=d,
        E_next=En,
        F_next=Fn,
        d_next=dn,
        M=transition.M,
        c=transition.c,
        v_positions=np.arange(STATE_DIM + n_kappa),
        coordinate_names=STATE_NAMES + kappa_names(transition),
        rows=np.arange(len(d)),
        rows_next=np.arange(len(dn)),
    )


def _rows_of(E: np.ndarray, F: np.ndarray, x_cols: np.ndarray, u_cols: np.ndarray) -> np.ndarray | None:
    """Boolean mask of the rows supported inside ``(x_cols, u_cols)``; ``None`` if some row touches both
    this column set and its complement."""
    in_x = np.zeros(E.shape[1], dtype=bool)
    in_x[x_cols] = True
    in_u = np.zeros(F.shape[1], dtype=bool)
    in_u[u_cols] = True
    inside = (np.abs(E[:, in_x]).sum(axis=1) > 0) | (np.abs(F[:, in_u]).sum(axis=1) > 0)
    outside = (np.abs(E[:, ~in_x]).sum(axis=1) > 0) | (np.abs(F[:, ~in_u]).sum(axis=1) > 0)
    if np.any(inside & outside):
        return None
    return inside


def decompose(transition: Transition) -> list[Block]:
    """Split a transition into its x and y blocks when no row (at t or t+1) and no entry of the
    successor map couples the axes; otherwise one ``"full"`` block.  Rows that touch no column at all
    (constant rows) keep the problem coupled, so that an infeasible constant row is never dropped."""
    E, F, d = transition.current.as_inequalities()
    En, Fn, dn = transition.following.as_inequalities()
    layout, layout_next = transition.current.layout, transition.following.layout
    kappa_idx = np.asarray(transition.kappa_idx, dtype=int)
    names = STATE_NAMES + kappa_names(transition)
    blocks = []
    covered_now = np.zeros(len(d), dtype=bool)
    covered_next = np.zeros(len(dn), dtype=bool)
    for axis, label in ((0, "x"), (1, "y")):
        x_cols = np.arange(3 * axis, 3 * axis + 3)
        u_cols = layout.axis_columns(axis)
        u_next = layout_next.axis_columns(axis)
        rows = _rows_of(E, F, x_cols, u_cols)
        rows_next = _rows_of(En, Fn, x_cols, u_next)
        if rows is None or rows_next is None:
            return [full_block(transition)]
        kappa_pos = np.flatnonzero(np.isin(kappa_idx, u_cols))
        kappa_local = np.array([int(np.flatnonzero(u_cols == kappa_idx[p])[0]) for p in kappa_pos], dtype=int)
        v_positions = np.r_[x_cols, STATE_DIM + kappa_pos].astype(int)
        M_cols = v_positions
        other = np.setdiff1d(np.arange(transition.M.shape[1]), M_cols)
        if np.any(transition.M[np.ix_(x_cols, other)] != 0.0):
            return [full_block(transition)]
        covered_now |= rows
        covered_next |= rows_next
        blocks.append(
            Block(
                name=label,
                state_cols=x_cols,
                u_cols=u_cols,
                kappa_local=kappa_local,
                u_next_cols=u_next,
                E=E[rows][:, x_cols],
                F=F[rows][:, u_cols],
                d=d[rows],
                E_next=En[rows_next][:, x_cols],
                F_next=Fn[rows_next][:, u_next],
                d_next=dn[rows_next],
                M=transition.M[np.ix_(x_cols, M_cols)],
                c=transition.c[x_cols],
                v_positions=v_positions,
                coordinate_names=tuple(names[p] for p in v_positions),
                rows=np.flatnonzero(rows),
                rows_next=np.flatnonzero(rows_next),
            )
        )
    if not (covered_now.all() and covered_next.all()):
        return [full_block(transition)]
    return blocks


# ------------------------------------------------------------------------------------ boundedness


@dataclass
class BoundingBox:
    """``lower <= v <= upper`` over W_kappa, each bound attained by an LP (7) with cost +-e_i.

    ``points``/``witnesses`` are the optimal basic solutions (v and the whole z = (x_b, U_b)).
    """

    status: str
    lower: np.ndarray
    upper: np.ndarray
    points: list[np.ndarray] = field(default_factory=list)
    witnesses: list[np.ndarray] = field(default_factory=list)
    reason: str = ""
    lps: int = 0


def bounding_box(block: Block, lp: LinearProgram) -> BoundingBox:
    """Min and max of every coordinate of v over W (so over W_kappa): proves W_kappa bounded, or names
    the coordinate along which it is unbounded (a lineality/ray direction of W_kappa), or finds W empty."""
    n = block.dim_v
    lower, upper = np.full(n, -np.inf), np.full(n, np.inf)
    box = BoundingBox(SetStatus.BOUNDED, lower, upper)
    first = lp.solve(np.zeros(block.n_z))
    box.lps += 1
    if first.status is LPStatus.INFEASIBLE:
        box.status, box.reason = SetStatus.EMPTY, f"W (block {block.name}) is empty: no (x, U) satisfies (2)"
        return box
    for i in range(n):
        for sign in (1.0, -1.0):
            e = np.zeros(n)
            e[i] = sign
            res = lp.solve(block.cost_on_v(e))
            box.lps += 1
            if res.status is LPStatus.UNBOUNDED:
                box.status = SetStatus.UNBOUNDED
                word = "below" if sign > 0 else "above"
                box.reason = (
                    f"W_kappa (block {block.name}) is unbounded: {block.coordinate_names[i]} is unbounded "
                    f"{word} (a ray of W projects onto it), so W_kappa has no finite vertex set"
                )
                return box
            if not res.optimal:
                box.status = SetStatus.ERROR
                box.reason = f"LP failed ({res.status.value}) on the bounding box"
                return box
            v = res.point[block.projection]
            (lower if sign > 0 else upper)[i] = v[i]
            box.points.append(v)
            box.witnesses.append(res.point)
    return box


# ----------------------------------------------------------------------------------- affine hull


@dataclass
class AffineHull:
    """``aff(W_kappa) = {v : Q v = r}``; ``origin + span(basis)`` in normalised coordinates.

    Normalised coordinates are ``w = (v - lower) / scale`` (unit bounding box).  Every equation
    ``Q[i] v = r[i]`` was confirmed by a min and a max LP (``checks[i] = (min, max)`` of ``Q[i] v``).
    """

    origin: np.ndarray
    basis: np.ndarray
    Q: np.ndarray
    r: np.ndarray
    checks: np.ndarray
    lps: int

    @property
    def dim(self) -> int:
        return self.basis.shape[1]


def _span(points: np.ndarray, origin: np.ndarray, tol: float) -> np.ndarray:
    """Orthonormal basis of ``span(points - origin)`` (columns), numerical rank with ``tol``."""
    D = points - origin
    if D.shape[0] == 0:
        return np.zeros((points.shape[1], 0))
    _, s, Vt = np.linalg.svd(D, full_matrices=False)
    rank = int(np.sum(s > tol * max(1.0, s[0] if len(s) else 1.0)))
    return Vt[:rank].T


def _complement(basis: np.ndarray, n: int) -> np.ndarray:
    if basis.shape[1] == 0:
        return np.eye(n)
    Qf, _ = np.linalg.qr(basis, mode="complete")
    return Qf[:, basis.shape[1] :]


def affine_hull(
    block: Block,
    lp: LinearProgram,
    box: BoundingBox,
    scale: np.ndarray,
    tol: float,
    points: list[np.ndarray],
    witnesses: list[np.ndarray],
) -> AffineHull:
    """Affine hull of W_kappa by LPs along directions orthogonal to the current hull.

    Starting from the span of the known points, every unit direction q orthogonal to it is tested with
    ``min q^T w`` and ``max q^T w``: if both equal ``q^T origin`` (within ``tol``, normalised units) the
    set lies in that hyperplane; otherwise the optimum is a new affinely independent point (appended to
    ``points``/``witnesses``) and the span grows.  Ends with a complement whose every direction is
    confirmed.
    """
    n = block.dim_v
    lower = box.lower
    W = np.array([(p - lower) / scale for p in points])
    origin = W[0]
    basis = _span(W, origin, tol)
    lps = 0
    while True:
        comp = _complement(basis, n)
        grown = False
        checks = []
        for q in comp.T:
            target = float(q @ origin)
            values = []
            for sign in (1.0, -1.0):
                res = lp.solve(block.cost_on_v(sign * q / scale))
                lps += 1
                if not res.optimal:
                    raise LPFailedError(f"affine hull LP failed: {res.status.value}")
                v = res.point[block.projection]
                w = (v - lower) / scale
                values.append(float(q @ w))
                if abs(q @ w - target) > tol:
                    points.append(v)
                    witnesses.append(res.point)
                    W = np.vstack([W, w])
                    basis = _span(W, origin, tol)
                    grown = True
                    break
            if grown:
                break
            checks.append((values[0], values[1]))
        if not grown:
            break
    # Equations in original coordinates: q^T (v - lower)/scale = q^T origin.
    Q = comp.T / scale[None, :]
    r = comp.T @ origin + Q @ lower
    return AffineHull(origin, basis, Q, r, np.array(checks).reshape(-1, 2), lps)


@dataclass
class Chart:
    """k coordinates ``y = w[cols]`` of the affine hull, ``w = (v - lower) / scale`` (unit box).

    On the hull ``w = origin + G (y - origin[cols])``; when the hull is full-dimensional ``cols`` is
    every coordinate and ``G`` the identity.
    """

    lower: np.ndarray
    scale: np.ndarray
    origin: np.ndarray
    cols: np.ndarray
    G: np.ndarray

    @classmethod
    def of(cls, box: BoundingBox, scale: np.ndarray, hull: AffineHull) -> Chart:
        n, k = hull.basis.shape
        if k == n:
            return cls(box.lower, scale, hull.origin, np.arange(n), np.eye(n))
        _, _, piv = scipy.linalg.qr(hull.basis.T, pivoting=True)
        cols = np.sort(piv[:k])
        G = hull.basis @ np.linalg.inv(hull.basis[cols])
        return cls(box.lower, scale, hull.origin, cols, G)

    @property
    def k(self) -> int:
        return len(self.cols)

    def point(self, y: np.ndarray) -> np.ndarray:
        """v (original units) of the chart point y."""
        return self.lower + self.scale * (self.origin + self.G @ (y - self.origin[self.cols]))

    def cost(self, a: np.ndarray) -> tuple[np.ndarray, float]:
        """``(c, c0)`` with ``a . y = c . v + c0`` on the hull."""
        c = np.zeros(len(self.lower))
        c[self.cols] = a / self.scale[self.cols]
        return c, float(-(c @ self.lower))

    def normal(self, n_v: np.ndarray) -> np.ndarray:
        """The chart normal ``a`` with ``a . y = n_v . v + constant`` on the hull."""
        return self.G.T @ (self.scale * n_v)
