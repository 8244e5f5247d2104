"""Gravity compensation through position servos: the joint torques that hold a configuration still,
sent as target offsets.

A position servo applies ``tau = kp (q_target - q) - kv q'``: held still under a load ``tau_g``, the
joint sits ``tau_g / kp`` from its target.  On a walking humanoid the stance leg's joints sag under
the weight and tilt the whole body about the stance sole: the swing foot of Talos lands up to 13 mm
inside its footstep.  :class:`GravityCompensation` moves each target by
``share * tau_g / kp``, with ``tau_g`` the static joint torques of the IK's configuration
(:func:`static_joint_torques`: in double support the soles' wrenches of least norm) and ``kp`` the
servos' nominal stiffness (the spec's, not the simulated robot's: a gain error stays an error).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from humanoid_srf.params.gains import check_fraction
from humanoid_srf.robot.ik import IKTargets
from humanoid_srf.robot.model import RobotModel


def static_joint_torques(
    robot: RobotModel, q: np.ndarray, soles: tuple[int, ...], data: pin.Data
) -> np.ndarray:
    """The generalized forces (nv,) that hold ``q`` still under gravity on the sole frames ``soles``:
    ``g(q) - J^T f``, with ``J`` the soles' stacked Jacobians (6 rows each, world-aligned at each sole
    frame) and ``f`` their wrenches of least norm that balance the floating base, ``J[:, :6]^T f =
    g(q)[:6]`` (on one sole, its one wrench).  The base rows of the result are zero; the rest are the
    joint torques.  ``data`` is overwritten."""
    model = robot.model
    gravity = pin.computeGeneralizedGravity(model, data, q).copy()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    jacobian = np.vstack([pin.getFrameJacobian(model, data, sole, frame) for sole in soles])
    wrenches = np.linalg.lstsq(jacobian[:, :6].T, gravity[:6], rcond=None)[0]
    return gravity - jacobian.T @ wrenches


class GravityCompensation:
    """Position targets that hold the IK's configuration against gravity (module docstring).

    Args:
        robot: the IK's model.
        stiffness: the servos' nominal ``kp`` per velocity index (nv,) [N m/rad]; ``inf`` where no
            servo acts (the floating base).
        share: the share of the static torques compensated [-], in [0, 1] (0: none; else a
            :class:`~humanoid_srf.params.types.ConfigError` naming ``share``).
        data: the Pinocchio data to compute in (overwritten; a new one when None).
    """

    def __init__(
        self, robot: RobotModel, stiffness: np.ndarray, share: float, data: pin.Data | None = None
    ) -> None:
        share = check_fraction(share, "share")
        if robot.model.nq != robot.model.nv + 1:
            raise ValueError("the model must be a free flyer and 1-dof joints")
        self.robot = robot
        self.share = share
        self.data = robot.model.createData() if data is None else data
        compliance = np.zeros(robot.model.nv)
        np.divide(1.0, stiffness, out=compliance, where=np.isfinite(stiffness) & (stiffness > 0))
        #: ``share / kp`` per velocity index of a 1-dof joint (0 on the base).
        self._per_torque = share * compliance[6:]

    def targets(self, q: np.ndarray, targets: IKTargets) -> np.ndarray:
        """The servo targets (nq,) for the IK's configuration ``q`` reached for ``targets``, whose
        contact flags say which soles carry the weight."""
        if self.share == 0.0:
            return q
        robot = self.robot
        soles = tuple(
            sole
            for sole, contact in (
                (robot.left_sole_id, targets.left_contact),
                (robot.right_sole_id, targets.right_contact),
            )
            if contact
        )
        tau = static_joint_torques(robot, q, soles, self.data)
        command = q.copy()
        command[7:] += self._per_torque * tau[6:]
        return command
