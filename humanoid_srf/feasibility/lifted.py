"""The lifted feasible set W (3) of one block of a constraint set, and rigorous maxima over it.

Every proof of (6) ends in LPs over W (``{z = (x, U) : E x + F U <= d}``): the witness and the
containment proofs maximise a row of time t+1 over W of time t, the vertex enumeration maximises
facet normals.  :class:`LiftedSet` holds one HiGHS model of W (primal simplex: only the cost changes
between solves, so every solve starts from the last optimal basis) and answers :meth:`maximum` with a
*rigorous* upper bound, from the LP's dual certificate: for any ``lambda >= 0`` and every ``z`` in W,

    c^T z  =  lambda^T A z + (c - A^T lambda)^T z  <=  lambda^T d + sum_j |c - A^T lambda|_j max|z_j|,

with ``max|z_j|`` over W from LPs of its own (:meth:`z_bounds`, also the structural check: W empty,
or unbounded along a coordinate).  The bound holds whatever the solver's tolerances; only the float
evaluation of the sums is assumed (a relative ``1e-14`` is added).  Answers are memoised by the cost
vector, so a row asked for twice (two transitions leaving the same set, or a mirrored transition) costs
one LP.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.feasibility.lp import SOLVER_TOLERANCE, LinearProgram, LPFailedError, LPResult, LPStatus
from humanoid_srf.tolerances import STRICT_LP_TOL

__all__ = ["LiftedSet", "Maximum", "MirroredSet", "SetStatus"]

#: Relative float rounding allowed in the evaluation of a dual bound (a few ulps of the sums).
SUM_EPS = 1e-14
#: HiGHS feasibility tolerance of :meth:`LiftedSet.refined_maximum`: a hot-started solve at the
#: default 1e-9 can stop at a dual whose bound is 1e-10 to 1e-9 above the optimum (measured on the
#: containment LPs of a tight transition), as large as the verdict tolerance
#: (:data:`~humanoid_srf.tolerances.STRICT_LP_TOL`).
STRICT_TOLERANCE = STRICT_LP_TOL


class SetStatus:
    """Outcome labels of the structural checks of W and W_kappa."""

    BOUNDED = "bounded"
    EMPTY = "empty"
    UNBOUNDED = "unbounded"
    ERROR = "error"


@dataclass(frozen=True)
class Maximum:
    """``max c^T z`` over W: ``bound`` a rigorous upper bound, ``value`` the LP's optimal value
    (``bound >= value``), ``z`` an optimal basic solution (a point of W within the LP tolerance).
    An unbounded maximum has ``bound = value = inf`` and no ``z``."""

    bound: float
    value: float
    z: np.ndarray | None


@dataclass
class LiftedSet:
    """W of one block: rows ``A z <= d`` with ``z = (x_b, U_b)``, ``n_state`` state coordinates first.

    Attributes:
        A, d: the rows (equalities as two rows).
        n_state: how many leading coordinates of z are the state x_b.
        tolerance: HiGHS feasibility tolerance of the LP.
    """

    A: np.ndarray
    d: np.ndarray
    n_state: int
    tolerance: float = SOLVER_TOLERANCE
    _lp: LinearProgram | None = field(default=None, repr=False)
    _zmax: np.ndarray | None = field(default=None, repr=False)
    _points: list[np.ndarray] = field(default_factory=list, repr=False)
    _memo: dict[bytes, Maximum] = field(default_factory=dict, repr=False)
    _raw: dict[bytes, Maximum] = field(default_factory=dict, repr=False)
    _status: tuple[str, str] | None = field(default=None, repr=False)
    _strict: LinearProgram | None = field(default=None, repr=False)
    _given: bool = field(default=False, repr=False)

    @property
    def n_z(self) -> int:
        return self.A.shape[1]

    @property
    def lp(self) -> LinearProgram:
        """The HiGHS model of W (created on first use; shared by every LP over this set)."""
        if self._lp is None:
            self._lp = LinearProgram(self.A, self.d, strategy="primal", tolerance=self.tolerance)
        return self._lp

    @property
    def solves(self) -> int:
        """LP solves on this set's models so far (whichever proof or transition asked)."""
        return sum(lp.solves for lp in (self._lp, self._strict) if lp is not None)

    def solve(self, cost: np.ndarray) -> LPResult:
        """``min cost^T z`` over W; the raw :class:`~humanoid_srf.feasibility.lp.LPResult`."""
        return self.lp.solve(cost)

    def status(self) -> tuple[str, str]:
        """``(status, reason)``: :class:`SetStatus` of W (``bounded`` also when a coordinate of U, not
        of the state, is unbounded: see :meth:`unbounded_columns`); one LP when the bounds were given
        (:meth:`assume_bounds`), else those of :meth:`z_bounds`."""
        if self._status is None:
            if self._zmax is not None:
                self._feasible_point()
            else:
                self.z_bounds()
        assert self._status is not None
        return self._status

    def _feasible_point(self) -> None:
        """One LP with zero cost: W empty, or a first point of it."""
        first = self.solve(np.zeros(self.n_z))
        if first.status is LPStatus.INFEASIBLE:
            self._status = (SetStatus.EMPTY, "W is empty: no (x, U) satisfies (2)")
        elif not first.optimal:
            self._status = (SetStatus.ERROR, f"LP failed ({first.status.value}) on W")
        else:
            self._status = (SetStatus.BOUNDED, "")
            self._points.append(first.point)

    def z_bounds(self) -> np.ndarray:
        """``max |z_j|`` over W per coordinate: the bounds given (:meth:`assume_bounds`), else 2 LPs
        each (``inf`` where unbounded), computed once.  An empty W gives zeros and the status ``empty``."""
        if self._zmax is not None:
            return self._zmax
        n = self.n_z
        out = np.zeros(n)
        first = self.solve(np.zeros(n))
        if first.status is LPStatus.INFEASIBLE:
            self._status = (SetStatus.EMPTY, "W is empty: no (x, U) satisfies (2)")
            self._zmax = out
            return out
        for j in range(n):
            for sign in (1.0, -1.0):
                e = np.zeros(n)
                e[j] = -sign
                res = self.solve(e)
                if res.status is LPStatus.UNBOUNDED:
                    out[j] = np.inf
                elif not res.optimal:
                    self._status = (SetStatus.ERROR, f"LP failed ({res.status.value}) on the bounds of W")
                    out[j] = np.inf
                else:
                    out[j] = max(out[j], abs(float(res.point[j])))
                    self._points.append(res.point)
        if self._status is None:
            self._status = (SetStatus.BOUNDED, "")
        self._zmax = out
        return out

    def assume_bounds(self, zmax: np.ndarray) -> None:
        """Take ``|z_j| <= zmax_j`` on W as known (e.g. solved at another tolerance, or
        :func:`~humanoid_srf.constraints.variable_bounds`, derived from the regions): no LP is spent on
        the bounds.  Every LP solution is checked against them; one beyond them (a bound that was
        wrong) makes the set solve its own bounds instead."""
        self._zmax = np.asarray(zmax, dtype=float)
        self._given = True

    def unbounded_columns(self) -> np.ndarray:
        """Indices of the coordinates of z along which W is unbounded."""
        return np.flatnonzero(~np.isfinite(self.z_bounds()))

    def point(self) -> np.ndarray:
        """A point of W (an optimum of the first LP); raises when W is empty."""
        self.status()
        if not self._points:
            raise LPFailedError("W has no point")
        return self._points[0]

    def maximum(self, cost: np.ndarray) -> Maximum:
        """``max cost^T z`` over W with its rigorous upper bound (module docstring); memoised."""
        key = (np.ascontiguousarray(cost, dtype=float) + 0.0).tobytes()  # -0.0 and 0.0: one cost
        cached = self._memo.get(key)
        if cached is None:
            cached = self._memo[key] = self._maximum(np.asarray(cost, dtype=float))
        return cached

    def lp_maximum(self, cost: np.ndarray) -> Maximum:
        """``max cost^T z`` by the LP alone: its value and maximiser, no rigorous bound (``bound`` is the
        LP value), for proposals that are decided otherwise; memoised (a rigorous :meth:`maximum` of
        the same cost answers it too)."""
        key = (np.ascontiguousarray(cost, dtype=float) + 0.0).tobytes()
        cached = self._memo.get(key) or self._raw.get(key)
        if cached is not None:
            return cached
        res = self.solve(-np.asarray(cost, dtype=float))
        if res.status is LPStatus.UNBOUNDED:
            found = Maximum(np.inf, np.inf, None)
        elif not res.optimal:
            raise LPFailedError(f"LP over W failed ({res.status.value})")
        else:
            found = Maximum(-float(res.value), -float(res.value), res.z)
        self._raw[key] = found
        return found

    def refined_maximum(self, cost: np.ndarray) -> Maximum:
        """:meth:`maximum`, solved again from scratch at :data:`STRICT_TOLERANCE` on a model of its own:
        the tighter of the two rigorous bounds (for a bound that decides a proof by less than the LP
        tolerance)."""
        first = self.maximum(cost)
        if self._strict is None:
            self._strict = LinearProgram(self.A, self.d, strategy="primal", tolerance=STRICT_TOLERANCE)
        res = self._strict.solve(-np.asarray(cost, dtype=float), cold=True)
        if not res.optimal:
            return first
        again = self._bound(np.asarray(cost, dtype=float), res, self._strict)
        return again if again.bound < first.bound else first

    def _maximum(self, c: np.ndarray) -> Maximum:
        res = self.solve(-c)
        if res.status is LPStatus.UNBOUNDED:
            return Maximum(np.inf, np.inf, None)
        if not res.optimal:
            raise LPFailedError(f"LP over W failed ({res.status.value})")
        return self._bound(c, res, self.lp)

    def _bound(self, c: np.ndarray, res: LPResult, lp: LinearProgram) -> Maximum:
        """The rigorous bound of the module docstring from ``lp``'s optimal solve ``res`` of ``min -c``."""
        if (
            self._given
            and self._zmax is not None
            and np.any(np.abs(res.point) > self._zmax * (1.0 + 1e-9) + 1e-9)
        ):
            self._zmax, self._given = None, False  # a point beyond the assumed bounds: solve them
            self._status = None
        value = -float(res.value)
        lam = np.maximum(-lp.row_duals(), 0.0)  # before any other solve on this model
        zmax = self.z_bounds()
        dual = self._dual_bound(c, lam, zmax)
        polished = _polished_duals(self.A, c, lam)
        if polished is not None:
            dual = min(dual, self._dual_bound(c, polished, zmax))
        return Maximum(max(dual, value), value, res.z)

    def _dual_bound(self, c: np.ndarray, lam: np.ndarray, zmax: np.ndarray) -> float:
        """``lam . d + sum |c - A^T lam| max|z|`` (module docstring), for any ``lam >= 0``."""
        residual = np.abs(c - self.A.T @ lam)
        with np.errstate(invalid="ignore"):
            slack = float(np.sum(np.where(residual > 0.0, residual * zmax, 0.0)))
        return float(lam @ self.d) + slack + SUM_EPS * (float(np.sum(np.abs(lam * self.d))) + 1.0)


