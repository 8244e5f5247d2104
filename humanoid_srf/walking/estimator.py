"""The estimator: what the controller knows of the robot, read once per control tick from the simulator.

:class:`StateEstimator` turns the MuJoCo state into a :class:`Measurement` (CoM position and velocity,
sole positions, contacts and their CoP, base height, trunk tilt).  :func:`lipm_state` writes a
measurement in the state layout (16) of the MPC.  Everything downstream of the estimator reads
measurements, never the simulator.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import mujoco
import numpy as np

from humanoid_srf.schedule import Side
from humanoid_srf.walking.geometry import clamp_to_polygon, convex_hull, sole_rectangle
from humanoid_srf.walking.sensing import ContactState, Sensors, trunk_tilt


@dataclass(frozen=True)
class Measurement:
    """The measured robot at one instant (world frame).

    Attributes:
        com, com_velocity: CoM position and velocity (3,) [m, m/s].
        left_sole, right_sole: (x, y) of the sole box centres [m].
        contacts: floor contacts of the soles and their CoP.
        base_height: height of the floating base [m].
        trunk_tilt: angle between the base's z axis and the vertical [rad].
        left_yaw, right_yaw: yaws of the sole boxes [rad] (counter-clockwise from the x axis).
        sole_half_size: half length and half width [m] of the sole boxes (those of
            :attr:`sole_rectangles`, the robot spec's).
    """

    com: np.ndarray
    com_velocity: np.ndarray
    left_sole: np.ndarray
    right_sole: np.ndarray
    contacts: ContactState
    base_height: float
    trunk_tilt: float
    left_yaw: float = 0.0
    right_yaw: float = 0.0
    sole_half_size: tuple[float, float] = field(kw_only=True)

    def sole_yaw(self, side: Side) -> float:
        """Yaw [rad] of the sole of ``side``."""
        return self.left_yaw if side is Side.LEFT else self.right_yaw

    def sole(self, side: Side) -> np.ndarray:
        """(x, y) of the sole box centre of ``side``."""
        return self.left_sole if side is Side.LEFT else self.right_sole

    def soles_in_contact(self) -> list[np.ndarray]:
        """Centres of the soles that touch the floor."""
        pairs = ((self.left_sole, self.contacts.left), (self.right_sole, self.contacts.right))
        return [centre for centre, touching in pairs if touching]

    def support_polygon(self) -> np.ndarray:
        """Convex hull of the soles in contact (of both soles when none touches), counter-clockwise;
        computed once per measurement (the stabilizer and the metrics of two ticks both ask)."""
        return self._support_polygon

    @functools.cached_property
    def sole_rectangles(self) -> tuple[np.ndarray, np.ndarray]:
        """Corners (4, 2) of the (left, right) sole boxes, counter-clockwise
        (:func:`~humanoid_srf.walking.geometry.sole_rectangle`), computed once per measurement (the
        support polygon and the metrics' distance between the feet both use them)."""
        return (
            sole_rectangle(self.left_sole, *self.sole_half_size, self.left_yaw),
            sole_rectangle(self.right_sole, *self.sole_half_size, self.right_yaw),
        )

    @functools.cached_property
    def _support_polygon(self) -> np.ndarray:
        contacts = (self.contacts.left, self.contacts.right)
        touching = [r for r, t in zip(self.sole_rectangles, contacts, strict=True) if t]
        if len(touching) == 1:
            return _hull_of_rectangle(touching[0])
        return convex_hull(np.vstack(touching or self.sole_rectangles))


def _hull_of_rectangle(corners: np.ndarray) -> np.ndarray:
    """:func:`~humanoid_srf.walking.geometry.convex_hull` of a rectangle's corners (4, 2), counter-
    clockwise: the same corners in the same order, from the lowest in (x, y) (where the monotone chain
    starts), without sorting them."""
    first = min(range(4), key=lambda i: (corners[i, 0], corners[i, 1]))
    return np.concatenate((corners[first:], corners[:first]))


class StateEstimator:
    """Reads the simulated robot into :class:`Measurement` objects (through :class:`Sensors`).

    ``velocity_noise`` > 0 [m/s]: Gaussian noise of that standard deviation is added to the horizontal
    measured CoM velocity, drawn from ``numpy.random.default_rng(noise_seed)`` (a model error)."""

    def __init__(self, sensors: Sensors, velocity_noise: float = 0.0, noise_seed: int = 0) -> None:
        self.sensors = sensors
        self.sole_half_size = sensors.robot.spec.sole.half_size
        self.velocity_noise = float(velocity_noise)
        self._rng = np.random.default_rng(noise_seed) if velocity_noise > 0.0 else None

    def measure(self, mj_data: mujoco.MjData) -> Measurement:
        com, com_velocity = self.sensors.com(mj_data)
        if self._rng is not None:
            com_velocity = com_velocity.copy()
            com_velocity[:2] += self._rng.normal(0.0, self.velocity_noise, 2)
        left, right = self.sensors.sole_centres(mj_data)
        left_yaw, right_yaw = self.sensors.sole_yaws(mj_data)
        return Measurement(
            com=com,
            com_velocity=com_velocity,
            left_sole=left,
            right_sole=right,
            contacts=self.sensors.contacts(mj_data),
            base_height=float(mj_data.qpos[2]),
            trunk_tilt=trunk_tilt(mj_data),
            left_yaw=left_yaw,
            right_yaw=right_yaw,
            sole_half_size=self.sole_half_size,
        )


def lipm_state(measurement: Measurement, acceleration: np.ndarray) -> np.ndarray:
    """The MPC state (16) ``(c_x, c'_x, c''_x, c_y, c'_y, c''_y)`` from the measured horizontal CoM
    position and velocity and an acceleration (2,), which nothing measures: the loop passes the one the
    last plan predicted."""
    c, v = measurement.com, measurement.com_velocity
    return np.array([c[0], v[0], acceleration[0], c[1], v[1], acceleration[1]], dtype=float)


#: The velocity coordinates of the MPC state (16): ``c'_x`` and ``c'_y``.
VELOCITY_COORDINATES = (1, 4)


def observed_velocity(predicted: np.ndarray, measured: np.ndarray, gain: float) -> np.ndarray:
    """The state (16) ``measured`` with its CoM velocity replaced by the observer's estimate: the
    prediction (15) of the last plan, ``predicted``, moved by ``gain`` (0 to 1) of the way to the
    measured velocity (a constant-gain observer of ``c'`` on the LIPM of the plan).  ``gain`` 1 is the
    measured velocity itself.  The estimate's one-step error is ``gain`` times the measured one, and
    what it leaves, ``(1 - gain)`` of it, decays by ``(1 - gain)`` per sample."""
    state = np.array(measured, dtype=float)
    velocity = list(VELOCITY_COORDINATES)
    state[velocity] = predicted[velocity] + gain * (state[velocity] - predicted[velocity])
    return state


def cop_acceleration(
    com: np.ndarray,
    cop: np.ndarray,
    support_foot: np.ndarray,
    omega: float,
    margin: float,
    yaw: float = 0.0,
    *,
    half_size: tuple[float, float],
) -> np.ndarray:
    """The horizontal CoM acceleration (2,) that a CoP ``cop`` implies by (9), ``c'' = omega^2 (c - p)``,
    with the CoP first clamped into the support sole centred at ``support_foot``, ``margin`` inside its
    edges (where constraint (10) wants it at sample 0); the sole, of half length and half width
    ``half_size`` [m], turned by ``yaw`` [rad]."""
    sole = sole_rectangle(support_foot, *half_size, yaw)
    return omega**2 * (np.asarray(com)[:2] - clamp_to_polygon(cop, sole, margin))
