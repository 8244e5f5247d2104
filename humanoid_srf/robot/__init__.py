"""Robot layer: the models of a robot spec (Pinocchio + MuJoCo), joint mapping, whole-body IK and
swing trajectories.

Independent of the MPC: it takes numbers (CoM targets, foot poses) and returns configurations.
The MuJoCo model helpers (``load_mujoco_model``, ``load_mujoco_spec``) live in
:mod:`humanoid_srf.robot.mjcf` and are imported lazily here.
"""

from __future__ import annotations

from typing import Any

from humanoid_srf.robot.ik import IKInfo, IKTargets, IKWeights, WholeBodyIK
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.robot.paths import RobotDataNotFoundError, robots_dir
from humanoid_srf.robot.swing import SwingSample, pose_from_xy_yaw, swing_foot_trajectory

_LAZY_MJCF = ("load_mujoco_model", "load_mujoco_spec")


def __getattr__(name: str) -> Any:
    """Lazy access to the MJCF helpers (keeps ``python -m humanoid_srf.robot.mjcf`` warning-free)."""
    if name in _LAZY_MJCF:
        from humanoid_srf.robot import mjcf

        return getattr(mjcf, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "IKInfo",
    "IKTargets",
    "IKWeights",
    "JointMap",
    "RobotDataNotFoundError",
    "RobotModel",
    "SwingSample",
    "WholeBodyIK",
    "load_mujoco_model",
    "load_mujoco_spec",
    "load_robot_model",
    "pose_from_xy_yaw",
    "robots_dir",
    "swing_foot_trajectory",
]
