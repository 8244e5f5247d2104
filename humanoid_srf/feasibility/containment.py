"""An exact proof of (6) by containment: one LP per facet of X_(t+1) over the lifted set of t.

Property (6) says that the successor image ``{M (x, kappa) + c : (x, U) in W_t}`` lies in X_(t+1)
(5).  With an exact description ``P = {x : a_i x <= b_i}`` of X_(t+1)
(:class:`~humanoid_srf.feasibility.library.StatePolytope`: ``X subset P``, and every vertex of P a
point of X within its membership residual), the image lies in P iff, for every facet,

    max over (x, U) in W_t of  a_i (M (x, kappa) + c)  <=  b_i,

one LP each, never enumerating W_t or its projection.  Then every successor is in P, whose vertices
are in X within their residual, so the margin (8) of every successor is at most the largest
membership residual of P's vertices (the margin is convex): the upper bound this proof reports.
Robust SRF for a box D adds ``h_D(a_i)`` to each maximum, and the largest ``r`` with every facet
within ``b_i`` for ``r D`` is a lower bound of the certified radius.  When a facet is exceeded, the
LP's maximiser is a point of W_t whose successor (plus the worst corner of D) is outside P, hence
outside X_(t+1): the verifier re-solves the margin there and reports the counterexample
(:mod:`~humanoid_srf.feasibility.verify`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_srf.feasibility.library import FeasibleSet, StatePolytope

__all__ = ["FACET_SLACK", "ContainmentProof", "prove_by_containment", "search_counterexamples"]

#: Every facet of X_(t+1)'s polytope P lies this far above its bound (unit-box units of X): more than
#: the rounding of a tight transition's LP bounds (~1e-13 with polished duals; the facets of P and the
#: successor image of a tight transition touch), and small enough that P's vertices, this far outside
#: X, are members of X well within the tolerance (1e-11 gives margins of ~1e-10 m; 1e-10 up to 7e-10 m
#: on the certificate of turning of Theta = {-0.1, 0, 0.1}; 1e-12 lets the rounding win on hrp2).
FACET_SLACK = 1e-11
#: A facet's bound above its offset by at most this is solved again at a strict LP tolerance
#: (:meth:`~humanoid_srf.feasibility.lifted.LiftedSet.refined_maximum`) before it counts as exceeded.
REFINE_BAND = 1e-7


@dataclass
class ContainmentProof:
    """The containment proof on one block (module docstring): per facet of P, the rigorous upper bound
    of its maximum over the image of W_t (``bounds``), the maximiser (``points``, rows z of W_t, NaN
    when unbounded) and the support of the facet's normal on the box (``support``); per vertex of P,
    the upper bound of its membership margin in X_(t+1) the proof relies on (``member_margins``: P's
    floating-point residuals, some of them decided again exactly by the prover)."""

    polytope: StatePolytope
    bounds: np.ndarray
    points: np.ndarray
    support: np.ndarray
    lps: int
    member_margins: np.ndarray

    @property
    def slack(self) -> np.ndarray:
        """``b_i - bound_i`` per facet (>= 0: the nominal image is inside that facet)."""
        return self.polytope.offsets - self.bounds

    @property
    def contained(self) -> bool:
        return bool(np.all(self.slack >= 0.0))

    @property
    def robust_contained(self) -> bool:
        return bool(np.all(self.slack - self.support >= 0.0))

    @property
    def margin(self) -> float:
        """Upper bound of the margin (8) over the successors when contained (the largest membership
        margin of P's vertices)."""
        return float(np.max(self.member_margins))

    def worst_facet(self, robust: bool) -> int:
        """The facet exceeded the most (with the box's support when ``robust``)."""
        return int(np.argmin(self.slack - (self.support if robust else 0.0)))

    def radius(self) -> float:
        """The largest ``r`` with ``bound_i + r h_D(a_i) <= b_i`` at every facet (0 when not contained,
        ``inf`` when no facet sees D)."""
        if not self.contained:
            return 0.0
        active = self.support > 0.0
        if not np.any(active):
            return float("inf")
        return float(np.min(self.slack[active] / self.support[active]))


def prove_by_containment(
    current: FeasibleSet,
    following: FeasibleSet,
    Mz: np.ndarray,
    c: np.ndarray,
    half_widths: np.ndarray,
    tol: float,
) -> ContainmentProof | None:
    """The facet LPs of the module docstring for one block: W_t is ``current``'s lifted set, P the
    state polytope of ``following``; ``x' = Mz z + c`` on the block's coordinates; ``half_widths`` the
    box on the block's state coordinates.  None when P could not be found (the caller falls back).

    P is that of X_(t+1) with every cut raised by :data:`FACET_SLACK` above its bound (its vertices
    members within ``tol / 2``): a successor image that touches the boundary of X_(t+1) (a tight
    transition) lies strictly inside P instead of on it, where the rounding of P's offsets and of the
    LP bounds could put it outside, and every successor in P still has a margin of at most ``tol``."""
    polytope = following.state_polytope(slack=FACET_SLACK, member_tol=tol / 2)
    if not polytope.found:
        return None
    lifted = current.lifted
    before = lifted.solves
    bounds = np.empty(len(polytope.offsets))
    points = np.full((len(bounds), lifted.n_z), np.nan)
    for i, (a, offset) in enumerate(zip(polytope.normals, polytope.offsets, strict=True)):
        found = lifted.maximum(a @ Mz)
        if offset < found.bound + float(a @ c) <= offset + REFINE_BAND:
            found = lifted.refined_maximum(a @ Mz)
        bounds[i] = found.bound + float(a @ c)
        if found.z is not None:
            points[i] = found.z
    support = np.abs(polytope.normals) @ half_widths
    members = np.array(polytope.member_residuals, dtype=float)
    return ContainmentProof(polytope, bounds, points, support, lifted.solves - before, members)


def search_counterexamples(
    current: FeasibleSet, following: FeasibleSet, Mz: np.ndarray, c: np.ndarray, directions: np.ndarray
) -> list[np.ndarray]:
    """Points of W_t whose successor may leave X_(t+1), found without X_(t+1)'s polytope: for each
    direction ``a`` (the facet normals of the block's other sets), the maximum of ``a . x'`` over the
    successor image of W_t against the maximum of ``a . x`` over X_(t+1) (an LP each); a maximiser that
    exceeds it is a candidate (most exceeded first).  A proposal only: the caller decides each by its
    margin (8), so the LPs' tolerances cannot make a false counterexample."""
    found = []
    n_z_next = following.lifted.n_z
    for a in np.unique(directions, axis=0):
        image = current.lifted.lp_maximum(a @ Mz)
        top = following.lifted.lp_maximum(np.r_[a, np.zeros(n_z_next - len(a))])
        if image.z is not None and image.value + float(a @ c) > top.value + 1e-12:
            found.append((image.value + float(a @ c) - top.value, image.z))
    return [z for _, z in sorted(found, key=lambda pair: -pair[0])]
