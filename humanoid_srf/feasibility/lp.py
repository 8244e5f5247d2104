"""A thin HiGHS (``highspy``) wrapper for the many small LPs of the verifier.

One :class:`LinearProgram` holds one model ``min cost^T z  s.t.  row_lower <= A z <= row_upper,
col_lower <= z <= col_upper`` in a :class:`highspy.Highs` instance, solved by the dual simplex with
presolve off, so that a re-solve after :meth:`LinearProgram.set_cost` or :meth:`LinearProgram.set_row_upper`
starts from the previous optimal basis (hot start) and the answer is always a *basic* solution, i.e. a
vertex of the feasible set when it is bounded (Section III of the paper).

No global state: every instance owns its solver.  Only one thread is used per instance: setting
``threads`` on a second instance made its later ``run()`` calls return "Not Set" (measured with highspy
1.11).
"""

from __future__ import annotations

import enum
import os
import sys
from dataclasses import dataclass

import highspy
import numpy as np

from humanoid_srf.errors import HumanoidSRFError

#: Primal/dual feasibility tolerance given to HiGHS (its default is 1e-7).
SOLVER_TOLERANCE = 1e-9


#: HiGHS ``simplex_strategy`` values.
_STRATEGY = {"dual": 1, "primal": 4}


class LPFailedError(HumanoidSRFError, RuntimeError):
    """An LP of the verifier that should have an optimum did not get one (HiGHS gave up: a problem
    too large or ill-conditioned).  :func:`~humanoid_srf.feasibility.verify.certify_transition` turns
    it into the verdict ``error`` of that transition; it never escapes :func:`certify`."""


class LPStatus(enum.Enum):
    OPTIMAL = "optimal"
    INFEASIBLE = "infeasible"
    UNBOUNDED = "unbounded"
    ERROR = "error"


@dataclass(frozen=True)
class LPResult:
    """Outcome of one solve: ``z`` (basic optimal solution) and ``value`` are set when ``OPTIMAL``."""

    status: LPStatus
    value: float
    z: np.ndarray | None

    @property
    def optimal(self) -> bool:
        return self.status is LPStatus.OPTIMAL

    @property
    def point(self) -> np.ndarray:
        """``z`` of an optimal solve; raises :class:`LPFailedError` when there is none (the solve was
        not ``OPTIMAL``)."""
        if self.z is None:
            raise LPFailedError(f"the LP has no optimal point ({self.status.value})")
        return self.z


_STATUS = {
    highspy.HighsModelStatus.kOptimal: LPStatus.OPTIMAL,
    highspy.HighsModelStatus.kInfeasible: LPStatus.INFEASIBLE,
    highspy.HighsModelStatus.kUnbounded: LPStatus.UNBOUNDED,
}


def new_highs() -> highspy.Highs:
    """A silent :class:`highspy.Highs` instance.

    HiGHS 1.16 prints its banner to the C-level stdout when the first instance of a process is created,
    before any option can be set; that would corrupt the verifier's stdout (tables, JSON).  The
    construction therefore runs with file descriptor 1 pointed at ``os.devnull``.
    """
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            h = highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
    h.setOptionValue("output_flag", False)
    return h


