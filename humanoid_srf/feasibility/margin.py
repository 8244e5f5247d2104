"""The margin LP: property (6) at one point, in the spirit of the paper's LP (8).

For a point ``v = (x, kappa)`` of W_kappa at time t the successor is ``x_next = M v + c`` (1) and

    margin(v) = min_{U', s} s   s.t.   E' x_next + F' U' <= d' + s 1        (uniform relaxation)

over all rows of time t+1 (equalities as two rows, so ``margin >= 0`` whenever there are equalities).
The value reported is the largest row residual at the U' found: an upper bound of the LP's minimum
that the solver's feasibility tolerance cannot lower (refined on its active rows; above 1e-11 m
solved again by the primal simplex, the least residual kept).  ``x_next in X_{t+1}`` (5) iff
``margin(v) <= 0``; a positive margin is the distance, in metres (the unit of every row), by which
the least-violated U' misses the constraints of t+1.  Unlike "(8) has a solution", the margin is a
number that shows how close to failing a transition is.
"""

from __future__ import annotations

import numpy as np

from humanoid_srf.feasibility.exact_lp import ExactMargin, ExactRows, exact_margin
from humanoid_srf.feasibility.lp import LinearProgram, LPFailedError, LPResult, LPStatus
from humanoid_srf.tolerances import STRICT_LP_TOL

#: The margin is the residual at the U' found; when it exceeds the LP value by more than this [m]
#: (a hot-started basis infeasible beyond HiGHS's scaled tolerance) the LP is solved again cold.
RESOLVE_GAP = 1e-10
#: A margin above this [m] is solved once more, by the primal simplex from scratch (the least residual
#: of the two is kept): the dual simplex can stop at a basis whose value is far above the optimum
#: (measured: 7.6e-10 and 2.0e-8 m where the optimum is ~1e-11 m), too close to or above the verdict
#: tolerance 1e-9 m.
COLD_ABOVE = 1e-11
#: Rows whose residual is within this [m] of the LP value count as active when a solution is refined.
POLISH_BAND = 1e-8
#: Margins within this [m] above the verdict tolerance are decided exactly (:meth:`MarginLP.exact`):
#: the floating-point residual can sit above the optimum by the solver's tolerance (1e-9) and, after a
#: stalled simplex, by 2e-8 m (measured); a margin above ``tol + EXACT_BAND`` is a violation whatever
#: the rounding, and its counterexample is re-checked on the full rows anyway.
EXACT_BAND = 1e-6
#: HiGHS's feasibility tolerances for the last basis tried by :meth:`MarginLP.exact`: at the default
#: 1e-9 neither simplex always stops at an exactly optimal basis of a margin LP with no slack (measured:
#: 1.43e-9 m where the optimum is 9.74e-10 m); at 1e-10 it did, on every case tried; tighter (1e-11)
#: HiGHS returned primal-infeasible bases (:data:`~humanoid_srf.tolerances.STRICT_LP_TOL`).
STRICT_TOLERANCE = STRICT_LP_TOL


class _PrimalFallback:
    """The margin LP again, by the primal simplex from scratch: measured on a rotated-regions
    transition, the hot- and cold-started dual simplex both stopped at 2.0e-8 m where the optimum is
    2.3e-12 m (scipy agrees); the primal simplex found it."""

    def __init__(self, A: np.ndarray, cost: np.ndarray) -> None:
        self.lp = LinearProgram(A, np.zeros(A.shape[0]), cost=cost, strategy="primal")

    def solve_from_scratch(self, rhs: np.ndarray) -> LPResult:
        self.lp.set_row_upper(rhs)
        return self.lp.solve(cold=True)


