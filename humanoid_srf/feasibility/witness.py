"""A constructive proof of (6): the shifted plan, proven feasible at t+1 by one LP per row.

If an affine map ``U' = W z + g + H w`` (``z = (x, U)`` a point of W at time t, ``w`` the one-step
error) sends every point of W_t to a plan that satisfies every row of t+1 at the successor
``x' = M (x, kappa) + c + w``, then (6) holds, and its robust form for every ``w`` of a box D.  Row r
of t+1 at that plan is affine in ``(z, w)``,

    E'_r x' + F'_r U' - d'_r  =  C_r z + K_r w + k_r,

so the claim is ``max_{z in W_t} C_r z + h_D(K_r) + k_r <= tol`` for every r (``h_D`` the support
function of the box): one LP per row over the lifted set of t (Mayne, Rawlings, Rao, Scokaert 2000;
Chisci, Rossiter, Zappa 2001).  Most rows need no LP: the shifted plan meets the row of sample k of
t+1 exactly as it met the row of sample k+1 at t, so ``C_r`` *is* a row of t, up to the rounding of a
rotation at a turned foot switch, and ``d_t + sum |C_r - A_t| max|z|`` bounds it
(:func:`prove_by_witness`).

The candidate (:func:`shifted_candidate`)
    * jerks: ``u'_k = R u_(k+1)`` for ``k < N-1`` (``R`` the rotation into the new foot's frame at a
      turned switch, the identity otherwise), plus the *response* of the tightening
      (:func:`~humanoid_srf.tightening.response_jerks`) to the error ``w`` on each state coordinate;
    * the last jerk completes the terminal constraint: 0 for the CoM at rest (a fixed point of (15)),
      and for (13) the jerk that keeps ``xi_N = p_N`` (one equation per axis);
    * footsteps: unchanged, or at a switch ``s'_j = R (s_(j+1) - s_1)``, and the new last step (which
      carries no sample yet) at a fixed point inside its region S (12).

It exists only when no step enters the horizon: a new step must be *placed*, which a shift cannot do.
The proof is sufficient only; where it fails the verifier falls back to the exact methods.  The
bound of each row is an upper bound of that row's residual over W_t, so the largest of them is an
upper bound of the margin (:mod:`~humanoid_srf.feasibility.margin`) at every point of W_kappa: the
transition's margin keeps its meaning.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from humanoid_srf.constraints import Transition, turned_step_region
from humanoid_srf.feasibility.library import FeasibleSet
from humanoid_srf.lipm import STATE_DIM, axis_dynamics, capture_point_row, cop_row, state_prediction
from humanoid_srf.params import Polygon, WalkingConfig
from humanoid_srf.schedule import Side, TransitionKind, foot_sides
from humanoid_srf.tightening import RESPONSE_SAMPLES, response_jerks
from humanoid_srf.yaw import relative_yaws, rotation

__all__ = [
    "Candidate",
    "WitnessProof",
    "WitnessRows",
    "prove_by_witness",
    "shifted_candidate",
    "witness_rows",
]

#: A row of t+1 whose coefficients differ from a row of t by at most this (relative to its largest
#: coefficient) is bounded by that row (plus the difference times ``max|z|``): the rounding of a
#: rotation composed with its inverse is ~1e-16.
MATCH_TOL = 1e-12


@dataclass(frozen=True)
class Candidate:
    """``U' = W z + g + H w``: the plan at t+1 as an affine map of ``z = (x, U)`` at t and of the
    one-step error ``w`` (6,); ``Mz`` writes the successor ``x' = Mz z + c + w`` on z."""

    W: np.ndarray
    g: np.ndarray
    H: np.ndarray
    Mz: np.ndarray


@dataclass(frozen=True)
class WitnessRows:
    """The rows of t+1 (inequality form) at the candidate: ``residual = Cz z + Cw w + const``."""

    Cz: np.ndarray
    Cw: np.ndarray
    const: np.ndarray


def successor_on_z(transition: Transition) -> np.ndarray:
    """``Mz`` with ``M (x, kappa) = Mz (x, U)``: the successor map acting on the whole of z."""
    n_u = transition.current.layout.size
    Mz = np.zeros((STATE_DIM, STATE_DIM + n_u))
    Mz[:, :STATE_DIM] = transition.M[:, :STATE_DIM]
    for i, col in enumerate(transition.kappa_idx):
        Mz[:, STATE_DIM + col] += transition.M[:, STATE_DIM + i]
    return Mz


