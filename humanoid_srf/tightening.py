"""Constraint tightening along the horizon for a disturbance box ``D`` (restricted constraints,
Chisci, Rossiter and Zappa 2001), so that the MPC is robustly recursively feasible by construction.

The design argument
    Let ``w in D`` be the one-step error at t+1 (:mod:`humanoid_srf.disturbance`).  Take a fixed linear
    *response*: the CoM deviation ``delta_j = L_j w`` it causes ``j`` samples later when the plan is
    corrected by jerks alone, with ``delta_0 = w``, the sampled dynamics (15)
    ``delta_(j+1) = A delta_j + B v_j`` and ``delta_n = 0`` after ``n`` samples
    (:func:`disturbance_response`).  Tighten every CoP row (10) and CoM row (11) ``a' z_k <= b`` at
    prediction sample ``k`` by

        mu_k = sum_(j < k) h_D(a' R L_j)          (R: the CoP row (9) or the position row),

    ``h_D`` the support function of D.  The candidate at t+1 (the tail of the plan at t plus the
    response to ``w``) then meets the tightened row at sample k, because it met the row of sample
    ``k + 1`` at t, whose tightening is larger by exactly ``h_D(a' R L_k)``; the response is zero
    after ``n <= N`` samples, so the terminal equalities (13) and the footstep rows (12) are untouched.
    The argument is a design (why the margins have this shape); the *proof* that robust SRF holds is
    the exact verifier's check at the vertices of ``W_kappa`` times the corners of ``D``
    (:mod:`humanoid_srf.feasibility.robust`), which also reports the certified radius (1 when the
    tightening is exactly as large as needed).

The response
    For each state coordinate ``i`` (c, c', c''), the response to the unit error ``e_i`` minimises
    ``sum_j |p(delta_j)| + POSITION_WEIGHT sum_j |c(delta_j)|`` (an LP): the CoP excursion it costs,
    which the sole (10) pays, plus a tenth of the CoM excursion, which C (11) pays.  Since ``D`` is a
    box, ``h_D(a' R L_j) = sum_i |a' R L_j e_i| h_i`` and the coordinates are designed independently.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.lipm import axis_dynamics, cop_row
from humanoid_srf.params import WalkingConfig

__all__ = [
    "POSITION_WEIGHT",
    "RESPONSE_SAMPLES",
    "StageMargins",
    "disturbance_response",
    "stage_margins",
]

#: Length ``n`` [samples] of the disturbance response.  8 (one step of the presets, 0.8 s): the
#: cumulative CoP margin per unit position error falls from 19 (n = 3, deadbeat) to 10.5 (4), 5.3 (8)
#: and 4.5 (16), while the CoM margin rises from 2.0 to 3.8 (8) and 4.4 (16).  Capped at N.
RESPONSE_SAMPLES = 8
#: Weight of the CoM excursion against the CoP excursion in the response LP (module docstring).
POSITION_WEIGHT = 0.1
_AXIS = 3


def disturbance_response(sampling_time: float, omega: float, samples: int) -> np.ndarray:
    """``L[i, j]``: the state deviation (3,) ``j = 0..samples`` samples after the unit error on
    coordinate ``i`` (c, c', c''), corrected by jerks to zero at ``samples`` (module docstring).

    Raises ``ValueError`` when ``samples < 3`` (a triple integrator needs 3 jerks to return to 0).
    """
    if samples < _AXIS:
        raise ValueError(f"the response needs at least {_AXIS} samples, got {samples}")
    A, B = axis_dynamics(sampling_time)
    b = B.reshape(_AXIS)
    powers = [np.linalg.matrix_power(A, j) for j in range(samples + 1)]
    # state_j = A^j e + G[j] v, v the correcting jerks.
    G = np.zeros((samples + 1, _AXIS, samples))
    for j in range(1, samples + 1):
        for i in range(j):
            G[j, :, i] = powers[j - 1 - i] @ b
    rows = (cop_row(omega)[0], np.array([1.0, 0.0, 0.0]))
    out = np.zeros((_AXIS, samples + 1, _AXIS))
    for coordinate in range(_AXIS):
        e = np.eye(_AXIS)[coordinate]
        v = _response_jerks(powers, G, e, rows, samples)
        out[coordinate] = [powers[j] @ e + G[j] @ v for j in range(samples + 1)]
    return out


def _response_jerks(
    powers: list[np.ndarray], G: np.ndarray, e: np.ndarray, rows: tuple[np.ndarray, ...], n: int
) -> np.ndarray:
    """The LP of the module docstring for the error ``e``: variables ``(v, t_cop, t_pos)``, with
    ``|row . state_j| <= t_j`` and ``state_n = 0``."""
    n_var = n + 2 * (n + 1)
    A_ub, b_ub = [], []
    for slot, row in enumerate(rows):
        for j in range(n + 1):
            for sign in (1.0, -1.0):
                r = np.zeros(n_var)
                r[:n] = sign * (row @ G[j])
                r[n + slot * (n + 1) + j] = -1.0
                A_ub.append(r)
                b_ub.append(-sign * (row @ powers[j] @ e))
    A_eq = np.zeros((_AXIS, n_var))
    A_eq[:, :n] = G[n]
    cost = np.r_[np.zeros(n), np.ones(n + 1), POSITION_WEIGHT * np.ones(n + 1)]
    bounds = [(None, None)] * n + [(0.0, None)] * (2 * n + 2)
    result = linprog(
        cost, A_ub=np.array(A_ub), b_ub=b_ub, A_eq=A_eq, b_eq=-powers[n] @ e, bounds=bounds, method="highs"
    )
    if result.status != 0:  # the LP is feasible (3 jerks suffice) and bounded below by 0
        raise RuntimeError(f"disturbance response LP failed: {result.message}")
    return result.x[:n]


@dataclass(frozen=True)
class StageMargins:
    """``mu`` of the module docstring per group, prediction sample ``k = 0..N`` and axis:
    ``cop[k, a]`` and ``com[k, a]`` [m] (the margin of a row with normal ``n`` is
    ``|n_x| mu[k, 0] + |n_y| mu[k, 1]``)."""

    cop: np.ndarray
    com: np.ndarray

    def row_margins(self, group: str, k: int, normals: np.ndarray) -> np.ndarray:
        """Margins of the rows with 2-D normals ``normals`` (r, 2) of ``group`` at sample ``k``."""
        table = self.cop if group == "cop" else self.com
        return np.abs(normals) @ table[k]


def stage_margins(config: WalkingConfig) -> StageMargins | None:
    """The tightening of ``config``'s CoP and CoM rows for its disturbance box (None when D = 0)."""
    box = config.disturbance
    if box.is_zero:
        return None
    mpc, omega = config.mpc, config.robot.omega
    return _margins(mpc.sampling_time, omega, mpc.horizon, box)


@functools.lru_cache(maxsize=32)
def _margins(sampling_time: float, omega: float, horizon: int, box: DisturbanceBox) -> StageMargins:
    n = min(RESPONSE_SAMPLES, horizon)
    response = disturbance_response(sampling_time, omega, n)  # (3, n+1, 3)
    half_widths = box.vector.reshape(2, _AXIS)  # (axis, coordinate)
    tables = []
    for row in (cop_row(omega)[0], np.array([1.0, 0.0, 0.0])):
        per_sample = np.abs(response @ row).T @ half_widths.T  # (n+1, axis): h_D(R L_j) per axis
        padded = np.zeros((horizon + 1, 2))
        padded[: min(n + 1, horizon + 1)] = per_sample[: horizon + 1]
        cumulative = np.vstack([np.zeros((1, 2)), np.cumsum(padded, axis=0)[:horizon]])
        tables.append(cumulative)
    return StageMargins(cop=tables[0], com=tables[1])
