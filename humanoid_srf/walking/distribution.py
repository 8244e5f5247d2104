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

from humanoid_srf.walking.geometry import sole_axes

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
    return float(((np.asarray(zmp) - right) @ axis / (axis @ axis)).clip(0.0, 1.0))


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


#: The parts of the QP that do not depend on the feet: the cost's Hessian (torques, and the ratio
#: term on f_L), the bounds 0 <= f_i <= F on the forces, the one-sided bounds of the sole rows.
_HESSIAN = _read_only(np.diag([RATIO_WEIGHT**2, 0.0, 1.0, 1.0, 1.0, 1.0]))
_LOWER = _read_only(np.array([0.0, 0.0, -np.inf, -np.inf, -np.inf, -np.inf]))
_UPPER = _read_only(np.array([1.0, 1.0, np.inf, np.inf, np.inf, np.inf]))
_SOLE_ROWS_LOWER = _read_only(np.full(8, -np.inf))
_SOLE_ROWS_UPPER = _read_only(np.zeros(8))


def _equalities(zmp: np.ndarray, c_left: np.ndarray, c_right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``A x = b`` (3, 6): the forces add up to F, the moments about the origin to ``F zmp``."""
    A = np.zeros((3, 6))
    A[0, :2] = 1.0
    A[1:, 0], A[1:, 1] = c_left, c_right
    A[1, 2] = A[2, 3] = A[1, 4] = A[2, 5] = 1.0
    return A, np.array([1.0, zmp[0], zmp[1]])


def _sole_inequalities(axes: tuple[np.ndarray, np.ndarray], half: np.ndarray) -> np.ndarray:
    """``C x <= 0`` (8, 6): each sole's moment within its CoP bounds, ``u.t - a f <= 0``,
    ``v.t - b f <= 0`` and the opposite sides (``axes``: each sole's
    :func:`~humanoid_srf.walking.geometry.sole_axes`)."""
    C = np.zeros((8, 6))
    for foot, rows in enumerate(axes):
        block = slice(4 * foot, 4 * foot + 4)
        C[block, 2 + 2 * foot : 4 + 2 * foot] = np.concatenate((rows, -rows))
        C[block, foot] = -np.concatenate((half, half))
    return C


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
    g = np.zeros(6)
    g[0] = -(RATIO_WEIGHT**2) * share
    A, b = _equalities(zmp, c_left, c_right)
    half = np.asarray(half_size, dtype=float)
    axes = (sole_axes(yaws[0]), sole_axes(yaws[1]))
    qp = proxsuite.proxqp.dense.QP(6, 3, 8, True)
    qp.settings.eps_abs = 1e-10
    qp.settings.eps_rel = 0.0
    qp.settings.verbose = False
    qp.settings.primal_infeasibility_solving = True  # a ZMP outside the hull: the closest split
    C = _sole_inequalities(axes, half)
    qp.init(_HESSIAN, g, A, b, C, _SOLE_ROWS_LOWER, _SOLE_ROWS_UPPER, _LOWER, _UPPER)
    qp.solve()
    x = np.asarray(qp.results.x)
    forces = F * x[:2].clip(0.0, 1.0)
    cops = np.empty((2, 2))
    for foot, centre in enumerate((c_left, c_right)):
        load, moment = x[foot], x[2 + 2 * foot : 4 + 2 * foot]
        local = axes[foot] @ moment / load if load > UNLOADED else np.zeros(2)
        # In its sole, to the solver's tolerance.
        cops[foot] = centre + axes[foot].T @ local.clip(-half, half)
    return FootWrenches(forces, cops)


__all__ = ["FootWrenches", "distribute_wrench", "pressure_ratio"]