class MarginLP:
    """``min s`` over ``F' U' - s <= d' - E' x_next``; hot-started (dual simplex) across points.

    Args:
        E_next, F_next, d_next: rows of time t+1 (inequality form).
        M, c: successor map ``x_next = M v + c``.
    """

    def __init__(
        self, E_next: np.ndarray, F_next: np.ndarray, d_next: np.ndarray, M: np.ndarray, c: np.ndarray
    ) -> None:
        self.E_next, self.d_next = np.asarray(E_next, float), np.asarray(d_next, float)
        self.F_next = np.asarray(F_next, float)
        self.M, self.c = np.asarray(M, float), np.asarray(c, float)
        n_u = F_next.shape[1]
        A = np.hstack([F_next, -np.ones((F_next.shape[0], 1))])
        cost = np.zeros(n_u + 1)
        cost[-1] = 1.0
        self.n_u = n_u
        self._lp = LinearProgram(A, self.d_next.copy(), cost=cost, strategy="dual")
        self._A, self._cost = A, cost
        self._primal: _PrimalFallback | None = None
        self._strict_lp: LinearProgram | None = None
        self._rational: ExactRows | None = None

    @property
    def solves(self) -> int:
        return self._lp.solves

    def successor(self, v: np.ndarray) -> np.ndarray:
        return self.M @ v + self.c

    def solve(self, v: np.ndarray) -> tuple[float, np.ndarray]:
        """``(margin, U')`` at ``v``; ``U'`` attains the margin.  Raises :class:`LPFailedError` if the LP
        fails (it is always feasible, and bounded below when t+1 has equality rows or bounded
        constraints)."""
        return self.solve_state(self.successor(v))

    def solve_state(self, x_next: np.ndarray) -> tuple[float, np.ndarray]:
        """``(margin, U')`` at the state ``x_next`` of t+1 (e.g. a disturbed successor ``M v + c + w``);
        see :meth:`solve`."""
        rhs = self.d_next - self.E_next @ x_next
        self._lp.set_row_upper(rhs)
        res = self._lp.solve()
        if res.status is LPStatus.UNBOUNDED:
            return float("-inf"), np.zeros(self.n_u)
        if not res.optimal:
            raise LPFailedError(f"margin LP failed ({res.status.value})")
        if not len(rhs):
            return res.value, res.point[:-1]
        U_next, residual = self._polished(res.point[:-1], res.value, rhs)
        if residual > min(res.value + RESOLVE_GAP, COLD_ABOVE):  # the dual simplex may have stalled
            again = self._fallback().solve_from_scratch(rhs)
            if again.optimal:
                U_next, residual = min(
                    (U_next, residual), self._polished(again.point[:-1], again.value, rhs), key=lambda p: p[1]
                )
        return residual, U_next

    def _fallback(self) -> _PrimalFallback:
        if self._primal is None:
            self._primal = _PrimalFallback(self._A, self._cost)
        return self._primal

    def _polished(self, U_next: np.ndarray, value: float, rhs: np.ndarray) -> tuple[np.ndarray, float]:
        """The better of U' and its iterative refinement, with its residual.  When the residual exceeds
        the LP value by more than :data:`RESOLVE_GAP`, the rows active at U' (residual within
        :data:`POLISH_BAND` of the value) are solved again as ``F' U' - s = rhs`` by least squares."""
        U_next, residual = self._residual(U_next, rhs)
        if residual <= value + RESOLVE_GAP:
            return U_next, residual
        active = self.F_next @ U_next - rhs >= value - POLISH_BAND
        A = np.hstack([self.F_next[active], -np.ones((int(active.sum()), 1))])
        sol, *_ = np.linalg.lstsq(A, rhs[active], rcond=None)
        return min((U_next, residual), self._residual(sol[:-1], rhs), key=lambda p: p[1])

    def _residual(self, U_next: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, float]:
        """``U'`` and the largest residual of the rows of t+1 at it: a relaxation that U' attains, hence
        an upper bound of the margin that the solver's tolerances cannot lower."""
        return U_next, float(np.max(self.F_next @ U_next - rhs))

    def exact(self, v: np.ndarray) -> ExactMargin | None:
        """Exact bounds of the margin at ``v`` (:mod:`~humanoid_srf.feasibility.exact_lp`), at the
        optimal bases of the hot-started dual simplex, the primal simplex from scratch and, if neither
        basis is exactly optimal, the dual simplex from scratch at :data:`STRICT_TOLERANCE` (the
        tightest of each bound kept); None when no solve gives a basis."""
        rhs = self.d_next - self.E_next @ self.successor(v)
        upper, lower, found = float("inf"), float("-inf"), False
        models = ((lambda: self._lp, False), (lambda: self._fallback().lp, True), (self._strict, True))
        for model, cold in models:  # the other models are built only when the first basis is not exact
            lp = model()
            lp.set_row_upper(rhs)
            if not lp.solve(cold=cold).optimal:
                continue
            bound = exact_margin(self._exact_rows(), v, *lp.basis())
            if bound is not None:
                found, upper, lower = True, min(upper, bound.upper), max(lower, bound.lower)
                if ExactMargin(upper, lower).exact:
                    break
        return ExactMargin(upper, lower) if found else None

    def _exact_rows(self) -> ExactRows:
        if self._rational is None:
            self._rational = ExactRows.of(self.E_next, self.F_next, self.d_next, self.M, self.c)
        return self._rational

    def _strict(self) -> LinearProgram:
        if self._strict_lp is None:
            self._strict_lp = LinearProgram(
                self._A, self.d_next, cost=self._cost, strategy="dual", tolerance=STRICT_TOLERANCE
            )
        return self._strict_lp

    def margins(self, V: np.ndarray, exact_above: float | None = None) -> np.ndarray:
        """Margins at every row of ``V``; a margin above ``exact_above`` [m] (the verdict tolerance) is
        replaced by its exact upper bound (:meth:`exact`) when that is lower, if it is within
        :data:`EXACT_BAND` of it: near the tolerance the floating-point residual cannot tell a violation
        from the solver's rounding."""
        margins = np.array([self.solve(v)[0] for v in V])
        if exact_above is None:
            return margins
        for i in np.flatnonzero((margins > exact_above) & (margins <= exact_above + EXACT_BAND)):
            bound = self.exact(V[i])
            if bound is not None:
                margins[i] = min(margins[i], bound.upper)
        return margins
