"""Swing-foot trajectories: lift, move, touch down flat, with zero velocity and acceleration at both ends."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class SwingSample:
    """Swing-foot reference at one instant.

    Attributes:
        pose: world sole pose (flat: roll = pitch = 0).
        velocity: world-aligned spatial velocity (6,): linear (3) then angular (3).
    """

    pose: pin.SE3
    velocity: np.ndarray


def pose_from_xy_yaw(x: float, y: float, yaw: float, z: float = 0.0) -> pin.SE3:
    """Flat sole pose at (x, y, z) with heading ``yaw``."""
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return pin.SE3(rot, np.array([x, y, z], dtype=float))


def minimum_jerk(tau: float) -> tuple[float, float]:
    """Minimum-jerk blend s(tau) in [0, 1] and ds/dtau; zero 1st and 2nd derivatives at both ends."""
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    ds = 30.0 * tau**2 * (1.0 - tau) ** 2
    return s, ds


def _bell(tau: float) -> tuple[float, float]:
    """Height profile 64 tau^3 (1 - tau)^3 (peak 1 at tau = 0.5) and its tau-derivative."""
    b = 64.0 * tau**3 * (1.0 - tau) ** 3
    db = 192.0 * tau**2 * (1.0 - tau) ** 2 * (1.0 - 2.0 * tau)
    return b, db


def swing_foot_trajectory(
    start_xy_yaw: np.ndarray | Sequence[float],
    end_xy_yaw: np.ndarray | Sequence[float],
    t: float,
    duration: float,
    height: float,
    ground_z: float = 0.0,
) -> SwingSample:
    """Swing-foot pose and velocity at time ``t`` in ``[0, duration]`` (clamped outside).

    ``start_xy_yaw``, ``end_xy_yaw``: the three numbers ``(x, y, yaw)`` [m, m, rad] of lift-off and
    touch-down.  Horizontal position and yaw follow a quintic (minimum-jerk) blend; height follows the bell
    ``height * 64 tau^3 (1 - tau)^3``. Both have zero velocity and acceleration at lift-off and touch-down,
    and the sole stays flat.
    """
    if duration <= 0.0:
        raise ValueError("duration must be positive")
    # Python floats: the same IEEE operations as on numpy scalars, element by element.
    x0, y0, yaw0 = (float(v) for v in start_xy_yaw)
    x1, y1, yaw1 = (float(v) for v in end_xy_yaw)
    tau = min(max(t / duration, 0.0), 1.0)
    s, ds = minimum_jerk(tau)
    b, db = _bell(tau)
    dx, dy, turn = x1 - x0, y1 - y0, yaw1 - yaw0
    turn = float(np.arctan2(np.sin(turn), np.cos(turn)))  # shortest yaw turn
    pose = pose_from_xy_yaw(x0 + s * dx, y0 + s * dy, yaw0 + s * turn, ground_z + height * b)
    inside = 0.0 < t / duration < 1.0
    rate = 1.0 / duration if inside else 0.0
    linear = (ds * dx * rate, ds * dy * rate, height * db * rate)
    velocity = np.array([*linear, 0.0 * rate, 0.0 * rate, ds * turn * rate])
    return SwingSample(pose=pose, velocity=velocity)
