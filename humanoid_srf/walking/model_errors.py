"""Model errors: how the simulated robot and its sensing differ from what the controller assumes.

:class:`ModelErrors` is plain data (a frozen dataclass, picklable, JSON-able with
:func:`dataclasses.asdict`).  Each error is applied where it belongs, by a small hook:

* the plant (:meth:`humanoid_srf.walking.plant.RobotPlant.load`, :func:`apply_to_model`): a payload
  (a point mass at an offset from the origin of the torso or of the pelvis, the robot spec's
  ``frames.torso`` and ``frames.pelvis``; the body's mass, CoM and inertia are combined with it), a
  scaling of every link mass (and inertia), the floor friction coefficient (set on the floor and both
  sole boxes: MuJoCo takes the largest of the two geoms in contact), a scaling of the position
  actuators' gains (kp in ``gainprm[0]`` and ``-biasprm[1]``, kv in ``-biasprm[2]``: both scaled by
  the same factor, so kv / kp stays what :mod:`humanoid_srf.robot.mjcf` set);
* the estimator (:class:`~humanoid_srf.walking.estimator.StateEstimator`): Gaussian noise of standard
  deviation ``velocity_noise`` on the horizontal measured CoM velocity, from ``noise_seed``;
* the controller (:class:`~humanoid_srf.walking.controller.WalkingController`): with ``latency``, the
  measurement a tick uses is the one of the previous tick (one control period late).

The controller's own models (Pinocchio, the LIPM) are never changed: that is what makes them errors.
``ModelErrors()`` (all neutral) changes nothing but is not "no errors": ``WalkSettings.model_errors =
None`` is the nominal walk exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_srf.params import ConfigError

if TYPE_CHECKING:  # MuJoCo is imported by the functions that edit a model only (light CLI imports)
    import mujoco

    from humanoid_srf.params.spec import RobotSpec

#: Bodies a payload may be attached to: the robot spec's torso (``frames.torso``) or pelvis
#: (``frames.pelvis``).
PAYLOAD_BODIES = ("torso", "pelvis")
#: Geoms whose friction is the floor friction (MuJoCo uses the larger coefficient of a contact pair).
FRICTION_GEOMS = ("floor", "left_sole_box", "right_sole_box")
#: Largest payload [kg] and offset [m] accepted (a sanity bound, not a physical claim).
MAX_PAYLOAD = 100.0
MAX_OFFSET = 1.0


@dataclass(frozen=True)
class ModelErrors:
    """Differences between the simulated robot and the controller's models (module docstring).

    Attributes:
        payload_mass: mass of the payload [kg] (0: none).
        payload_offset: its position (x, y, z) [m] in the frame of ``payload_body``.
        payload_body: ``"torso"`` (default, the spec's ``frames.torso``) or ``"pelvis"``.
        mass_scale: factor on every link mass and inertia (1: none).
        friction: floor (and sole) sliding friction coefficient (None: the model's, 1.0).
        gain_scale: factor on kp and kv of every position actuator (1: none).
        velocity_noise: standard deviation [m/s] of the noise on the measured horizontal CoM velocity.
        noise_seed: seed of that noise.
        latency: the controller uses the previous tick's measurement (one control period late).
    """

    payload_mass: float = 0.0
    payload_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    payload_body: str = "torso"
    mass_scale: float = 1.0
    friction: float | None = None
    gain_scale: float = 1.0
    velocity_noise: float = 0.0
    noise_seed: int = 0
    latency: bool = False

    def validate(self, prefix: str = "walk.model_errors") -> ModelErrors:
        """Raise :class:`~humanoid_srf.params.ConfigError` naming the first bad field."""

        def number(name: str, value: object) -> float:
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise ConfigError(f"{prefix}.{name}", f"must be a finite number, got {value!r}")
            return float(value)

        if not 0.0 <= number("payload_mass", self.payload_mass) <= MAX_PAYLOAD:
            raise ConfigError(
                f"{prefix}.payload_mass", f"must be in [0, {MAX_PAYLOAD:g}] kg, got {self.payload_mass}"
            )
        offset = tuple(self.payload_offset) if isinstance(self.payload_offset, tuple | list) else ()
        if len(offset) != 3 or any(abs(number("payload_offset", v)) > MAX_OFFSET for v in offset):
            raise ConfigError(
                f"{prefix}.payload_offset",
                f"must be (x, y, z) within {MAX_OFFSET:g} m, got {self.payload_offset!r}",
            )
        if self.payload_body not in PAYLOAD_BODIES:
            raise ConfigError(
                f"{prefix}.payload_body",
                f"must be one of {', '.join(PAYLOAD_BODIES)}, got {self.payload_body!r}",
            )
        for name in ("mass_scale", "gain_scale"):
            if not number(name, getattr(self, name)) > 0.0:
                raise ConfigError(f"{prefix}.{name}", f"must be a factor > 0, got {getattr(self, name)}")
        if self.friction is not None and not number("friction", self.friction) > 0.0:
            raise ConfigError(f"{prefix}.friction", f"must be a coefficient > 0, got {self.friction}")
        if not number("velocity_noise", self.velocity_noise) >= 0.0:
            raise ConfigError(f"{prefix}.velocity_noise", f"must be >= 0 m/s, got {self.velocity_noise}")
        if isinstance(self.noise_seed, bool) or not isinstance(self.noise_seed, int) or self.noise_seed < 0:
            raise ConfigError(f"{prefix}.noise_seed", f"must be an integer >= 0, got {self.noise_seed!r}")
        if not isinstance(self.latency, bool):
            raise ConfigError(f"{prefix}.latency", f"must be true or false, got {self.latency!r}")
        return self


def _add_point_mass(model: mujoco.MjModel, body: int, mass: float, offset: np.ndarray) -> None:
    """Combine body ``body`` with a point ``mass`` at ``offset`` (body frame): mass, CoM, inertia."""
    import mujoco

    m0, c0 = float(model.body_mass[body]), model.body_ipos[body].copy()
    flat = np.zeros(9)
    mujoco.mju_quat2Mat(flat, model.body_iquat[body])
    rotation = flat.reshape(3, 3)
    inertia = rotation @ np.diag(model.body_inertia[body]) @ rotation.T  # about c0, body axes
    total = m0 + mass
    com = (m0 * c0 + mass * offset) / total

    def shifted(m: float, d: np.ndarray) -> np.ndarray:  # parallel axis theorem
        return m * (float(d @ d) * np.eye(3) - np.outer(d, d))

    combined = inertia + shifted(m0, c0 - com) + shifted(mass, offset - com)
    principal, axes = np.linalg.eigh(combined)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, axes.reshape(-1))
    model.body_mass[body] = total
    model.body_ipos[body] = com
    model.body_inertia[body] = np.maximum(principal, 1e-9)
    model.body_iquat[body] = quat


def apply_to_model(model: mujoco.MjModel, errors: ModelErrors, spec: RobotSpec) -> None:
    """Edit ``model`` (of ``spec``) in place with the plant's errors (mass scale first, then the
    payload, friction, gains).  The caller resets the data and runs ``mj_setConst`` / ``mj_forward``
    afterwards."""
    import mujoco

    errors.validate()
    if errors.mass_scale != 1.0:
        model.body_mass[1:] *= errors.mass_scale
        model.body_inertia[1:] *= errors.mass_scale
    if errors.payload_mass > 0.0:
        link = spec.frames.torso if errors.payload_body == "torso" else spec.frames.pelvis
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link)
        _add_point_mass(model, body, errors.payload_mass, np.asarray(errors.payload_offset, dtype=float))
    if errors.friction is not None:
        for name in FRICTION_GEOMS:
            model.geom_friction[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name), 0] = errors.friction
    if errors.gain_scale != 1.0:
        model.actuator_gainprm[:, 0] *= errors.gain_scale  # kp
        model.actuator_biasprm[:, 1:3] *= errors.gain_scale  # -kp, -kv


__all__ = ["FRICTION_GEOMS", "PAYLOAD_BODIES", "ModelErrors", "apply_to_model"]
