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

from humanoid_srf.feasibility.lp import LinearProgram, LPFailedError, LPResult, LPStatus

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


class _PrimalFallback:
    """The margin LP again, by the primal simplex from scratch: measured on a rotated-regions
    transition, the hot- and cold-started dual simplex both stopped at 2.0e-8 m where the optimum is
    2.3e-12 m (scipy agrees); the primal simplex found it."""

    def __init__(self, A: np.ndarray, cost: np.ndarray) -> None:
        self._lp = LinearProgram(A, np.zeros(A.shape[0]), cost=cost, strategy="primal")

    def solve_from_scratch(self, rhs: np.ndarray) -> LPResult:
        self._lp.set_row_upper(rhs)
        return self._lp.solve(cold=True)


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
            return res.value, res.z[:-1]
        U_next, residual = self._polished(res.z[:-1], res.value, rhs)
        if residual > min(res.value + RESOLVE_GAP, COLD_ABOVE):  # the dual simplex may have stalled
            again = self._fallback().solve_from_scratch(rhs)
            if again.optimal:
                U_next, residual = min(
                    (U_next, residual), self._polished(again.z[:-1], again.value, rhs), key=lambda p: p[1]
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

    def margins(self, V: np.ndarray) -> np.ndarray:
        """Margins at every row of ``V``."""
        return np.array([self.solve(v)[0] for v in V])
