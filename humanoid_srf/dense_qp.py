"""A small dense QP with fixed matrices, solved by a dual active-set method (DAQP) at every sample.

``min 1/2 z'Hz + g'z  s.t.  A z = b,  C z <= u`` with ``H`` positive definite.  The MPC's QP (21) and
the projector's QP onto X (5) have this form at each (phase, yaw increments): their matrices are fixed
(the builder's rows, :func:`~humanoid_srf.constraints.build_constraints`) and the measured state enters
only the vectors ``g``, ``b`` and ``u``.  So one :class:`DenseQP` per (phase, increments) keeps DAQP's
workspace (the factorisation of ``H``, the constraint rows) and each solve updates the vectors only,
starting from the working set of its previous solve (a hot start: one to a few active-set iterations).

Why DAQP (Arnström, Bemporad, Axehill 2022) rather than proxsuite for these: on the QPs of a Talos walk
(36 variables, 148 rows) a warm proxsuite solve takes 10-20 proximal iterations, 0.5 ms, and stops at
its tolerance (1e-8 on the residuals, up to 1e-3 off the optimum in the jerks), while DAQP ends at the
optimum of its active set (within ~1e-9 of a proxsuite solve at 1e-12) in 0.01-0.06 ms
(``benchmarks/bench_mpc.py``), and reports an infeasible QP exactly (its dual is unbounded).
"""

from __future__ import annotations

from dataclasses import dataclass

import daqp
import numpy as np

__all__ = ["PRIMAL_TOL", "DenseQP", "QPSolution"]

#: DAQP's primal feasibility tolerance [m]: a row violated by more is added to the working set.  1e-9,
#: three orders below the MPC's acceptance of a plan (``mpc.FEASIBILITY_TOL`` = 1e-6), so a plan meets
#: the certified rows to rounding; DAQP's default (1e-6) would let rows be violated up to the acceptance.
PRIMAL_TOL = 1e-9
#: DAQP's sense flag of an equality row.
_EQUALITY = 5
#: DAQP's exit flag of an optimal solution.
_OPTIMAL = 1


@dataclass(frozen=True)
class QPSolution:
    """One solve: the minimiser ``x``, whether DAQP found it optimal (``solved``; False for an
    infeasible QP or a numerical failure), its exit flag, active-set iterations, and the largest
    violation of the rows by ``x`` (:meth:`DenseQP.violation`)."""

    x: np.ndarray
    solved: bool
    exit_flag: int
    iterations: int
    violation: float = float("nan")


class DenseQP:
    """``min 1/2 z'Hz + g'z  s.t.  A z = b,  C z <= u`` for fixed ``H`` (n, n), ``A`` (n_eq, n), ``C``
    (n_in, n); :meth:`solve` takes the vectors (see the module docstring)."""

    def __init__(self, H: np.ndarray, A: np.ndarray, C: np.ndarray) -> None:
        self._H = np.ascontiguousarray(H, dtype=float)
        self._n_eq = A.shape[0]
        self._rows = np.ascontiguousarray(np.vstack([A, C]), dtype=float)
        self._sense = np.r_[np.full(self._n_eq, _EQUALITY), np.zeros(C.shape[0])].astype(np.int32)
        self._lower = np.r_[np.zeros(self._n_eq), np.full(C.shape[0], -np.inf)]
        self._model: daqp.Model | None = None
        #: The vectors of the last solve (kept alive while DAQP's workspace holds them).
        self._vectors: tuple[np.ndarray, ...] = ()

    def solve(self, g: np.ndarray, b: np.ndarray, u: np.ndarray, warm: bool = True) -> QPSolution:
        """Solve for the vectors ``g`` (n,), ``b`` (n_eq,), ``u`` (n_in,); ``warm``: start from the
        working set of the previous solve (False: a fresh workspace, a cold start)."""
        g = np.ascontiguousarray(g, dtype=float)
        upper = np.concatenate([b, u])
        lower = self._lower.copy()
        lower[: self._n_eq] = b
        self._vectors = (g, upper, lower)
        if self._model is None or not warm:
            model = daqp.Model()
            settings = model.settings
            settings["primal_tol"] = PRIMAL_TOL
            model.settings = settings
            flag, _ = model.setup(self._H, g, self._rows, upper, lower, self._sense.copy())
            if flag < 0:  # the set-up itself found the QP infeasible: no workspace to keep
                self._model = None
                return QPSolution(np.full(self._H.shape[0], np.nan), False, int(flag), 0)
            self._model = model
        else:
            self._model.update(f=g, bupper=upper, blower=lower)
        x, _, flag, info = self._model.solve()
        x = np.array(x)
        violation = self.violation(x, upper)
        return QPSolution(x, flag == _OPTIMAL, int(flag), int(info["iterations"]), violation)

    @property
    def rows(self) -> np.ndarray:
        """The constraint rows ``(A; C)`` the workspace holds (a copy)."""
        return self._rows.copy()

    @property
    def hessian(self) -> np.ndarray:
        """``H`` (a copy)."""
        return self._H.copy()

    def reset(self) -> None:
        """Forget the workspace: the next solve starts cold."""
        self._model = None

    def violation(self, z: np.ndarray, bounds: np.ndarray) -> float:
        """Largest violation of ``A z = b`` and ``C z <= u`` by ``z``, ``bounds = (b, u)`` concatenated
        (in the rows' units; inequalities met with room count negative; NaN for a non-finite z)."""
        residual = self._rows @ z
        residual -= bounds
        equalities = residual[: self._n_eq]
        np.abs(equalities, out=equalities)
        return float(residual.max()) if residual.size else 0.0
