"""Robust strong recursive feasibility: property (6) under a bounded one-step error ``w in D``.

The robot's state at t+1 is not the LIPM successor (1) ``x_next = A x + B kappa`` but
``x_next + w``.  With a *disturbance box* ``D = {w : |w_i| <= h_i}`` (:class:`DisturbanceBox`, a
half-width per axis and per state coordinate (c, c', c'') of (16)), robust SRF holds at a transition
when

    for every (x, kappa) in W_kappa (4) and every w in D:   M (x, kappa) + c + w  in  X_{t+1} (5).   (R)

At a foot switch the successor is re-expressed in the frame of the new support foot by subtracting
the footstep s_1 from the positions (:func:`~humanoid_srf.constraints.successor_map`); that map is a
translation, so the error ``w`` (measured in the old frame) enters the new frame unchanged and (R) is
``M v + c + w`` at a switch too.  A box with a switch box of its own
(:attr:`~humanoid_srf.disturbance.DisturbanceBox.switch`, the landing error of the new foot) has its
corners at the switch transitions, and D's at the others; the certified radius scales both.

``X_{t+1}`` is convex and ``(v, w) -> M v + c + w`` is affine, so (R) holds on ``W_kappa x D`` iff it
holds at the pairs (vertex of W_kappa, corner of D) (Section II applied to the product polytope).  The
rows of t+1 split by axis exactly as W_kappa does (:func:`~humanoid_srf.feasibility.polytope.decompose`)
and the corners of a per-axis box are the pairs of per-axis corners, so each block is checked on its
own vertices times its own corners; the robust margin of a full pair is the larger per-block margin.

Per pair, two LPs:

* the robust margin, the margin LP (8) of :mod:`~humanoid_srf.feasibility.margin` at ``x_next + w``;
* the *certified radius*, ``r*(v, w) = max r  s.t.  E' (x_next + r w) + F' U' <= d' + tol, r >= 0``
  (one LP in ``(U', r)``, :class:`RadiusLP`): the largest scaling of the corner direction whose
  successor is still feasible at t+1 within the verdict tolerance.  By convexity, robust SRF holds for
  ``r D`` iff ``r <= min over vertices and corners of r*(v, w)``: that minimum is the transition's
  certified disturbance radius (exact, no bisection).  It is 0 when nominal SRF fails, and ``inf``
  when no corner direction is bounded below :data:`RADIUS_CAP`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.feasibility.lp import LinearProgram, LPFailedError, LPStatus
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.polytope import Block

#: Upper bound of r in the radius LP; an optimum at the cap is reported as ``inf``.
RADIUS_CAP = 1e6


class RadiusLP:
    """``max r  s.t.  F' U' + r (E' w) <= d' + tol - E' x_next,  0 <= r <= RADIUS_CAP`` for one corner
    direction ``w``; hot-started (dual simplex) across successors ``x_next`` (module docstring)."""

    def __init__(
        self, E_next: np.ndarray, F_next: np.ndarray, d_next: np.ndarray, w: np.ndarray, tol: float
    ) -> None:
        self.E_next = np.asarray(E_next, float)
        self.upper = np.asarray(d_next, float) + tol
        n_u = F_next.shape[1]
        A = np.hstack([F_next, (self.E_next @ w)[:, None]])
        cost = np.zeros(n_u + 1)
        cost[-1] = -1.0
        lower = np.r_[np.full(n_u, -np.inf), 0.0]
        upper = np.r_[np.full(n_u, np.inf), RADIUS_CAP]
        self._lp = LinearProgram(A, self.upper.copy(), cost, lower, upper, strategy="dual")

    @property
    def solves(self) -> int:
        return self._lp.solves

    def solve(self, x_next: np.ndarray) -> float:
        """The largest r (0 when ``x_next`` itself misses X_{t+1} by more than tol; ``inf`` at the cap).
        Raises :class:`LPFailedError` when the LP fails."""
        self._lp.set_row_upper(self.upper - self.E_next @ x_next)
        res = self._lp.solve()
        if res.status is LPStatus.INFEASIBLE:
            return 0.0
        if not res.optimal:
            raise LPFailedError(f"radius LP failed ({res.status.value})")
        r = -res.value
        return math.inf if r >= RADIUS_CAP * (1.0 - 1e-9) else max(r, 0.0)


@dataclass
class RobustBlock:
    """(R) on one block: ``margins[i, j]`` / ``radii[i, j]`` at vertex ``i`` and corner ``j``."""

    name: str
    corners: np.ndarray
    margins: np.ndarray
    radii: np.ndarray
    state_cols: np.ndarray
    lps: int

    @property
    def worst(self) -> tuple[int, int]:
        """``(vertex, corner)`` of the largest robust margin."""
        i, j = np.unravel_index(int(np.argmax(self.margins)), self.margins.shape)
        return int(i), int(j)


def robust_block(block: Block, vertices: np.ndarray, box: DisturbanceBox, tol: float) -> RobustBlock:
    """Robust margins and radii of one block at every (vertex, corner of D restricted to the block)."""
    corners = box.corners(block.state_cols)
    margin_lp = MarginLP(block.E_next, block.F_next, block.d_next, block.M, block.c)
    X_next = vertices @ block.M.T + block.c if len(vertices) else np.zeros((0, block.n_state))
    margins = np.array([[margin_lp.solve_state(xn + w)[0] for w in corners] for xn in X_next])
    radius_lps = [RadiusLP(block.E_next, block.F_next, block.d_next, w, tol) for w in corners]
    radii = np.array([[lp.solve(xn) for lp in radius_lps] for xn in X_next])
    shape = (len(X_next), len(corners))
    lps = margin_lp.solves + sum(lp.solves for lp in radius_lps)
    return RobustBlock(
        block.name, corners, margins.reshape(shape), radii.reshape(shape), block.state_cols, lps
    )


@dataclass
class RobustTransition:
    """(R) at one transition for the box ``box``.

    ``holds``: nominal (6) holds and every robust margin is ``<= tol``.  ``worst_margin``: largest robust
    margin (over blocks, vertices and corners).  ``radius``: certified disturbance radius (module
    docstring; 0 when nominal SRF fails).  ``counterexample``: the worst (vertex, corner) pair
    re-solved on the full rows of t+1 when (R) fails.
    """

    box: DisturbanceBox
    holds: bool
    worst_margin: float
    radius: float
    blocks: list[RobustBlock] = field(default_factory=list)
    counterexample: Any = None
    lps: int = 0
    seconds: float = 0.0
    reason: str = ""

    def to_json_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "holds": self.holds,
            "worst_margin": _json_number(self.worst_margin),
            "disturbance_radius": _json_number(self.radius),
            "corners": sum(len(b.corners) for b in self.blocks),
            "lps": self.lps,
            "seconds": self.seconds,
            "reason": self.reason,
        }
        if self.counterexample is not None:
            out["counterexample"] = self.counterexample.to_json_dict()
        return out


def _json_number(value: float) -> float | str | None:
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def product_corners(blocks: list[RobustBlock], state_dim: int) -> np.ndarray:
    """Corners of D in full state coordinates, in the order of ``itertools.product`` over the blocks."""
    rows = []
    for combo in itertools.product(*[b.corners for b in blocks]):
        w = np.zeros(state_dim)
        for b, wb in zip(blocks, combo, strict=True):
            w[b.state_cols] = wb
        rows.append(w)
    return np.array(rows)


def product_margins(blocks: list[RobustBlock]) -> np.ndarray:
    """Robust margins of the full pairs: rows the product vertices (order of the verifier's product),
    columns :func:`product_corners`; the margin of a pair is the largest per-block margin."""
    out = blocks[0].margins
    for b in blocks[1:]:
        n, c = out.shape
        nb, cb = b.margins.shape
        out = np.maximum(out[:, None, :, None], b.margins[None, :, None, :]).reshape(n * nb, c * cb)
    return out
