"""The supervisor: the phases of a walk, the velocity command in force, and fall detection.

A walk goes through :class:`WalkMode` in order: ``WEIGHT_SHIFT`` (the CoM moves over the first support
foot, double support), ``WALKING``, ``STOPPING`` (a stop was commanded: the planned steps are taken, no
new one enters the horizon), ``STANDING`` (the schedule stands on its last support foot; the CoM
settles between both feet).  :func:`fall_reason` ends any of them.
"""

from __future__ import annotations

import enum
import math

import numpy as np

from humanoid_srf.params.gains import FallLimits
from humanoid_srf.tolerances import TIME_TOL
from humanoid_srf.walking.commands import CommandTimeline, RateLimitedCommand
from humanoid_srf.walking.estimator import Measurement
from humanoid_srf.walking.settings import WalkSettings


class WalkMode(enum.Enum):
    """The phases of a walk (see the module docstring)."""

    WEIGHT_SHIFT = "weight_shift"
    WALKING = "walking"
    STOPPING = "stopping"
    STANDING = "standing"


def fall_reason(measurement: Measurement, limits: FallLimits) -> str:
    """Why the robot is considered fallen ("" when it is not) under ``limits`` (the robot spec's
    ``[fall]``): base too low, trunk too tilted, or any geom other than a sole touching the floor."""
    if measurement.base_height < limits.min_base_height:
        return f"base height {measurement.base_height:.2f} m"
    if measurement.trunk_tilt > limits.max_trunk_tilt:
        return f"trunk tilt {measurement.trunk_tilt:.2f} rad"
    if measurement.contacts.other_geoms:
        return f"non-foot contact with the floor: {', '.join(measurement.contacts.other_geoms)}"
    return ""


class Supervisor:
    """Decides the command and the mode of the walk from the time and the gait.

    ``command_acceleration`` [m/s^2]: the velocity command follows ``timeline`` at most this fast
    (:class:`~humanoid_srf.walking.commands.RateLimitedCommand`; ``inf``: as the timeline gives it)."""

    def __init__(
        self,
        settings: WalkSettings,
        control_period: float,
        timeline: CommandTimeline,
        command_acceleration: float = math.inf,
    ) -> None:
        self.settings = settings
        self.control_period = control_period
        self.timeline = timeline
        self.limited = RateLimitedCommand(timeline, command_acceleration, control_period)
        self.mode = WalkMode.WEIGHT_SHIFT

    def stop_commanded(self, t: float) -> bool:
        """Whether a stop is in force at walking time ``t`` [s]."""
        stop_at = self.settings.stop_at
        return stop_at is not None and t >= stop_at - TIME_TOL

    def command(self, t: float) -> np.ndarray:
        """The CoM velocity command (2,) [m/s] for the control period starting at ``t``: the timeline's
        value at its end (it ramps from rest), followed at the bounded acceleration, zero once a stop is
        commanded."""
        if self.stop_commanded(t):
            return np.zeros(2)
        return self.limited.at(t + self.control_period)

    def yaw_rate(self, t: float) -> float:
        """The yaw-rate command [rad/s] for the control period starting at ``t`` (like
        :meth:`command`: the timeline's value at its end, zero once a stop is commanded)."""
        if self.stop_commanded(t):
            return 0.0
        return self.timeline.yaw_at(t + self.control_period)

    def update(self, t: float, gait_standing: bool) -> WalkMode:
        """The mode at walking time ``t`` (call at every MPC sample, with the gait after its advance)."""
        if gait_standing:
            self.mode = WalkMode.STANDING
        elif self.stop_commanded(t):
            self.mode = WalkMode.STOPPING
        else:
            self.mode = WalkMode.WALKING
        return self.mode
