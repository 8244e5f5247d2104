"""The margin LP decided in exact rational arithmetic, at the basis HiGHS found.

The floating-point margin (:mod:`~humanoid_srf.feasibility.margin`) is the largest row residual at the
``U'`` HiGHS returned: an upper bound, but one computed in floating point, and one that cannot get
below the solver's own feasibility tolerance (1e-9).  A transition whose worst vertex has no slack at
all (the successor lands exactly on the boundary of X_{t+1}) then reports margins of a few 1e-10 m
to 1.4e-9 m, around the verdict tolerance, and its verdict is decided by rounding noise.

Here the LP ``min s  s.t.  F' U' - s 1 <= rhs`` (rhs = d' - E' (M v + c), the rows of t+1) is solved
*exactly* at the optimal basis of HiGHS: the basis's active rows (and the non-basic columns at their
bound) form a square system, solved over the rationals with FLINT (``python-flint``'s ``fmpq_mat``),
from the float data taken as exact rationals (every double is one).  Then

* the largest residual of *every* row at that exact ``U'`` is an exact upper bound of the margin
  (``(U', max residual)`` is a feasible point of the LP), whatever the basis; and
* the same basis's dual ``y`` (``A_B^T y = -c``), when ``y >= 0``, is an exact dual certificate: the
  margin is at least ``-rhs_B . y``.  With both, the margin is known exactly.

The bounds are returned as floats rounded outwards (upper bound up, lower bound down), so the verdict
``margin <= tol`` taken on them is the exact verdict for the data as given.  The one approximation
left is the vertex ``v`` itself, given as doubles (the exact coupled enumeration rounds its rational
vertices to the nearest double, an error of ~1e-17 m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np

__all__ = ["ExactMargin", "ExactRows", "exact_margin"]


@dataclass(frozen=True)
class ExactMargin:
    """Exact bounds of the margin LP at one point [m]: ``lower <= margin <= upper`` (``lower`` is
    ``-inf`` when the basis is not dual feasible, i.e. not exactly optimal)."""

    upper: float
    lower: float

    @property
    def exact(self) -> bool:
        """True when the basis is exactly optimal: ``lower == upper`` up to the outward rounding."""
        return math.nextafter(self.lower, math.inf) >= self.upper


_ZERO = flint.fmpq(0)


def _q(x: float) -> flint.fmpq:
    if not x:
        return _ZERO  # most entries of the rows are zeros: one shared rational
    n, d = float(x).as_integer_ratio()
    return flint.fmpq(n, d)


def _qmat(a: np.ndarray) -> flint.fmpq_mat:
    a = np.atleast_2d(np.asarray(a, dtype=float))
    return flint.fmpq_mat(a.shape[0], a.shape[1], [_q(x) for x in a.ravel().tolist()])


def _fraction(q: flint.fmpq) -> Fraction:
    return Fraction(int(q.p), int(q.q))


def _round(q: flint.fmpq, up: bool) -> float:
    """``q`` as the nearest double on the safe side (above when ``up``, below otherwise)."""
    exact = _fraction(q)
    f = float(exact)
    if up and Fraction(f) < exact:
        f = math.nextafter(f, math.inf)
    if not up and Fraction(f) > exact:
        f = math.nextafter(f, -math.inf)
    return f


def _column(m: flint.fmpq_mat) -> list[flint.fmpq]:
    return [m[i, 0] for i in range(m.nrows())]


@dataclass
class ExactRows:
    """The rows of t+1 and the successor map of a margin LP as exact rationals, converted once and
    kept by :class:`~humanoid_srf.feasibility.margin.MarginLP` for every exact solve at its points."""

    A: list[list[flint.fmpq]]
    A_mat: flint.fmpq_mat
    E_next: flint.fmpq_mat
    d_next: flint.fmpq_mat
    M: flint.fmpq_mat
    c: flint.fmpq_mat
    n_u: int

    @classmethod
    def of(
        cls, E_next: np.ndarray, F_next: np.ndarray, d_next: np.ndarray, M: np.ndarray, c: np.ndarray
    ) -> ExactRows:
        A = np.hstack([np.asarray(F_next, float), -np.ones((F_next.shape[0], 1))])
        return cls(
            A=[[_q(x) for x in row] for row in A.tolist()],
            A_mat=_qmat(A),
            E_next=_qmat(E_next),
            d_next=_qmat(np.reshape(d_next, (-1, 1))),
            M=_qmat(M),
            c=_qmat(np.reshape(c, (-1, 1))),
            n_u=F_next.shape[1],
        )


def exact_margin(
    rows: ExactRows, v: np.ndarray, active_rows: np.ndarray, nonbasic_cols: np.ndarray
) -> ExactMargin | None:
    """Exact bounds of ``min s  s.t.  F' U' - s 1 <= d' - E' (M v + c)`` at a basis (module docstring).

    Args:
        rows: the LP's data as rationals (:meth:`ExactRows.of`, as in :class:`~.margin.MarginLP`).
        v: the point.
        active_rows: indices of the rows non-basic at their upper bound.
        nonbasic_cols: indices of the columns of ``(U', s)`` non-basic (at 0: every column is free).

    Returns None when the rows and columns given do not make a square non-singular system (not a basis).
    """
    n_u = rows.n_u
    active_rows = np.asarray(active_rows, dtype=int)
    nonbasic_cols = np.asarray(nonbasic_cols, dtype=int)
    if len(active_rows) + len(nonbasic_cols) != n_u + 1:
        return None
    x_next = rows.M * _qmat(np.reshape(v, (-1, 1))) + rows.c
    rhs = _column(rows.d_next - rows.E_next * x_next)
    zero, one = flint.fmpq(0), flint.fmpq(1)
    units = [[one if j == col else zero for j in range(n_u + 1)] for col in nonbasic_cols]
    entries = [x for i in active_rows for x in rows.A[i]] + [x for row in units for x in row]
    square = flint.fmpq_mat(n_u + 1, n_u + 1, entries)
    if square.rank() < n_u + 1:
        return None
    b = flint.fmpq_mat(n_u + 1, 1, [rhs[i] for i in active_rows] + [zero] * len(nonbasic_cols))
    z = square.solve(b)
    residuals = _column(rows.A_mat * z)  # F' U' - s at the exact basic solution
    upper = max(r - rhs[i] for i, r in enumerate(residuals)) + z[n_u, 0]  # the largest F' U' - rhs
    cost = flint.fmpq_mat(n_u + 1, 1, [zero] * n_u + [flint.fmpq(-1)])
    # Dual of the basis: A_B^T y_B + (unit rows)^T mu = -cost; y_B >= 0 on the active rows.
    y = _column(square.transpose().solve(cost))
    lower = -math.inf
    n_rows = len(active_rows)
    if all(yi >= 0 for yi in y[:n_rows]) and all(mu == 0 for mu in y[n_rows:]):  # free columns: mu = 0
        dual_value = -sum((rhs[i] * yi for i, yi in zip(active_rows, y, strict=False)), flint.fmpq(0))
        lower = _round(dual_value, False)
    return ExactMargin(upper=_round(upper, True), lower=lower)
