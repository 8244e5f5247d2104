"""The simulated robot: a robot spec in MuJoCo, driven through its position actuators.

:class:`RobotPlant` holds the MuJoCo model and data and the Pinocchio model the controller uses on them;
it knows nothing of walking: it takes joint targets and external wrenches and steps the physics.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from humanoid_srf.params.spec import RobotSpec
from humanoid_srf.robot.mjcf import load_mujoco_model
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.walking.model_errors import ModelErrors, apply_to_model
from humanoid_srf.walking.sensing import Sensors


@dataclass
class RobotPlant:
    """A robot in MuJoCo, at the keyframe pose, and the models the controller uses on it.

    Attributes:
        robot: the Pinocchio model (the IK's and the sensors').
        mj_model, mj_data: the simulation.
        joint_map: Pinocchio <-> MuJoCo joint order.
        sensors: reads the simulation into Pinocchio quantities.
        physics_steps: MuJoCo steps per control period (the IK period over ``mj_model.opt.timestep``).
        body_names, body_ids: the bodies the recording draws (all but the world).
        pushed_body: id of the body a push acts on (the spec's ``frames.pushed``).
    """

    robot: RobotModel
    mj_model: mujoco.MjModel
    mj_data: mujoco.MjData
    joint_map: JointMap
    sensors: Sensors
    physics_steps: int
    body_names: tuple[str, ...]
    body_ids: np.ndarray
    pushed_body: int

    @classmethod
    def load(cls, spec: RobotSpec, control_period: float, errors: ModelErrors | None = None) -> RobotPlant:
        """Load the models of ``spec`` (installed packages and its folder of ``models/``) and reset to
        keyframe 0; ``errors`` edit the MuJoCo model only (payload, masses, friction, gains), never the
        Pinocchio one."""
        robot = load_robot_model(spec)
        mj_model = load_mujoco_model(spec)
        mj_data = mujoco.MjData(mj_model)
        if errors is not None:
            apply_to_model(mj_model, errors, spec)
            mujoco.mj_setConst(mj_model, mj_data)
        mujoco.mj_resetDataKeyframe(mj_model, mj_data, 0)
        mujoco.mj_forward(mj_model, mj_data)
        joint_map = JointMap.from_models(robot, mj_model)
        body_ids = np.arange(1, mj_model.nbody)
        names = tuple(mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_BODY, int(i)) for i in body_ids)
        return cls(
            robot=robot,
            mj_model=mj_model,
            mj_data=mj_data,
            joint_map=joint_map,
            sensors=Sensors(robot, joint_map, mj_model),
            physics_steps=max(1, round(control_period / mj_model.opt.timestep)),
            body_names=names,
            body_ids=body_ids,
            pushed_body=mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_BODY, spec.frames.pushed),
        )

    def actuate(self, q_previous: np.ndarray, q: np.ndarray) -> None:
        """One control period: the actuator targets ramp from ``q_previous`` to ``q`` (Pinocchio
        configurations) over the physics steps, since a jump of one IK step makes torque spikes."""
        model, data = self.mj_model, self.mj_data
        targets = data.ctrl  # a view of MuJoCo's buffer, fetched once
        for ctrl in self.joint_map.interpolated_ctrl(q_previous, q, self.physics_steps):
            targets[:] = ctrl
            mujoco.mj_step(model, data)

    def apply_wrench(self, wrench: np.ndarray) -> None:
        """Set the external wrench (6,: force then torque, world frame) on the pushed body."""
        self.mj_data.xfrc_applied[self.pushed_body] = wrench

    def base_position(self) -> np.ndarray:
        """Position (3,) of the floating base (world)."""
        return self.mj_data.qpos[:3].copy()
