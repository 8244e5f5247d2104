"""Differential-IK tasks: each turns the current kinematics into rows ``J v ≈ e`` (or ``J v = e``).

A task's ``rows(kin)`` returns ``(J, e)`` with ``J`` of shape (m, nv) and ``e`` of shape (m,), both in
velocity units: ``e = gain * error / dt + feed-forward``. Costs are weighted by ``weight``; equality
tasks (``equality = True``) become hard constraints of the QP.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

LOCAL = pin.ReferenceFrame.LOCAL
MAX_LINEAR_SPEED = 1.0
"""Cap [m/s] on the error-correction part of linear task velocities (keeps big target jumps feasible)."""
MAX_ANGULAR_SPEED = 3.0
"""Cap [rad/s] on the error-correction part of angular task velocities."""


def clip_norm(vec: np.ndarray, limit: float) -> np.ndarray:
    """``vec`` scaled down so that its Euclidean norm is at most ``limit``."""
    norm = math.sqrt(vec @ vec)
    return vec if norm <= limit else vec * (limit / norm)


def _clip_norm_in_place(vec: np.ndarray, limit: float) -> None:
    """:func:`clip_norm` of ``vec`` written into ``vec`` (a view: one of the halves of a 6-D error)."""
    norm = math.sqrt(vec @ vec)
    if norm > limit:
        vec *= limit / norm


@dataclass
class Kinematics:
    """Kinematic quantities at one configuration, computed once per IK step and shared by all tasks."""

    model: pin.Model
    data: pin.Data
    q: np.ndarray
    dt: float
    com: np.ndarray = field(init=False)
    com_jacobian: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        pin.computeJointJacobians(self.model, self.data, self.q)
        pin.updateFramePlacements(self.model, self.data)
        # From the kinematics just computed (the variant taking q runs them again: the same numbers).
        self.com_jacobian = pin.jacobianCenterOfMass(self.model, self.data, False)
        self.com = self.data.com[0].copy()

    def frame_jacobian(self, frame_id: int) -> np.ndarray:
        """6 x nv Jacobian of ``frame_id`` in its LOCAL frame (linear rows first)."""
        return pin.getFrameJacobian(self.model, self.data, frame_id, LOCAL)

    def pose(self, frame_id: int) -> pin.SE3:
        return self.data.oMf[frame_id]


@dataclass
class ComTask:
    """Track a world CoM position (optionally with a feed-forward CoM velocity)."""

    target: np.ndarray
    weight: float = 100.0
    gain: float = 0.5
    velocity: np.ndarray | None = None
    mask: np.ndarray | None = None
    """Optional boolean (3,) selecting the controlled axes."""
    equality: bool = False

    def rows(self, kin: Kinematics) -> tuple[np.ndarray, np.ndarray]:
        e = clip_norm(self.gain * (np.asarray(self.target) - kin.com) / kin.dt, MAX_LINEAR_SPEED)
        if self.velocity is not None:
            e = e + self.velocity
        J = kin.com_jacobian
        if self.mask is not None:
            return J[self.mask], e[self.mask]
        return J, e


@dataclass
class FramePoseTask:
    """Track a 6-D frame pose (error ``log6(T^-1 T*)`` in the local frame). As an equality: a fixed foot."""

    frame_id: int
    target: pin.SE3
    weight: float = 100.0
    gain: float = 0.5
    velocity: np.ndarray | None = None
    """Optional feed-forward spatial velocity (6,), world-aligned (linear, angular)."""
    equality: bool = False

    def rows(self, kin: Kinematics) -> tuple[np.ndarray, np.ndarray]:
        pose = kin.pose(self.frame_id)
        relative = pose.actInv(self.target)
        err = pin.log6(relative).vector
        J = pin.Jlog6(relative) @ kin.frame_jacobian(self.frame_id)
        e = self.gain * err / kin.dt
        _clip_norm_in_place(e[:3], MAX_LINEAR_SPEED)
        _clip_norm_in_place(e[3:], MAX_ANGULAR_SPEED)
        if self.velocity is not None:
            rot_t = pose.rotation.T
            e = e + np.concatenate([rot_t @ self.velocity[:3], rot_t @ self.velocity[3:]])
        return J, e


@dataclass
class OrientationTask:
    """Track a frame orientation only (error ``log3(R^T R*)`` in the local frame)."""

    frame_id: int
    target: np.ndarray
    weight: float = 10.0
    gain: float = 0.5
    equality: bool = False

    def rows(self, kin: Kinematics) -> tuple[np.ndarray, np.ndarray]:
        rot = kin.pose(self.frame_id).rotation
        rel = rot.T @ self.target
        err = pin.log3(rel)
        J = pin.Jlog3(rel) @ kin.frame_jacobian(self.frame_id)[3:6]
        return J, clip_norm(self.gain * err / kin.dt, MAX_ANGULAR_SPEED)


@dataclass
class PostureTask:
    """Pull the actuated joints toward a reference configuration ``q_ref`` (nq,)."""

    q_ref: np.ndarray
    weight: float = 0.1
    gain: float = 0.1
    equality: bool = False

    def rows(self, kin: Kinematics) -> tuple[np.ndarray, np.ndarray]:
        J = actuated_rows(kin.model.nv)
        e = self.gain * (self.q_ref[7:] - kin.q[7:]) / kin.dt
        return J, e


@functools.lru_cache(maxsize=4)
def actuated_rows(nv: int) -> np.ndarray:
    """The rows (nv - 6, nv) of the identity that select the actuated joints of ``v`` (read-only: the
    posture task's Jacobian, the same at every step)."""
    rows = np.eye(nv)[6:]
    rows.flags.writeable = False
    return rows


Task = ComTask | FramePoseTask | OrientationTask | PostureTask
