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
        self._sole_foot = {geom: foot for foot, geom in enumerate(self._soles)}
        self._force = np.zeros(6)

    @property
    def data(self) -> pin.Data:
        """The Pinocchio data the CoM is computed in (from scratch at every call: users that also compute
        what they read before reading it may share it)."""
        return self._data

    def sole_centres(self, mj_data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Measured (x, y) of the centres of the left and right sole boxes (world)."""
        left, right = mj_data.geom_xpos[self._soles, :2]  # rows of one copy
        return left, right

    def sole_yaws(self, mj_data: mujoco.MjData) -> tuple[float, float]:
        """Measured yaws [rad] of the left and right sole boxes (world)."""
        xmat = mj_data.geom_xmat[self._soles]  # row-major 3 x 3 rotations
        left, right = np.arctan2(xmat[:, 3], xmat[:, 0]).tolist()  # element by element the scalar arctan2
        return left, right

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
        each foot, and which geoms touch the floor.  A sole contact's force (MuJoCo's, in the contact
        frame) is rotated to the world and summed into its foot's force and moment ``f_z p`` contact by
        contact, in MuJoCo's order, on Python floats (a sole has at most a few contacts: numpy's
        per-call cost would be most of the time)."""
        feet, others = self._floor_contacts(mj_data)
        sums = [[0.0] * 5, [0.0] * 5]  # per foot: the world force (3) and the moment f_z p (2)
        if feet[0] or feet[1]:
            contact, wrench = mj_data.contact, self._force
            frames, positions = contact.frame.tolist(), contact.pos.tolist()
            for total, rows in zip(sums, feet, strict=True):
                for i in rows:
                    mujoco.mj_contactForce(self.mj_model, mj_data, i, wrench)
                    f0, f1, f2 = wrench[:3].tolist()
                    r = frames[i]  # rows: the contact normal and tangents in the world
                    force = (r[0] * f0 + r[3] * f1 + r[6] * f2, r[1] * f0 + r[4] * f1 + r[7] * f2)
                    normal = abs(r[2] * f0 + r[5] * f1 + r[8] * f2)
                    x, y = positions[i][:2]
                    for k, value in enumerate((*force, normal, normal * x, normal * y)):
                        total[k] += value
        sole = [_foot_contact(total) for total in sums]
        normal = sums[0][2] + sums[1][2]
        cop = None
        if normal > 1e-6:
            cop = np.array([(sums[0][3] + sums[1][3]) / normal, (sums[0][4] + sums[1][4]) / normal])
        return ContactState(cop, normal, bool(feet[0]), bool(feet[1]), others, sole[0], sole[1])

    def _floor_contacts(self, mj_data: mujoco.MjData) -> tuple[tuple[list[int], list[int]], tuple[str, ...]]:
        """The indices of the contacts of the (left, right) sole boxes with the floor, and the names of
        the other geoms that touch the floor."""
        contact, floor = mj_data.contact, self._floor
        feet: tuple[list[int], list[int]] = ([], [])
        others = []
        for i, (first, second) in enumerate(zip(contact.geom1.tolist(), contact.geom2.tolist(), strict=True)):
            if first == floor:
                geom = second
            elif second == floor:
                geom = first
            else:
                continue
            foot = self._sole_foot.get(geom)
            if foot is None:
                others.append(mujoco.mj_id2name(self.mj_model, mujoco.mjtObj.mjOBJ_GEOM, geom) or str(geom))
            else:
                feet[foot].append(i)
        return feet, tuple(others)


def _foot_contact(total: list[float]) -> FootContact:
    """The contact of one foot from its summed world force (3) and moment ``f_z p`` (2)."""
    normal = total[2]
    cop = np.array([total[3] / normal, total[4] / normal]) if normal > 1e-6 else None
    return FootContact(np.array(total[:3]), cop)


def trunk_tilt(mj_data: mujoco.MjData) -> float:
    """Angle [rad] between the base's z axis and the vertical."""
    _, x, y, _ = mj_data.qpos[3:7].tolist()
    return float(np.arccos(_clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0)))


def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip(x, lo, hi)`` of a float without its wrapper, as numpy clips: NaN stays NaN, then the
    larger of ``x`` and ``lo``, then the smaller of that and ``hi`` (the bound on a tie)."""
    if x != x:
        return x
    x = x if x > lo else lo
    return x if x < hi else hi