def shifted_candidate(config: WalkingConfig, transition: Transition) -> Candidate | None:
    """The candidate of the module docstring, or None when a step enters the horizon."""
    if transition.new_step:
        return None
    layout = transition.current.layout
    N, n_u = layout.horizon, layout.size
    n_z = STATE_DIM + n_u
    switch = transition.kind is TransitionKind.SWITCH
    R = rotation(-transition.current.increments[0]) if switch else np.eye(2)
    W, g = np.zeros((n_u, n_z)), np.zeros(n_u)
    for k in range(N - 1):
        for a in range(2):
            for b in range(2):
                W[a * N + k, STATE_DIM + b * N + k + 1] = R[a, b]
    _shift_steps(config, transition, R, W, g)
    H = _response(config, layout.horizon)
    Mz = successor_on_z(transition)
    _complete(config, transition, Mz, W, g)
    return Candidate(W, g, H, Mz)


def _shift_steps(
    config: WalkingConfig, transition: Transition, R: np.ndarray, W: np.ndarray, g: np.ndarray
) -> None:
    """The footstep rows of W and g: unchanged steps, or at a switch the steps re-expressed in the new
    foot's frame and the new last step at :func:`step_point` of its region (from the step before)."""
    layout = transition.current.layout
    m = layout.steps
    col = [np.array(layout.step_columns(j)) + STATE_DIM for j in range(1, m + 1)]
    own = [np.array(layout.step_columns(j)) for j in range(1, m + 1)]
    if transition.kind is not TransitionKind.SWITCH:
        for j in range(m):
            W[own[j], col[j]] = 1.0
        return
    for j in range(m - 1):
        W[np.ix_(own[j], col[j + 1])] += R
        W[np.ix_(own[j], col[0])] -= R
    following = transition.following
    increments = following.increments
    thetas = (0.0, *relative_yaws(increments))
    side = foot_sides(following.phase, m + 1)[m - 1]
    q = rotation(thetas[m - 1]) @ step_point(config, side, increments[m - 1])
    W[own[m - 1]] = W[own[m - 2]] if m >= 2 else 0.0
    g[own[m - 1]] = q


def step_point(config: WalkingConfig, from_side: Side, increment: float) -> np.ndarray:
    """A fixed interior point of the step region S (12) turned by ``increment``, relative to a foot of
    ``from_side``: the centre of its largest inscribed circle, computed on the right-support region
    and mirrored for the left, so that the two sides' candidates are exact mirror images."""
    if from_side is Side.LEFT:
        return step_point(config, Side.RIGHT, -increment) * np.array([1.0, -1.0])
    return _chebyshev_centre(turned_step_region(config, from_side, increment))


def _chebyshev_centre(region: Polygon) -> np.ndarray:
    A, b = region.A_array, region.b_array
    norms = np.linalg.norm(A, axis=1)
    res = linprog(
        np.array([0.0, 0.0, -1.0]),
        A_ub=np.hstack([A, norms[:, None]]),
        b_ub=b,
        bounds=[(None, None), (None, None), (0.0, None)],
        method="highs",
    )
    if res.status != 0:
        raise ValueError(f"the step region has no interior point: {res.message}")
    return np.asarray(res.x[:2], dtype=float)


def _response(config: WalkingConfig, horizon: int) -> np.ndarray:
    """``H``: the response jerks of the tightening to the error ``w`` (per axis and coordinate),
    zero for the nominal formulation (D = 0: nothing to respond to)."""
    n_u = 2 * horizon + 2 * config.mpc.steps
    H = np.zeros((n_u, STATE_DIM))
    if config.disturbance.is_zero:
        return H
    n = min(RESPONSE_SAMPLES, horizon)
    V = response_jerks(config.mpc.sampling_time, config.robot.omega, n)  # (3, n)
    for a in range(2):
        H[a * horizon : a * horizon + n, 3 * a : 3 * a + 3] = V.T
    return H


def _complete(
    config: WalkingConfig, transition: Transition, Mz: np.ndarray, W: np.ndarray, g: np.ndarray
) -> None:
    """The last jerk of each axis (row ``N-1`` of W, g): 0 for the CoM at rest, else the jerk that
    keeps (13) at N from the nominal state at sample N-1 of t+1 (the response keeps its own part)."""
    if config.mpc.terminal != "capture_point":
        return
    N = transition.current.layout.horizon
    T, omega = config.mpc.sampling_time, config.robot.omega
    Phi, Gamma = state_prediction(T, N)
    A0, B0 = axis_dynamics(T)
    r = capture_point_row(omega)[0] - cop_row(omega)[0]
    gain = (r @ A0) / float(r @ B0[:, 0])
    c = transition.c
    for a in range(2):
        rows = slice(a * N, (a + 1) * N)
        state_z = Phi[N - 1] @ Mz[3 * a : 3 * a + 3] + Gamma[N - 1] @ W[rows]
        state_0 = Phi[N - 1] @ c[3 * a : 3 * a + 3] + Gamma[N - 1] @ g[rows]
        W[a * N + N - 1] = -gain @ state_z
        g[a * N + N - 1] = -float(gain @ state_0)


