"""Wrench distribution in double support: how the desired net ZMP is shared between the two soles.

The stabilizer asks for a net ZMP ``z_d`` under a total normal force ``F``.  In single support the
stance foot carries all of it; in double support any split ``(f_L, p_L), (f_R, p_R)`` with

    f_L + f_R = F,        f_L p_L + f_R p_R = F z_d,        p_i in sole_i,  f_i >= 0

realises it.  Written in the moments about the sole centres ``c_i``, ``t_i = f_i (p_i - c_i)`` (the
ankle torques, up to a rotation by 90 degrees), the constraints are linear, and the split is the small
QP (6 variables) of the stabilizer of lipm_walking_controller (Caron et al. 2019) without its
tangential part:

    min  sum_i |t_i|^2 / F^2 + rho^2 ((f_L - s F) / F)^2
    s.t. the equalities above,  |u_i . t_i| <= f_i a,  |v_i . t_i| <= f_i b,  f_i >= 0,

with ``u_i, v_i`` the sole axes, ``a, b`` its half length and width (less a margin), and ``s`` the
pressure ratio of two point feet (:func:`pressure_ratio`, the share of ``z_d``'s projection on the
segment from the right to the left sole centre): the ankle torques are as small as the ZMP allows,
and the load moves from one foot to the other as ``z_d`` does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import proxsuite

#: ``rho`` [m], weight of the pressure-ratio term against the ankle torques (per unit of ``F``): a 1 %
#: ratio deviation costs as much as a 1 mm CoP offset in a sole.  The torques dominate; the ratio term
#: picks, among splits of nearly equal torques, the one nearest the point-foot ratio (and makes the
#: QP strictly convex in the forces).
RATIO_WEIGHT = 0.1
#: Below this share of the total force [-] a foot is unloaded: its CoP is set at its centre.
UNLOADED = 1e-3


@dataclass(frozen=True)
class FootWrenches:
    """Desired normal forces (2,) [N] and CoPs (2, 2) [m, world] of the (left, right) soles."""

    forces: np.ndarray
    cops: np.ndarray


def pressure_ratio(zmp: np.ndarray, left: np.ndarray, right: np.ndarray) -> float:
    """Share [0, 1] of the load on the left foot that puts the ZMP of two point feet at ``left``
    and ``right`` at the projection of ``zmp`` on the segment between them."""
    axis = np.asarray(left) - right
    return float(np.clip((np.asarray(zmp) - right) @ axis / (axis @ axis), 0.0, 1.0))


def _sole_rows(yaw: float) -> np.ndarray:
    """The sole's axes (2, 2) in the world: rows ``u`` (along the foot) and ``v`` (to its left)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, s], [-s, c]])


def distribute_wrench(
    zmp: np.ndarray,
    total_force: float,
    centres: tuple[np.ndarray, np.ndarray],
    yaws: tuple[float, float],
    half_size: tuple[float, float],
) -> FootWrenches:
    """The split (see the module docstring) of the net ZMP ``zmp`` (2,) under ``total_force`` [N]
    between the soles centred at ``centres`` (left, right; world (2,) each), turned by ``yaws`` [rad],
    of half length and half width ``half_size`` [m] (the CoP bounds of each sole).  A ``zmp`` outside
    the hull of the soles gets the closest feasible split (least squares on the net moment)."""
    F = float(total_force)
    if not F > 0.0:
        raise ValueError(f"the total normal force must be > 0 N, got {total_force}")
    c_left, c_right = (np.asarray(c, dtype=float) for c in centres)
    share = pressure_ratio(zmp, c_left, c_right)
    # Variables x = (f_L, f_R, t_L (2), t_R (2)) / F: dimensionless forces and moments in metres.
    H = np.zeros((6, 6))
    H[2:, 2:] = np.eye(4)
    H[0, 0] = RATIO_WEIGHT**2
    g = np.zeros(6)
    g[0] = -(RATIO_WEIGHT**2) * share
    A = np.zeros((3, 6))
    A[0, :2] = 1.0
    A[1:, 0], A[1:, 1] = c_left, c_right
    A[1:, 2:4], A[1:, 4:6] = np.eye(2), np.eye(2)
    b = np.r_[1.0, zmp]
    C = np.zeros((8, 6))
    half = np.asarray(half_size, dtype=float)
    for foot, yaw in enumerate(yaws):
        axes = _sole_rows(yaw)
        rows = slice(4 * foot, 4 * foot + 4)
        C[rows, 2 + 2 * foot : 4 + 2 * foot] = np.vstack([axes, -axes])
        C[rows, foot] = -np.r_[half, half]  # u.t - a f <= 0, v.t - b f <= 0, and the opposite sides
    lower = np.r_[0.0, 0.0, np.full(4, -np.inf)]  # f_i >= 0 (the moments are bounded by the soles)
    upper = np.r_[1.0, 1.0, np.full(4, np.inf)]
    qp = proxsuite.proxqp.dense.QP(6, 3, 8, True)
    qp.settings.eps_abs = 1e-10
    qp.settings.eps_rel = 0.0
    qp.settings.verbose = False
    qp.settings.primal_infeasibility_solving = True  # a ZMP outside the hull: the closest split
    qp.init(H, g, A, b, C, np.full(8, -np.inf), np.zeros(8), lower, upper)
    qp.solve()
    x = np.asarray(qp.results.x)
    forces = F * np.clip(x[:2], 0.0, 1.0)
    cops = np.empty((2, 2))
    for foot, centre in enumerate((c_left, c_right)):
        load, moment = x[foot], x[2 + 2 * foot : 4 + 2 * foot]
        axes = _sole_rows(yaws[foot])
        local = axes @ moment / load if load > UNLOADED else np.zeros(2)
        cops[foot] = centre + axes.T @ np.clip(local, -half, half)  # in its sole, to the solver's tolerance
    return FootWrenches(forces, cops)


__all__ = ["FootWrenches", "distribute_wrench", "pressure_ratio"]
