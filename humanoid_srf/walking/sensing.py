"""What the walking loop measures in MuJoCo: CoM state, CoP from contact forces, falls."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from humanoid_srf.robot.mjcf import SOLE_BOX_GEOMS
from humanoid_srf.robot.model import JointMap, RobotModel


@dataclass(frozen=True)
class FootContact:
    """The measured contact of one sole with the floor (world frame).

    Attributes:
        force: resultant contact force (3,) [N].
        cop: centre of pressure (2,) of this foot's contact forces [m], None without contact.
    """

    force: np.ndarray
    cop: np.ndarray | None

    @property
    def normal_force(self) -> float:
        return float(self.force[2])


NO_CONTACT = FootContact(np.zeros(3), None)


@dataclass(frozen=True)
class ContactState:
    """Ground contact of the soles: the net measured CoP (None without contact), which soles touch, and
    the contact of each foot (the wrench-sensor view: force and CoP per sole)."""

    cop: np.ndarray | None
    normal_force: float
    left: bool
    right: bool
    other_geoms: tuple[str, ...]
    left_foot: FootContact = NO_CONTACT
    right_foot: FootContact = NO_CONTACT


@dataclass
class Sensors:
    """Reads the simulated robot (MuJoCo) into Pinocchio quantities."""

    robot: RobotModel
    joint_map: JointMap
    mj_model: mujoco.MjModel

    def __post_init__(self) -> None:
        self._data = self.robot.model.createData()
        self._floor = mujoco.mj_name2id(self.mj_model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        self._soles = [mujoco.mj_name2id(self.mj_model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in SOLE_BOX_GEOMS]
        self._force = np.zeros(6)

    def sole_centres(self, mj_data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Measured (x, y) of the centres of the left and right sole boxes (world)."""
        return mj_data.geom_xpos[self._soles[0], :2].copy(), mj_data.geom_xpos[self._soles[1], :2].copy()

    def sole_yaws(self, mj_data: mujoco.MjData) -> tuple[float, float]:
        """Measured yaws [rad] of the left and right sole boxes (world)."""
        yaws = []
        for geom in self._soles:
            xmat = mj_data.geom_xmat[geom]  # row-major 3 x 3 rotation
            yaws.append(float(np.arctan2(xmat[3], xmat[0])))
        return yaws[0], yaws[1]

    def configuration(self, mj_data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio ``(q, v)`` of the simulated robot."""
        q = self.joint_map.mujoco_to_pin_q(mj_data.qpos)
        v = self.joint_map.mujoco_to_pin_v(mj_data.qpos, mj_data.qvel)
        return q, v

    def com(self, mj_data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Measured CoM position and velocity (world)."""
        q, v = self.configuration(mj_data)
        pin.centerOfMass(self.robot.model, self._data, q, v)
        return self._data.com[0].copy(), self._data.vcom[0].copy()

    def contacts(self, mj_data: mujoco.MjData) -> ContactState:
        """CoP of the floor contact forces (``sum f_z p / sum f_z``), per foot and for both, the force of
        each foot, and which geoms touch the floor."""
        forces = [np.zeros(3), np.zeros(3)]
        moments = [np.zeros(2), np.zeros(2)]
        touching = [False, False]
        others = []
        for i in range(mj_data.ncon):
            contact = mj_data.contact[i]
            pair = {contact.geom1, contact.geom2}
            if self._floor not in pair:
                continue
            geom = (pair - {self._floor}).pop() if len(pair) == 2 else self._floor
            if geom not in self._soles:
                others.append(mujoco.mj_id2name(self.mj_model, mujoco.mjtObj.mjOBJ_GEOM, geom) or str(geom))
                continue
            foot = self._soles.index(geom)
            touching[foot] = True
            mujoco.mj_contactForce(self.mj_model, mj_data, i, self._force)
            world = np.asarray(contact.frame).reshape(3, 3).T @ self._force[:3]
            world[2] = abs(world[2])
            forces[foot] += world
            moments[foot] += world[2] * np.asarray(contact.pos[:2])
        feet = [
            FootContact(f, m / f[2] if f[2] > 1e-6 else None) for f, m in zip(forces, moments, strict=True)
        ]
        total = forces[0][2] + forces[1][2]
        cop = (moments[0] + moments[1]) / total if total > 1e-6 else None
        return ContactState(cop, total, touching[0], touching[1], tuple(others), feet[0], feet[1])


def trunk_tilt(mj_data: mujoco.MjData) -> float:
    """Angle [rad] between the base's z axis and the vertical."""
    _, x, y, _ = mj_data.qpos[3:7]
    z_axis_z = 1.0 - 2.0 * (x * x + y * y)
    return float(np.arccos(np.clip(z_axis_z, -1.0, 1.0)))