def _polished_duals(A: np.ndarray, c: np.ndarray, lam: np.ndarray) -> np.ndarray | None:
    """The duals of the rows HiGHS made active, solved again by least squares (``A_B^T lam_B = c``)
    and clipped at 0 (any ``lam >= 0`` gives a valid bound): HiGHS stops at a dual feasibility
    tolerance of ~1e-9, which times ``max|z|`` loosens the bound by up to 1e-7; the polished duals
    leave a residual of ~1e-15.  None when no row is active."""
    active = np.flatnonzero(lam > 0.0)
    if not len(active):
        return None
    solution, *_ = np.linalg.lstsq(A[active].T, c, rcond=None)
    out = np.zeros_like(lam)
    out[active] = np.maximum(solution, 0.0)
    return out


@dataclass
class MirroredSet:
    """W of the other support side: ``{z : A diag(signs) z <= d}`` for the rows of ``base``, i.e. the
    mirror image (``y -> -y``) of ``base``.  Every answer is ``base``'s, its points mirrored: the LPs of
    one side serve both (the rows of the two sides are bit-identical up to the signs, which
    :class:`~humanoid_srf.feasibility.library.SetLibrary` checks before it pairs two sets)."""

    base: LiftedSet
    signs: np.ndarray

    @property
    def n_state(self) -> int:
        return self.base.n_state

    @property
    def n_z(self) -> int:
        return self.base.n_z

    @property
    def solves(self) -> int:
        """The solves of ``base``'s model (where this set's LPs run)."""
        return self.base.solves

    def status(self) -> tuple[str, str]:
        return self.base.status()

    def z_bounds(self) -> np.ndarray:
        return self.base.z_bounds()

    def unbounded_columns(self) -> np.ndarray:
        return self.base.unbounded_columns()

    def point(self) -> np.ndarray:
        return self.base.point() * self.signs

    def maximum(self, cost: np.ndarray) -> Maximum:
        return self._mirror(self.base.maximum(np.asarray(cost, dtype=float) * self.signs))

    def refined_maximum(self, cost: np.ndarray) -> Maximum:
        return self._mirror(self.base.refined_maximum(np.asarray(cost, dtype=float) * self.signs))

    def lp_maximum(self, cost: np.ndarray) -> Maximum:
        return self._mirror(self.base.lp_maximum(np.asarray(cost, dtype=float) * self.signs))

    def _mirror(self, found: Maximum) -> Maximum:
        return Maximum(found.bound, found.value, None if found.z is None else found.z * self.signs)