class LinearProgram:
    """``min cost^T z`` over ``{z : A z <= upper}`` (free columns unless bounds are given).

    Args:
        A: dense constraint matrix (rows x columns).
        upper: right-hand side of ``A z <= upper``.
        cost: initial cost vector (zeros by default).
        col_lower, col_upper: column bounds (``-inf`` / ``+inf`` by default).
        strategy: ``"primal"`` simplex (best when only the cost changes between solves: the last basis
            stays primal feasible) or ``"dual"`` simplex (best when only the right-hand side changes).
    """

    def __init__(
        self,
        A: np.ndarray,
        upper: np.ndarray,
        cost: np.ndarray | None = None,
        col_lower: np.ndarray | None = None,
        col_upper: np.ndarray | None = None,
        strategy: str = "primal",
        tolerance: float = SOLVER_TOLERANCE,
    ) -> None:
        A = np.asarray(A, dtype=float)
        n_row, n_col = A.shape
        self.n_col, self.n_row = n_col, n_row
        inf = highspy.kHighsInf
        h = new_highs()
        h.setOptionValue("presolve", "off")
        h.setOptionValue("solver", "simplex")
        if strategy not in _STRATEGY:
            raise ValueError(f"strategy must be one of {sorted(_STRATEGY)}, got {strategy!r}")
        h.setOptionValue("simplex_strategy", _STRATEGY[strategy])
        h.setOptionValue("primal_feasibility_tolerance", tolerance)
        h.setOptionValue("dual_feasibility_tolerance", tolerance)
        lp = highspy.HighsLp()
        lp.num_col_ = n_col
        lp.num_row_ = n_row
        lp.col_cost_ = np.zeros(n_col) if cost is None else np.asarray(cost, dtype=float)
        lp.col_lower_ = np.full(n_col, -inf) if col_lower is None else np.asarray(col_lower, dtype=float)
        lp.col_upper_ = np.full(n_col, inf) if col_upper is None else np.asarray(col_upper, dtype=float)
        lp.row_lower_ = np.full(n_row, -inf)
        lp.row_upper_ = np.asarray(upper, dtype=float)
        # Column-wise sparse storage of A.
        mask = A != 0.0
        counts = mask.sum(axis=0)
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_ = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
        rows, cols = np.nonzero(mask.T)
        lp.a_matrix_.index_ = cols.astype(np.int32)
        lp.a_matrix_.value_ = A.T[rows, cols]
        h.passModel(lp)
        self._h = h
        self._all_cols = np.arange(n_col, dtype=np.int32)
        self._all_rows = np.arange(n_row, dtype=np.int32)
        self._row_lower = np.full(n_row, -inf)
        #: Number of solves so far.
        self.solves = 0

    def set_cost(self, cost: np.ndarray) -> None:
        """Replace the whole cost vector (``changeColsCost``; the basis is kept for a hot start)."""
        self._h.changeColsCost(self.n_col, self._all_cols, np.asarray(cost, dtype=float))

    def set_row_upper(self, upper: np.ndarray) -> None:
        """Replace the right-hand side ``upper`` of ``A z <= upper`` (the basis is kept)."""
        rows = (self.n_row, self._all_rows, self._row_lower, np.asarray(upper, dtype=float))
        self._h.changeRowsBounds(*rows)  # type: ignore[attr-defined]  # the binding has it; highspy's stubs omit it

    def solve(self, cost: np.ndarray | None = None, cold: bool = False) -> LPResult:
        """Solve (after setting ``cost`` if given; ``cold``: from scratch, not from the last basis); a
        non-optimal answer is returned, never raised."""
        if cost is not None:
            self.set_cost(cost)
        h = self._h
        if cold:
            h.clearSolver()
        h.run()
        self.solves += 1
        status = h.getModelStatus()
        if status not in _STATUS and status != highspy.HighsModelStatus.kUnboundedOrInfeasible:
            # A hot start can stall (HiGHS ``kUnknown``): solve once more from scratch before giving up.
            h.clearSolver()
            h.run()
            self.solves += 1
            status = h.getModelStatus()
        if status == highspy.HighsModelStatus.kUnboundedOrInfeasible:
            status = self._resolve_ambiguous()
        kind = _STATUS.get(status, LPStatus.ERROR)
        if kind is not LPStatus.OPTIMAL:
            return LPResult(kind, float("nan"), None)
        z = np.array(h.getSolution().col_value)
        return LPResult(kind, float(h.getInfo().objective_function_value), z)

    def row_duals(self) -> np.ndarray:
        """Row duals of the last optimal solve (HiGHS sign: ``<= 0`` on an active row of a
        minimisation), for dual certificates (:mod:`~humanoid_srf.feasibility.coupled`)."""
        return np.array(self._h.getSolution().row_dual)

    def basis(self) -> tuple[np.ndarray, np.ndarray]:
        """The last solve's basis: indices of the rows and of the columns that are non-basic (at a
        bound), for an exact re-solve (:mod:`~humanoid_srf.feasibility.exact_lp`)."""
        basis = self._h.getBasis()
        basic = highspy.HighsBasisStatus.kBasic
        rows = np.array([i for i, s in enumerate(basis.row_status) if s != basic], dtype=int)
        cols = np.array([j for j, s in enumerate(basis.col_status) if s != basic], dtype=int)
        return rows, cols

    def _resolve_ambiguous(self) -> highspy.HighsModelStatus:
        """Tell "unbounded" from "infeasible" with a zero-cost feasibility solve."""
        h = self._h
        saved = np.array(h.getLp().col_cost_)
        h.changeColsCost(self.n_col, self._all_cols, np.zeros(self.n_col))
        h.run()
        feasible = h.getModelStatus() == highspy.HighsModelStatus.kOptimal
        h.changeColsCost(self.n_col, self._all_cols, saved)
        return highspy.HighsModelStatus.kUnbounded if feasible else highspy.HighsModelStatus.kInfeasible
