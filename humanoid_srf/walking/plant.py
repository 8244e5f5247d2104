"""The simulated robot: a robot spec in MuJoCo, driven through its position actuators.

:class:`RobotPlant` holds the MuJoCo model and data and the Pinocchio model the controller uses on them;
it knows nothing of walking: it takes joint targets and external wrenches and steps the physics.

A simulation that diverges (a huge push: MuJoCo's accelerations or state not finite or huge) is not
reset by MuJoCo to the initial pose (its auto-reset is off, since a reset robot would report the
distance of a fresh start): the plant goes back to the state before the control period that diverged
and says so in :attr:`RobotPlant.divergence`, which the walk reports as its fall.  MuJoCo's own warning
handler, which prints the warning and writes ``MUJOCO_LOG.TXT`` in the working directory, is replaced
by one that keeps a divergence for that report and prints any other warning on stderr.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field

import mujoco
import numpy as np

from humanoid_srf.params.spec import RobotSpec
from humanoid_srf.robot.mjcf import load_mujoco_model
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.walking.model_errors import ModelErrors, apply_to_model
from humanoid_srf.walking.sensing import Sensors

#: MuJoCo's warnings of a diverged simulation.
DIVERGED = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
)
#: The last warning MuJoCo gave in this process (:func:`_warning`).
_last_warning: list[str] = [""]


def _warning(message: str) -> None:
    """MuJoCo's warning handler: keep the message (a divergence becomes the walk's fall reason), and
    print the others on stderr, not into ``MUJOCO_LOG.TXT``."""
    _last_warning[0] = message.strip()
    if "Nan, Inf or huge value" not in message:
        print(f"MuJoCo warning: {message.strip()}", file=sys.stderr)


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
    #: The servos' nominal stiffness kp per velocity index (nv,) [N m/rad] (the spec's, before model
    #: errors; ``inf`` where no servo acts, the floating base).
    servo_stiffness: np.ndarray
    #: Why the simulation diverged ("" while it has not): the state is the last one before it.
    divergence: str = field(default="", init=False)
    #: MuJoCo's counters of the :data:`DIVERGED` warnings: views of ``mj_data``, fetched once.
    _divergence_warnings: tuple[mujoco.MjWarningStat, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._divergence_warnings = tuple(self.mj_data.warning[int(w)] for w in DIVERGED)

    @classmethod
    def load(cls, spec: RobotSpec, control_period: float, errors: ModelErrors | None = None) -> RobotPlant:
        """Load the models of ``spec`` (installed packages and its folder of ``models/``) and reset to
        keyframe 0; ``errors`` edit the MuJoCo model only (payload, masses, friction, gains), never the
        Pinocchio one."""
        robot = load_robot_model(spec)
        mj_model = load_mujoco_model(spec)
        mj_model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_AUTORESET)
        if mujoco.get_mju_user_warning() is not _warning:
            mujoco.set_mju_user_warning(_warning)
        mj_data = mujoco.MjData(mj_model)
        stiffness = -mj_model.actuator_biasprm[:, 1].copy()  # kp of each position servo, as specified
        if errors is not None:
            apply_to_model(mj_model, errors, spec)
            mujoco.mj_setConst(mj_model, mj_data)
        mujoco.mj_resetDataKeyframe(mj_model, mj_data, 0)
        mujoco.mj_forward(mj_model, mj_data)
        joint_map = JointMap.from_models(robot, mj_model)
        servo_stiffness = np.full(robot.model.nv, np.inf)
        servo_stiffness[joint_map.ctrl_pin_v_idx] = stiffness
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
            servo_stiffness=servo_stiffness,
        )

    def actuate(self, q_previous: np.ndarray, q: np.ndarray) -> None:
        """One control period: the actuator targets ramp from ``q_previous`` to ``q`` (Pinocchio
        configurations) over the physics steps, since a jump of one IK step makes torque spikes.  A
        period that diverges is undone (module docstring, :attr:`divergence`)."""
        model, data = self.mj_model, self.mj_data
        before = (data.time, data.qpos.copy(), data.qvel.copy(), data.act.copy())
        targets = data.ctrl  # a view of MuJoCo's buffer, fetched once
        for ctrl in self.joint_map.interpolated_ctrl(q_previous, q, self.physics_steps):
            targets[:] = ctrl
            mujoco.mj_step(model, data)
        if not self.divergence and self._diverged():
            said = _last_warning[0].split(". ")[0] or "a state that is not finite"
            self.divergence = f"the simulation diverged, MuJoCo: {said}"
            data.time, data.qpos[:], data.qvel[:], data.act[:] = before
            mujoco.mj_forward(self.mj_model, data)

    def _diverged(self) -> bool:
        data = self.mj_data
        warned = any(warning.number for warning in self._divergence_warnings)
        return warned or not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all())

    def apply_wrench(self, wrench: np.ndarray) -> None:
        """Set the external wrench (6,: force then torque, world frame) on the pushed body."""
        self.mj_data.xfrc_applied[self.pushed_body] = wrench

    def base_position(self) -> np.ndarray:
        """Position (3,) of the floating base (world)."""
        return self.mj_data.qpos[:3].copy()