def witness_rows(transition: Transition, candidate: Candidate) -> WitnessRows:
    """The rows of t+1 at the candidate's plan and successor (module docstring)."""
    En, Fn, dn = transition.following.as_inequalities()
    return WitnessRows(
        Cz=En @ candidate.Mz + Fn @ candidate.W,
        Cw=En + Fn @ candidate.H,
        const=En @ transition.c + Fn @ candidate.g - dn,
    )


@dataclass
class WitnessProof:
    """The witness proof on one block: per row of the block at t+1, a rigorous upper bound of its
    residual over W_t (``bounds``, without the error) and the support of its error coefficients on the
    box (``support``, 0 without a box)."""

    bounds: np.ndarray
    support: np.ndarray
    lps: int

    @property
    def margin(self) -> float:
        """Upper bound of the margin (8) at every point of W_kappa (the nominal successor)."""
        return float(np.max(self.bounds)) if len(self.bounds) else float("-inf")

    @property
    def robust_margin(self) -> float:
        """Upper bound of the margin at every disturbed successor ``x' + w``, ``w`` in the box."""
        return float(np.max(self.bounds + self.support)) if len(self.bounds) else float("-inf")

    def radius(self, tol: float) -> float:
        """The largest ``r`` with every row within ``tol`` for ``r D``: a lower bound of the certified
        disturbance radius (0 when the nominal rows exceed ``tol``, ``inf`` when no row sees D)."""
        if self.margin > tol:
            return 0.0
        active = self.support > 0.0
        if not np.any(active):
            return float("inf")
        return float(np.min((tol - self.bounds[active]) / self.support[active]))


def prove_by_witness(
    fset: FeasibleSet,
    A_t: np.ndarray,
    d_t: np.ndarray,
    Cz: np.ndarray,
    Cw: np.ndarray,
    const: np.ndarray,
    half_widths: np.ndarray,
) -> WitnessProof:
    """Bound every row ``Cz z + Cw w + const`` of one block over its W_t (``fset``, rows ``A_t z <=
    d_t``): by a row of t when its coefficients are that row's (module docstring, :func:`row_matches`),
    else by a rigorous LP maximum; ``half_widths`` the box's half-widths on the block's state
    coordinates."""
    lifted = fset.lifted
    before = lifted.solves
    bounds = _matched_bounds(lifted.z_bounds, Cz, A_t, d_t)
    for r, c in enumerate(Cz):
        if not np.any(c):
            bounds[r] = 0.0
        elif not np.isfinite(bounds[r]):
            bounds[r] = lifted.maximum(c).bound
    support = np.abs(Cw) @ half_widths
    return WitnessProof(bounds + const, support, lifted.solves - before)


def _matched_bounds(
    zmax: Callable[[], np.ndarray], C: np.ndarray, A: np.ndarray, d: np.ndarray
) -> np.ndarray:
    """Per row of ``C``, the least bound ``d_j + sum |C_r - A_j| max|z|`` over the rows ``A_j`` it
    matches (:func:`row_matches`; exactly ``d_j`` for an exact match, and ``zmax()`` is asked only
    when some match is not exact), ``inf`` where it matches none."""
    pairs = [(r, j) for r, found in enumerate(row_matches(C, A)) for j in found]
    out = np.full(len(C), np.inf)
    if not pairs:
        return out
    rows, cols = np.array(pairs).T
    gaps = np.abs(C[rows] - A[cols])
    bound = d[cols].astype(float)
    inexact = np.any(gaps > 0.0, axis=1)
    if np.any(inexact):
        with np.errstate(invalid="ignore"):
            slack = np.sum(np.where(gaps[inexact] > 0.0, gaps[inexact] * zmax(), 0.0), axis=1)
        bound[inexact] += slack * (1.0 + 1e-14) + 1e-14 * (np.abs(bound[inexact]) + 1.0)
    np.minimum.at(out, rows, bound)
    return out


def row_matches(C: np.ndarray, A: np.ndarray) -> list[list[int]]:
    """For each row of ``C``, the rows of ``A`` equal to it within :data:`MATCH_TOL` (relative to its
    largest coefficient): found by rounding both to that grid (a pair straddling a grid line is missed,
    and costs an LP instead), then checked."""
    scale = np.maximum(np.max(np.abs(C), axis=1), 1.0) if len(C) else np.zeros(0)
    grid = MATCH_TOL * float(np.max(scale, initial=1.0))
    index: dict[bytes, list[int]] = {}
    for j, key in enumerate(np.round(A / grid).astype(np.int64)):
        index.setdefault(key.tobytes(), []).append(j)
    out = []
    for r, key in enumerate(np.round(C / grid).astype(np.int64)):
        found = index.get(key.tobytes(), [])
        out.append([j for j in found if np.max(np.abs(C[r] - A[j])) <= MATCH_TOL * scale[r]])
    return out
