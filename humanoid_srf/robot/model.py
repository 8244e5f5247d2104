"""Pinocchio model of a robot spec (free-flyer root) and the name-based map to the MuJoCo model.

Conventions (verified, see ``tests/test_robot_model.py``):

* Pinocchio ``q[3:7]`` is the base quaternion (x, y, z, w); MuJoCo ``qpos[3:7]`` is (w, x, y, z).
* Pinocchio ``v[0:3]`` is the base linear velocity in the base frame; MuJoCo ``qvel[0:3]`` is in the world
  frame. Angular velocity ``[3:6]`` is in the base frame in both.
* Joint orders may differ (Talos: Pinocchio legs, torso, arms, head; MuJoCo torso, head, arms, legs):
  everything is mapped by joint name.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
import pinocchio as pin

from humanoid_srf.params.spec import RobotSpec
from humanoid_srf.params.types import ConfigError
from humanoid_srf.robot.paths import robot_file

#: Names of the sole frames added under the foot links when the sole plane is below their origin.
ADDED_SOLE_FRAMES = ("left_sole", "right_sole")
#: Relative tolerance on the URDF's total mass against the spec's.
MASS_TOLERANCE = 1e-6


@dataclass(frozen=True)
class RobotModel:
    """Pinocchio model of a robot plus the frame ids and reference posture the walking stack uses.

    Build it with :func:`load_robot_model`. ``model`` must be treated as read-only; create per-user
    ``pin.Data`` with ``model.createData()``.
    """

    spec: RobotSpec
    model: pin.Model
    q_ref: np.ndarray
    left_sole_id: int
    right_sole_id: int
    torso_id: int
    pelvis_id: int
    joint_names: tuple[str, ...]
    """Names of the 1-dof (actuated) joints in Pinocchio order (``q[7:]``, ``v[6:]``)."""
    mass: float = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", float(sum(inertia.mass for inertia in self.model.inertias)))

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    def sole_id(self, side: str) -> int:
        """Frame id of the ``"left"`` or ``"right"`` sole."""
        if side == "left":
            return self.left_sole_id
        if side == "right":
            return self.right_sole_id
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")

    def com(self, q: np.ndarray, data: pin.Data | None = None) -> np.ndarray:
        """Centre of mass position (world) at ``q``."""
        data = data or self.model.createData()
        return pin.centerOfMass(self.model, data, q).copy()

    def frame_pose(self, q: np.ndarray, frame_id: int, data: pin.Data | None = None) -> pin.SE3:
        """World pose of ``frame_id`` at ``q``."""
        data = data or self.model.createData()
        pin.framesForwardKinematics(self.model, data, q)
        return pin.SE3(data.oMf[frame_id])


def load_robot_model(spec: RobotSpec) -> RobotModel:
    """Build the Pinocchio model of ``spec`` (its URDF with a free-flyer root), its sole frames and its
    reference posture (:func:`reference_configuration`).

    With an SRDF, its rotor inertias give ``model.armature`` (Talos: 0.1 on actuated joints, as in the
    MJCF); without, the spec's ``actuators.armature``.

    Raises:
        ConfigError: the URDF's mass is not the spec's ``mass``.
    """
    model = pin.buildModelFromUrdf(str(robot_file(spec.model.urdf)), pin.JointModelFreeFlyer())
    mass = float(sum(inertia.mass for inertia in model.inertias))
    if abs(mass - spec.mass) > MASS_TOLERANCE * spec.mass:
        raise ConfigError("mass", f"the URDF of {spec.name} weighs {mass} kg, the spec says {spec.mass} kg")
    if spec.model.srdf:
        pin.loadReferenceConfigurations(model, str(robot_file(spec.model.srdf)), False)
        pin.loadRotorParameters(model, str(robot_file(spec.model.srdf)), False)
    else:
        model.armature[6:] = spec.actuators.armature
    sole_ids = [
        _sole_frame(model, link, name, spec.frames.sole_height)
        for link, name in zip((spec.frames.left_foot, spec.frames.right_foot), ADDED_SOLE_FRAMES, strict=True)
    ]
    names = tuple(str(n) for n in model.names[2:])
    return RobotModel(
        spec=spec,
        model=model,
        q_ref=reference_configuration(spec, model, sole_ids[0]),
        left_sole_id=sole_ids[0],
        right_sole_id=sole_ids[1],
        torso_id=_frame_id(model, spec.frames.torso, "frames.torso"),
        pelvis_id=_frame_id(model, spec.frames.pelvis, "frames.pelvis"),
        joint_names=names,
    )


def _frame_id(model: pin.Model, name: str, field_name: str) -> int:
    """The id of the frame ``name`` (a :class:`ConfigError` naming ``field_name`` when it is missing)."""
    if not model.existFrame(name):
        raise ConfigError(field_name, f"{name!r} is not a link of the URDF")
    return int(model.getFrameId(name))


def _sole_frame(model: pin.Model, link: str, name: str, height: float) -> int:
    """The frame of a sole: the foot link itself when the sole plane is its origin, else a frame
    ``name`` added ``height`` [m] along its z axis."""
    parent = _frame_id(
        model, link, "frames.left_foot" if name == ADDED_SOLE_FRAMES[0] else "frames.right_foot"
    )
    if height == 0.0:
        return parent
    frame = model.frames[parent]
    placement = frame.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, height]))
    return int(model.addFrame(pin.Frame(name, frame.parentJoint, parent, placement, pin.FrameType.OP_FRAME)))


def reference_configuration(spec: RobotSpec, model: pin.Model, sole_id: int) -> np.ndarray:
    """The reference posture ``q`` of ``spec``: the SRDF state it names, or its ``[posture]`` joint
    angles with the base upright at the height that puts the soles on the floor (z = 0)."""
    posture = spec.posture
    if posture.srdf_state:
        if posture.srdf_state not in model.referenceConfigurations:
            raise ConfigError(
                "posture.srdf_state", f"{posture.srdf_state!r} is not a group state of the SRDF"
            )
        return np.array(model.referenceConfigurations[posture.srdf_state], dtype=float)
    q = pin.neutral(model)
    for joint, angle in zip(posture.joints, posture.angles, strict=True):
        if not model.existJointName(joint):
            raise ConfigError("posture.joints", f"{joint!r} is not a joint of the URDF")
        q[model.joints[model.getJointId(joint)].idx_q] = angle
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    q[2] -= float(data.oMf[sole_id].translation[2])
    return q


@dataclass(frozen=True)
class JointMap:
    """Index arrays mapping Pinocchio ``q``/``v`` to MuJoCo ``qpos``/``qvel``/``ctrl`` by joint name.

    Build it with :meth:`from_models`. All conversions are vectorised (no Python loop over joints).
    """

    pin_q_idx: np.ndarray
    """Pinocchio ``q`` indices of the 1-dof joints, paired with :attr:`mj_qpos_idx`."""
    mj_qpos_idx: np.ndarray
    pin_v_idx: np.ndarray
    mj_dof_idx: np.ndarray
    ctrl_pin_q_idx: np.ndarray
    """``ctrl[a] = q[ctrl_pin_q_idx[a]]`` for position actuators."""
    ctrl_pin_v_idx: np.ndarray
    """``v`` indices of the actuated joints in MuJoCo actuator order."""
    ctrl_kv_over_kp: np.ndarray
    """Per-actuator kv / kp of the position servos (0 for non-position actuators)."""
    mj_base_qpos: int
    mj_base_dof: int
    nq_mj: int
    nv_mj: int

    @classmethod
    def from_models(cls, robot: RobotModel, mj_model: mujoco.MjModel) -> JointMap:
        """Match every Pinocchio 1-dof joint to the MuJoCo joint of the same name (and its actuator).

        Raises:
            KeyError: a joint or actuator is missing on the MuJoCo side.
        """
        pm = robot.model
        pin_q, mj_q, pin_v, mj_v = [], [], [], []
        for name in robot.joint_names:
            jid = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid < 0:
                raise KeyError(f"joint {name!r} not in the MuJoCo model")
            pj = pm.joints[pm.getJointId(name)]
            pin_q.append(pj.idx_q)
            pin_v.append(pj.idx_v)
            mj_q.append(mj_model.jnt_qposadr[jid])
            mj_v.append(mj_model.jnt_dofadr[jid])
        free = np.flatnonzero(mj_model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
        if free.size != 1:
            raise KeyError("the MuJoCo model must have exactly one free joint")
        ctrl_idx, ctrl_vidx = [], []
        for a in range(mj_model.nu):
            if mj_model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT:
                raise KeyError(f"actuator {a} does not act on a joint")
            jname = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.actuator_trnid[a, 0])
            if jname not in robot.joint_names:
                raise KeyError(f"actuator {a} drives {jname!r}, unknown to Pinocchio")
            ctrl_idx.append(pm.joints[pm.getJointId(jname)].idx_q)
            ctrl_vidx.append(pm.joints[pm.getJointId(jname)].idx_v)
        kp = -mj_model.actuator_biasprm[:, 1]
        kv = -mj_model.actuator_biasprm[:, 2]
        ratio = np.divide(kv, kp, out=np.zeros(mj_model.nu), where=kp > 0)
        return cls(
            pin_q_idx=np.asarray(pin_q, dtype=int),
            mj_qpos_idx=np.asarray(mj_q, dtype=int),
            pin_v_idx=np.asarray(pin_v, dtype=int),
            mj_dof_idx=np.asarray(mj_v, dtype=int),
            ctrl_pin_q_idx=np.asarray(ctrl_idx, dtype=int),
            ctrl_pin_v_idx=np.asarray(ctrl_vidx, dtype=int),
            ctrl_kv_over_kp=ratio,
            mj_base_qpos=int(mj_model.jnt_qposadr[free[0]]),
            mj_base_dof=int(mj_model.jnt_dofadr[free[0]]),
            nq_mj=int(mj_model.nq),
            nv_mj=int(mj_model.nv),
        )

    def pin_to_mujoco_qpos(self, q: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Pinocchio ``q`` (7 + one per joint, quaternion xyzw) -> MuJoCo ``qpos`` (quaternion wxyz)."""
        qpos = np.zeros(self.nq_mj) if out is None else out
        b = self.mj_base_qpos
        qpos[b : b + 3] = q[0:3]
        qpos[b + 3] = q[6]
        qpos[b + 4 : b + 7] = q[3:6]
        qpos[self.mj_qpos_idx] = q[self.pin_q_idx]
        return qpos

    @functools.cached_property
    def _gathers(self) -> tuple[np.ndarray, np.ndarray]:
        """Index arrays ``(g_q, g_v)`` with ``q = qpos[g_q]`` (the base quaternion reordered to xyzw,
        not yet normalised) and ``v = qvel[g_v]`` (the base linear velocity still in the world frame):
        one gather each instead of a slice per part and a fancy assignment."""
        b, d = self.mj_base_qpos, self.mj_base_dof
        g_q = np.full(self.pin_q_idx.size + 7, -1)
        g_q[:7] = [b, b + 1, b + 2, b + 4, b + 5, b + 6, b + 3]
        g_q[self.pin_q_idx] = self.mj_qpos_idx
        g_v = np.full(self.pin_v_idx.size + 6, -1)
        g_v[:6] = np.arange(d, d + 6)
        g_v[self.pin_v_idx] = self.mj_dof_idx
        if (g_q < 0).any() or (g_v < 0).any():
            raise ValueError("the joint map covers the free flyer and 1-dof joints only")
        return g_q, g_v

    def mujoco_to_pin_q(self, qpos: np.ndarray) -> np.ndarray:
        """MuJoCo ``qpos`` -> Pinocchio ``q`` (quaternion normalised)."""
        q = qpos[self._gathers[0]]
        quat = qpos[self.mj_base_qpos + 3 : self.mj_base_qpos + 7]
        q[3:7] /= math.sqrt(quat @ quat)  # np.linalg.norm of a vector, without its wrapper
        return q

    def mujoco_to_pin_v(self, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """MuJoCo ``qvel`` (world-frame base linear velocity) -> Pinocchio ``v`` (base-frame)."""
        v = qvel[self._gathers[1]]
        b, d = self.mj_base_qpos, self.mj_base_dof
        v[0:3] = _quat_wxyz_to_matrix(qpos[b + 3 : b + 7]).T @ qvel[d : d + 3]
        return v

    def pin_to_mujoco_qvel(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Pinocchio ``v`` at configuration ``q`` -> MuJoCo ``qvel``."""
        qvel = np.zeros(self.nv_mj)
        d = self.mj_base_dof
        rot = pin.Quaternion(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix()
        qvel[d : d + 3] = rot @ v[0:3]
        qvel[d + 3 : d + 6] = v[3:6]
        qvel[self.mj_dof_idx] = v[self.pin_v_idx]
        return qvel

    def pin_q_to_ctrl(self, q: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """Position-actuator targets (MuJoCo actuator order) from a Pinocchio configuration.

        MuJoCo's position servo applies ``kp (ctrl - q) - kv qdot``: its damping opposes every motion.
        Given the desired velocity ``v`` (Pinocchio order), the target is shifted by ``(kv / kp) v_joint`` so
        that the servo applies ``kp (q* - q) + kv (v* - qdot)`` instead (velocity feed-forward).
        """
        ctrl = q[self.ctrl_pin_q_idx]
        if v is not None:
            ctrl = ctrl + self.ctrl_kv_over_kp * v[self.ctrl_pin_v_idx]
        return ctrl

    def interpolated_ctrl(self, q_prev: np.ndarray, q_next: np.ndarray, n_substeps: int) -> np.ndarray:
        """Actuator targets for ``n_substeps`` physics steps ramping linearly from ``q_prev`` to ``q_next``.

        Row ``i`` (shape ``(n_substeps, nu)``) is for physics step ``i``, ending exactly at ``q_next``.
        Sending ``q_next`` at once instead makes the stiff servos jump by one IK step (about 270 Nm
        knee spikes at lift-off with 10 ms IK steps).
        """
        a = q_prev[self.ctrl_pin_q_idx]
        b = q_next[self.ctrl_pin_q_idx]
        return a + _ramp(n_substeps) * (b - a)


@functools.lru_cache(maxsize=8)
def _ramp(n_substeps: int) -> np.ndarray:
    """The fractions ``i / n`` (n, 1), ``i = 1..n``, of :meth:`JointMap.interpolated_ctrl` (read-only)."""
    alpha = np.arange(1, n_substeps + 1, dtype=float)[:, None] / n_substeps
    alpha.flags.writeable = False
    return alpha


def _quat_wxyz_to_matrix(quat: np.ndarray) -> np.ndarray:
    """Rotation matrix of the quaternion ``(w, x, y, z)`` (normalised first), in Python floats (the same
    IEEE arithmetic as numpy scalars, without their per-operation cost)."""
    w, x, y, z = (quat / math.sqrt(quat @ quat)).tolist()
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
