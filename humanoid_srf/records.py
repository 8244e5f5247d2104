"""Plain records that the walking loop fills and the recorder (:mod:`humanoid_srf.recording`) turns into
a Rerun file: a leaf module, below both (neither the walking loop nor the recorder depends on the other).

Nothing here knows about the controller: every record holds plain numbers and numpy arrays.

Conventions for every field:

* lengths in metres, times in seconds, velocities in m/s, durations of computations in milliseconds;
* positions are in the **world frame**, z up, the floor at ``z = 0`` unless :class:`SceneConfig` says
  otherwise;
* quaternions are **scalar first**, ``(w, x, y, z)`` (MuJoCo's ``xquat`` order), unit norm.

Each record copies its arrays on construction (``np.array(..., dtype=float64)``) and checks their shapes,
so the loop may pass views of buffers it keeps mutating (e.g. ``mjData.xpos``) without corrupting what
was recorded.  A record's arrays must not be modified afterwards (the dataclasses are frozen).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _array(value: object, shape: tuple[int | None, ...], name: str, dtype: type = np.float64) -> np.ndarray:
    """Copy ``value`` into a new array of ``dtype`` and check its shape (``None`` matches any length)."""
    array: np.ndarray = np.array(value, dtype=dtype)
    if array.ndim != len(shape) or any(
        s is not None and s != a for s, a in zip(shape, array.shape, strict=True)
    ):
        raise ValueError(f"{name}: expected shape {shape}, got {array.shape}")
    return array


def _set(record: object, name: str, value: object) -> None:
    """Assign a field of a frozen dataclass during ``__post_init__``."""
    object.__setattr__(record, name, value)


@dataclass(frozen=True)
class SceneConfig:
    """Sizes the recorder draws with, taken from the robot / scenario parameters.

    Attributes:
        sole_length: length of a footstep rectangle along the foot's x axis [m].
        sole_width: width of a footstep rectangle along the foot's y axis [m].
        floor_half_extent: half side of the square floor drawn around the origin [m].
        floor_z: height of the floor surface [m]; CoP, footsteps and the support polygon are drawn on it.
    """

    sole_length: float
    sole_width: float
    floor_half_extent: float = 5.0
    floor_z: float = 0.0

    def __post_init__(self) -> None:
        if self.sole_length <= 0 or self.sole_width <= 0 or self.floor_half_extent <= 0:
            raise ValueError("SceneConfig: sole_length, sole_width and floor_half_extent must be positive")


@dataclass(frozen=True)
class MeshGeometry:
    """One visual triangle mesh rigidly attached to a body.

    Attributes:
        name: mesh name, unique within its body (used as the entity name ``world/robot/<body>/<name>``).
        body: name of the body carrying the mesh; must be one of the ``FrameRecord.body_names`` to move
            (a mesh on any other body stays fixed in the world frame).
        vertices: ``(n, 3)`` vertex positions in the mesh (geom) frame [m], stored as float32.
        faces: ``(k, 3)`` vertex indices of the triangles, counter-clockwise seen from outside, int32.
        local_position: ``(3,)`` position of the mesh frame in the body frame [m].
        local_quat_wxyz: ``(4,)`` orientation of the mesh frame in the body frame, ``(w, x, y, z)``.
        rgba: ``(4,)`` colour, components in ``[0, 1]``.
    """

    name: str
    body: str
    vertices: np.ndarray
    faces: np.ndarray
    local_position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    local_quat_wxyz: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    rgba: np.ndarray = field(default_factory=lambda: np.array([0.7, 0.7, 0.7, 1.0]))

    def __post_init__(self) -> None:
        _set(self, "vertices", _array(self.vertices, (None, 3), "MeshGeometry.vertices", np.float32))
        _set(self, "faces", _array(self.faces, (None, 3), "MeshGeometry.faces", np.int32))
        _set(self, "local_position", _array(self.local_position, (3,), "MeshGeometry.local_position"))
        _set(self, "local_quat_wxyz", _array(self.local_quat_wxyz, (4,), "MeshGeometry.local_quat_wxyz"))
        _set(self, "rgba", _array(self.rgba, (4,), "MeshGeometry.rgba"))
        if self.faces.size and (self.faces.min() < 0 or self.faces.max() >= len(self.vertices)):
            raise ValueError(f"MeshGeometry {self.name!r}: face index out of range")


#: Optional fields of :class:`FrameRecord` and their lengths.
_OPTIONAL_FRAME_FIELDS = {
    "dcm_reference": 2,
    "zmp_reference": 2,
    "zmp_desired": 2,
    "push_force": 3,
    "push_point": 3,
}


@dataclass(frozen=True)
class FrameRecord:
    """The robot and the balance quantities at one instant of the simulation.

    Attributes:
        time: simulation time [s].
        body_names: names of the moving bodies, in the order of ``body_positions``; the same tuple in
            every frame of a recording (pass one tuple object built once).
        body_positions: ``(nb, 3)`` world positions of the body frames [m] (MuJoCo ``xpos``).
        body_quats_wxyz: ``(nb, 4)`` world orientations of the body frames, ``(w, x, y, z)`` (``xquat``).
        com: ``(3,)`` measured centre of mass [m].
        com_reference: ``(3,)`` CoM the controller asks for (MPC state / IK target) [m].
        cop_measured: ``(3,)`` measured centre of pressure from the contact forces [m], or ``None``
            when no foot touches the floor.
        capture_point: ``(3,)`` instantaneous capture point ``c + c'/omega`` (z on the floor) [m].
        support_polygon: ``(k, 3)`` vertices of the current support polygon in order around it
            (not repeated at the end) [m]; ``k`` may change between frames.
        left_foot: ``(3,)`` centre of the left sole [m].
        right_foot: ``(3,)`` centre of the right sole [m].
        com_velocity: ``(2,)`` measured horizontal CoM velocity ``(vx, vy)`` [m/s].
        velocity_command: ``(2,)`` commanded horizontal velocity ``(vx, vy)`` [m/s].
        cop_bounds: ``(2, 2)`` ``[[x_min, x_max], [y_min, y_max]]``, the axis-aligned bounds of the CoP
            allowed by the current support polygon [m].
        mpc_ms: wall time of the last MPC solve [ms] (0 when the MPC did not run in this frame).
        ik_ms: wall time of the whole-body IK step [ms].
        dcm_reference: ``(2,)`` capture point (14) of the reference state ``(x, y)`` [m], or ``None``; the
            measured DCM is ``capture_point``.
        zmp_reference: ``(2,)`` the plan's CoP (9) at this instant [m], or ``None``.
        zmp_desired: ``(2,)`` the ZMP the stabilizer asks for [m], or ``None`` (no stabilizer); the
            measured ZMP is ``cop_measured``.
        push_force: ``(3,)`` world-frame force on the pelvis while a push acts [N], else ``None``.
        push_point: ``(3,)`` where ``push_force`` acts (the pelvis position) [m]; given with
            ``push_force`` and only with it.
        left_foot_yaw, right_foot_yaw: measured yaws of the soles [rad] (0: aligned with x).

    The last five fields are optional (default ``None``): the recorder logs nothing for a field that is
    ``None`` in every frame, and only the frames that have it otherwise.
    """

    time: float
    body_names: tuple[str, ...]
    body_positions: np.ndarray
    body_quats_wxyz: np.ndarray
    com: np.ndarray
    com_reference: np.ndarray
    cop_measured: np.ndarray | None
    capture_point: np.ndarray
    support_polygon: np.ndarray
    left_foot: np.ndarray
    right_foot: np.ndarray
    com_velocity: np.ndarray
    velocity_command: np.ndarray
    cop_bounds: np.ndarray
    mpc_ms: float
    ik_ms: float
    dcm_reference: np.ndarray | None = None
    zmp_reference: np.ndarray | None = None
    zmp_desired: np.ndarray | None = None
    push_force: np.ndarray | None = None
    push_point: np.ndarray | None = None
    left_foot_yaw: float = 0.0
    right_foot_yaw: float = 0.0

    def __post_init__(self) -> None:
        nb = len(self.body_names)
        _set(self, "left_foot_yaw", float(self.left_foot_yaw))
        _set(self, "right_foot_yaw", float(self.right_foot_yaw))
        _set(self, "time", float(self.time))
        _set(self, "body_positions", _array(self.body_positions, (nb, 3), "FrameRecord.body_positions"))
        _set(self, "body_quats_wxyz", _array(self.body_quats_wxyz, (nb, 4), "FrameRecord.body_quats_wxyz"))
        for name in ("com", "com_reference", "capture_point", "left_foot", "right_foot"):
            _set(self, name, _array(getattr(self, name), (3,), f"FrameRecord.{name}"))
        if self.cop_measured is not None:
            _set(self, "cop_measured", _array(self.cop_measured, (3,), "FrameRecord.cop_measured"))
        _set(self, "support_polygon", _array(self.support_polygon, (None, 3), "FrameRecord.support_polygon"))
        _set(self, "com_velocity", _array(self.com_velocity, (2,), "FrameRecord.com_velocity"))
        _set(self, "velocity_command", _array(self.velocity_command, (2,), "FrameRecord.velocity_command"))
        _set(self, "cop_bounds", _array(self.cop_bounds, (2, 2), "FrameRecord.cop_bounds"))
        _set(self, "mpc_ms", float(self.mpc_ms))
        _set(self, "ik_ms", float(self.ik_ms))
        for name, size in _OPTIONAL_FRAME_FIELDS.items():
            value = getattr(self, name)
            if value is not None:
                _set(self, name, _array(value, (size,), f"FrameRecord.{name}"))
        if (self.push_force is None) != (self.push_point is None):
            raise ValueError("FrameRecord.push_force and push_point: give both or neither")


@dataclass(frozen=True)
class PlanRecord:
    """One MPC solution: the footsteps it plans and the CoM / CoP it predicts.

    Attributes:
        time: simulation time at which the plan was computed [s].
        footsteps: ``(m, 2)`` planned (future) footstep centres ``(x, y)`` on the floor [m]; ``m`` may be 0
            and may change between plans.
        predicted_com: ``(N + 1, 2)`` predicted horizontal CoM over the horizon, current state first [m].
        predicted_cop: ``(N + 1, 2)`` predicted CoP over the horizon [m].
        support_foot: ``(2,)`` centre of the current support foot [m].
        footstep_yaws: ``(m,)`` yaw of each planned footstep [rad], or ``None`` for feet aligned with x.
        support_yaw: yaw of the current support foot [rad].
        com_height: height at which the predicted CoM curve is drawn [m] (the LIPM's constant CoM
            height); ``None`` draws it on the floor.
    """

    time: float
    footsteps: np.ndarray
    predicted_com: np.ndarray
    predicted_cop: np.ndarray
    support_foot: np.ndarray
    footstep_yaws: np.ndarray | None = None
    support_yaw: float = 0.0
    com_height: float | None = None

    def __post_init__(self) -> None:
        _set(self, "time", float(self.time))
        _set(
            self, "footsteps", _array(np.reshape(self.footsteps, (-1, 2)), (None, 2), "PlanRecord.footsteps")
        )
        _set(self, "predicted_com", _array(self.predicted_com, (None, 2), "PlanRecord.predicted_com"))
        _set(self, "predicted_cop", _array(self.predicted_cop, (None, 2), "PlanRecord.predicted_cop"))
        _set(self, "support_foot", _array(self.support_foot, (2,), "PlanRecord.support_foot"))
        if self.footstep_yaws is not None:
            m = len(self.footsteps)
            _set(self, "footstep_yaws", _array(self.footstep_yaws, (m,), "PlanRecord.footstep_yaws"))
        _set(self, "support_yaw", float(self.support_yaw))
