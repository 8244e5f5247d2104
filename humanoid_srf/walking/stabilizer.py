"""The stabilizer: between the plan and the IK, it makes the *measured* ZMP follow the planned one.

A plan's CoP (9) is a wish: the position-controlled robot tracks its IK targets with servo lag, re-bases
on the measured CoM at every MPC sample and swings its legs, so its real CoP departs from the LIPM's.
The stabilizer closes that loop from measured quantities (see ``shared/notes/stabilizer.md``; Kajita et
al. 2010, Caron et al. 2019):

1. **DCM feedback** (capture point (14), ``xi = c + c'/omega``): the desired ZMP is
   ``z_d = z_ref + k_dcm (xi - xi_ref)`` (``k_dcm > 1``: the DCM diverges from the ZMP,
   ``xi' = omega (xi - z)``, so a ZMP ahead of the reference pulls a DCM that is ahead back).
   ``z_d`` is clamped into the measured support polygon, ``polygon_margin`` inside its edges.
2. **ZMP admittance through the CoM** (the CoM admittance of a position-controlled robot): an offset
   ``dc`` of the IK's CoM target obeys
   ``dc'' = k_zmp omega^2 (z_measured - z_d) - 2 w_n dc' - w_n^2 dc``:
   a measured ZMP ahead of the desired one asks for more forward CoM acceleration, which moves the
   real ZMP back (``p = c - c''/omega^2``); the spring-damper (``w_n``, critically damped) returns the
   offset to zero, so that it corrects the tracking without drifting from the plan.  The measured ZMP
   is low-passed (``zmp_filter``): the contact forces of a stiff simulation ring at touch-down.

All quantities are world-frame (x, y); the MPC's plan and its certificate are untouched: only the IK
target moves.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from humanoid_srf.lipm import capture_point, state_capture_point, state_cop
from humanoid_srf.walking.geometry import clamp_to_polygon

if TYPE_CHECKING:  # the estimator imports MuJoCo; the settings (and the CLI) import these gains
    from humanoid_srf.walking.estimator import Measurement


@dataclass(frozen=True)
class StabilizerGains:
    """Gains of :class:`Stabilizer` (defaults: see the README's sensitivity table).

    Attributes:
        enabled: False passes the plan through (the IK target is the plan's CoM).
        dcm_gain: ``k_dcm`` [-], ZMP shift per metre of DCM error.
        zmp_admittance: ``k_zmp`` [-], CoM acceleration per ZMP error, in units of ``omega^2``.
        return_frequency: ``w_n`` [rad/s] of the spring-damper returning the CoM offset to zero.
        zmp_filter: time constant [s] of the low-pass on the measured ZMP.
        max_offset: bound [m] on each component of the CoM offset.
        polygon_margin: ``z_d`` is kept this far inside the support polygon [m].
        reset_at_sample: restart the CoM offset at each MPC sample (the plan restarts from the measured
            state, which holds what the offset did).
        force_difference_admittance: foot force difference control in double support [m/(N s)]: the
            feet's height difference moves at this rate per newton of error of ``f_L - f_R`` (0: off).
        force_difference_leak: time constant [s] with which that height difference returns to zero.
    """

    enabled: bool = True
    dcm_gain: float = 2.0
    zmp_admittance: float = 1.0
    return_frequency: float = 0.0
    zmp_filter: float = 0.02
    max_offset: float = 0.05
    polygon_margin: float = 0.01
    reset_at_sample: bool = True
    force_difference_admittance: float = 0.0
    force_difference_leak: float = 0.1


def desired_force_difference(
    zmp: np.ndarray, left: np.ndarray, right: np.ndarray, total_force: float
) -> float:
    """``f_L - f_R`` [N] that puts the net ZMP of two point-like feet at ``zmp``'s projection on the
    segment between the sole centres ``left`` and ``right`` (both feet loaded by ``total_force``)."""
    axis = left - right
    share = float(np.clip((zmp - right) @ axis / (axis @ axis), 0.0, 1.0))  # of the load on the left foot
    return (2.0 * share - 1.0) * total_force


@dataclass(frozen=True)
class StabilizerOutput:
    """What the stabilizer decided this tick (world frame, (2,) each).

    Attributes:
        com_offset: added to the IK's CoM target [m].
        zmp_reference: the plan's CoP (9) now [m].
        zmp_desired: the ZMP the stabilizer asks for [m].
        dcm_reference, dcm_measured: capture points (14) of the reference and of the measured state [m].
        foot_heights: height offsets (left, right) of the feet's IK targets [m] (foot force difference
            control in double support).
    """

    com_offset: np.ndarray
    zmp_reference: np.ndarray
    zmp_desired: np.ndarray
    dcm_reference: np.ndarray
    dcm_measured: np.ndarray
    foot_heights: tuple[float, float] = (0.0, 0.0)


@dataclass
class Stabilizer:
    """ZMP tracking by DCM feedback and CoM admittance (see the module docstring)."""

    gains: StabilizerGains
    omega: float
    dt: float
    offset: np.ndarray = field(default_factory=lambda: np.zeros(2))
    rate: np.ndarray = field(default_factory=lambda: np.zeros(2))
    zmp_filtered: np.ndarray | None = None
    height_difference: float = 0.0

    def update(
        self, reference_state: np.ndarray, measurement: Measurement, polygon: np.ndarray, active: bool = True
    ) -> StabilizerOutput:
        """One control tick: ``reference_state`` (6,) is the plan's state now (world), ``measurement``
        the last one, ``polygon`` its support polygon; ``active=False`` (standing, weight shift) only lets
        the offset return to zero."""
        omega = self.omega
        zmp_reference = state_cop(reference_state, omega)
        dcm_reference = state_capture_point(reference_state, omega)
        dcm_measured = capture_point(measurement.com[:2], measurement.com_velocity[:2], omega)
        if not self.gains.enabled:
            return StabilizerOutput(np.zeros(2), zmp_reference, zmp_reference, dcm_reference, dcm_measured)
        g = self.gains
        zmp_desired = zmp_reference + g.dcm_gain * (dcm_measured - dcm_reference)
        zmp_desired = clamp_to_polygon(zmp_desired, polygon, g.polygon_margin)
        self._filter(measurement)
        if active and self.zmp_filtered is not None:
            acceleration = g.zmp_admittance * omega**2 * (self.zmp_filtered - zmp_desired)
        else:  # no contact, or not stabilizing: the offset returns to zero
            acceleration = np.zeros(2)
        w_n = g.return_frequency
        acceleration = acceleration - 2.0 * w_n * self.rate - w_n**2 * self.offset
        self.rate = self.rate + self.dt * acceleration
        self.offset = np.clip(self.offset + self.dt * self.rate, -g.max_offset, g.max_offset)
        heights = self._force_difference(measurement, zmp_desired, active)
        return StabilizerOutput(
            self.offset.copy(), zmp_reference, zmp_desired, dcm_reference, dcm_measured, heights
        )

    def _force_difference(
        self, measurement: Measurement, zmp_desired: np.ndarray, active: bool
    ) -> tuple[float, float]:
        """Foot force difference control (Kajita et al. 2010): in double support the difference of the
        feet's heights ``dz = z_L - z_R`` obeys ``dz' = -A (dF_desired - dF_measured) - dz / leak``,
        ``dF = f_L - f_R``: lowering a foot loads it.  Returns the (left, right) offsets ``(dz/2, -dz/2)``."""
        g, contacts = self.gains, measurement.contacts
        rate = -self.height_difference / g.force_difference_leak
        if active and g.force_difference_admittance > 0.0 and contacts.left and contacts.right:
            f_left, f_right = contacts.left_foot.normal_force, contacts.right_foot.normal_force
            desired = desired_force_difference(
                zmp_desired, measurement.left_sole, measurement.right_sole, f_left + f_right
            )
            rate -= g.force_difference_admittance * (desired - (f_left - f_right))
        self.height_difference += self.dt * rate
        return 0.5 * self.height_difference, -0.5 * self.height_difference

    def new_sample(self) -> None:
        """At an MPC sample: the plan restarts from the measured state, which already holds what the
        offset did; with ``reset_at_sample`` the offset restarts from zero."""
        if self.gains.reset_at_sample:
            self.offset = np.zeros(2)
            self.rate = np.zeros(2)

    def _filter(self, measurement: Measurement) -> None:
        cop = measurement.contacts.cop
        if cop is None:
            return
        if self.zmp_filtered is None or self.gains.zmp_filter <= 0.0:
            self.zmp_filtered = np.array(cop, dtype=float)
            return
        blend = self.dt / (self.gains.zmp_filter + self.dt)
        self.zmp_filtered = self.zmp_filtered + blend * (cop - self.zmp_filtered)
