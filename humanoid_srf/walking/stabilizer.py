"""The stabilizer: between the plan and the IK, it makes the *measured* ZMP follow the planned one.

A plan's CoP (9) is a wish: the position-controlled robot tracks its IK targets with servo lag, re-bases
on the measured CoM at every MPC sample and swings its legs, so its real CoP departs from the LIPM's.
The stabilizer closes that loop from measured quantities (Kajita et al. 2010, Caron et al. 2019; the
documentation's walking page, ``docs/walking.md``, gives the gains and their measurements):

1. **DCM feedback** (capture point (14), ``xi = c + c'/omega``): the desired ZMP is
   ``z_d = z_ref + s + k_dcm (xi - xi_ref)``, ``s`` the shift of the whole body's angular momentum
   (:mod:`~humanoid_srf.walking.momentum`: the ZMP with which the CoM accelerates as the LIPM plans,
   ``StabilizerGains.angular_momentum`` of it) (``k_dcm > 1``: the DCM diverges from the ZMP,
   ``xi' = omega (xi - z)``, so a ZMP ahead of the reference pulls a DCM that is ahead back).
   ``z_d`` is clamped into the measured support polygon, ``polygon_margin`` inside its edges.
2. **ZMP admittance through the CoM** (the CoM admittance of a position-controlled robot): an offset
   ``dc`` of the IK's CoM target obeys
   ``dc'' = k_zmp omega^2 (z_measured - z_d) - 2 w_n dc' - w_n^2 dc``:
   a measured ZMP ahead of the desired one asks for more forward CoM acceleration, which moves the
   real ZMP back (``p = c - c''/omega^2``); the spring-damper (``w_n``, critically damped) returns the
   offset to zero, so that it corrects the tracking without drifting from the plan.  The measured ZMP
   is low-passed (``zmp_filter``): the contact forces of a stiff simulation ring at touch-down.

3. **Wrench distribution** (double support): the desired net ZMP ``z_d`` is split between the soles
   (:func:`~humanoid_srf.walking.distribution.distribute_wrench`: forces and a CoP per sole); in single
   support the stance sole carries it all (``z_d`` clamped into that sole).
4. **Foot-CoP admittance** (foot damping control, Kajita et al. 2010; the CoP admittance of Caron et
   al. 2019): each loaded sole's roll/pitch target offset (sole frame) is
   ``theta + C_cop e`` with ``theta' = A_cop e - theta / leak`` and ``e = tau_measured - tau_desired``,
   ``tau`` the contact torque about the sole centre (``tau_x = f (p - c)_y``, ``tau_y = -f (p - c)_x``
   in the sole frame) from the measured and the desired force and CoP: the sole gives way to an excess
   torque (damping ``A_cop``, compliance ``C_cop``).  A CoP ahead of the desired one lifts the toes of
   the IK's sole; the real sole stays on the floor, so the stiff ankle servo leans the shank forward
   instead, and the CoM acceleration this asks for moves the CoP back.  A foot in the air restarts
   from a flat sole.
5. **Foot force difference control** (double support, Kajita et al. 2010): the feet's height
   difference follows the error of ``f_L - f_R`` against the distribution's.

All quantities are world-frame (x, y); the MPC's plan and its certificate are untouched: only the IK
targets move (:func:`~humanoid_srf.walking.tracker.stabilized_targets` applies the offsets).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from humanoid_srf.params.gains import StabilizerGains
from humanoid_srf.walking.distribution import distribute_wrench, pressure_ratio
from humanoid_srf.walking.geometry import clamp_to_polygon, sole_axes, sole_rectangle

if TYPE_CHECKING:  # the estimator imports MuJoCo; the settings (and the CLI) import these gains
    from humanoid_srf.walking.estimator import Measurement


def desired_force_difference(
    zmp: np.ndarray, left: np.ndarray, right: np.ndarray, total_force: float
) -> float:
    """``f_L - f_R`` [N] that puts the net ZMP of two point-like feet at ``zmp``'s projection on the
    segment between the sole centres ``left`` and ``right`` (both feet loaded by ``total_force``)."""
    return (2.0 * pressure_ratio(zmp, left, right) - 1.0) * total_force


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
        foot_tilts: (roll, pitch) offsets (2,) of the (left, right) soles' IK targets, about the sole's
            own x and y axes [rad] (foot-CoP admittance).
        foot_cops: the desired CoPs (2, 2) of the (left, right) soles [m] (NaN: not loaded).
        zmp_tracked: the ZMP the DCM feedback starts from [m]: the plan's CoP plus the angular-momentum
            shift (the plan's CoP without one).
    """

    com_offset: np.ndarray
    zmp_reference: np.ndarray
    zmp_desired: np.ndarray
    dcm_reference: np.ndarray
    dcm_measured: np.ndarray
    foot_heights: tuple[float, float] = (0.0, 0.0)
    foot_tilts: tuple[np.ndarray, np.ndarray] = field(default_factory=lambda: (np.zeros(2), np.zeros(2)))
    foot_cops: np.ndarray = field(default_factory=lambda: np.full((2, 2), np.nan))
    zmp_tracked: np.ndarray | None = None


def sole_torque(force: float, cop: np.ndarray, centre: np.ndarray, yaw: float) -> np.ndarray:
    """Contact torque (2,) [N m] about the sole centre ``centre``, in the frame of a sole turned by
    ``yaw`` [rad], of a normal force ``force`` [N] at ``cop`` (world): ``(f d_y, -f d_x)``, ``d`` the
    CoP's offset from the centre in the sole frame."""
    return np.array(_sole_torque(force, cop, centre, yaw))


def _sole_torque(force: float, cop: np.ndarray, centre: np.ndarray, yaw: float) -> tuple[float, float]:
    """:func:`sole_torque` as two floats: the offset rotated into the sole frame by numpy, the products
    in Python floats (the same operations as on the array ``(d_y, -d_x)``)."""
    dx, dy = (sole_axes(yaw) @ (np.asarray(cop) - centre)).tolist()
    return force * dy, force * -dx


@dataclass
class Stabilizer:
    """ZMP tracking by DCM feedback, wrench distribution, foot-CoP and CoM admittance and foot force
    difference control (see the module docstring)."""

    gains: StabilizerGains
    omega: float
    dt: float
    sole_half_size: tuple[float, float]
    """Half length and half width [m] of a sole (its CoP bounds: the robot spec's sole box)."""
    offset: np.ndarray = field(default_factory=lambda: np.zeros(2))
    rate: np.ndarray = field(default_factory=lambda: np.zeros(2))
    zmp_filtered: np.ndarray | None = None
    height_difference: float = 0.0
    tilts: np.ndarray = field(default_factory=lambda: np.zeros((2, 2)))
    """(roll, pitch) [rad] of the (left, right) soles (foot-CoP admittance)."""
    torques_filtered: np.ndarray = field(default_factory=lambda: np.zeros((2, 2)))
    """Low-passed measured torque (2,) [N m] of each sole about its centre, in its frame."""

    def update(
        self,
        reference_state: np.ndarray,
        measurement: Measurement,
        polygon: np.ndarray,
        active: bool = True,
        planned_contacts: tuple[bool, bool] = (True, True),
        zmp_shift: np.ndarray | None = None,
    ) -> StabilizerOutput:
        """One control tick: ``reference_state`` (6,) is the plan's state now (world), ``measurement``
        the last one, ``polygon`` its support polygon, ``planned_contacts`` the (left, right) soles the
        IK holds on the ground; ``active=False`` (standing, weight shift) only lets the offsets return
        to zero.  ``zmp_shift`` (2,) [m] moves the ZMP tracked off the plan's CoP: the angular-momentum
        term of :class:`~humanoid_srf.walking.momentum.AngularMomentumFeedforward` (item 1 of the module
        docstring; None: no shift)."""
        # The 2-vectors element by element in Python floats: the same IEEE operations, in the same
        # order, as numpy's on arrays of two (lipm.cop, lipm.capture_point), without a call per operation.
        omega = self.omega
        cx, vx, ax, cy, vy, ay = reference_state.tolist()
        (mx, my, _), (ux, uy, _) = measurement.com.tolist(), measurement.com_velocity.tolist()
        zr = (cx - ax / omega**2, cy - ay / omega**2)
        dr = (cx + vx / omega, cy + vy / omega)
        dm = (mx + ux / omega, my + uy / omega)
        zmp_reference, dcm_reference, dcm_measured = np.array(zr), np.array(dr), np.array(dm)
        if not self.gains.enabled:
            return StabilizerOutput(np.zeros(2), zmp_reference, zmp_reference, dcm_reference, dcm_measured)
        g = self.gains
        zf = zr if zmp_shift is None else (zr[0] + zmp_shift[0], zr[1] + zmp_shift[1])
        zmp_desired = np.array([z + g.dcm_gain * (m - d) for z, m, d in zip(zf, dm, dr, strict=True)])
        zmp_desired = clamp_to_polygon(zmp_desired, polygon, g.polygon_margin)
        self._filter(measurement)
        self._com_admittance(zmp_desired, active)
        loaded = self._loaded(measurement, planned_contacts)
        forces, cops = self._foot_wrenches(measurement, zmp_desired, loaded)
        heights = self._force_difference(measurement, forces, active and all(loaded))
        tilts = self._cop_admittance(measurement, forces, cops, loaded, planned_contacts, active)
        return StabilizerOutput(
            self.offset.copy(),
            zmp_reference,
            zmp_desired,
            dcm_reference,
            dcm_measured,
            heights,
            tilts,
            cops,
            np.array(zf),
        )

    def _com_admittance(self, zmp_desired: np.ndarray, active: bool) -> None:
        """The CoM offset (module docstring, item 2): ``dc'' = k_zmp omega^2 (z_filtered - z_d) - 2 w_n
        dc' - w_n^2 dc``, integrated over one tick and bounded (element by element in Python floats,
        the operations of the array expressions in their order; the bound by numpy's clip)."""
        g, dt = self.gains, self.dt
        if active and self.zmp_filtered is not None:
            gain = g.zmp_admittance * self.omega**2
            pairs = zip(self.zmp_filtered.tolist(), zmp_desired.tolist(), strict=True)
            acceleration = [gain * (f - z) for f, z in pairs]
        else:  # no contact, or not stabilizing: the offset returns to zero
            acceleration = [0.0, 0.0]
        w_n = g.return_frequency
        damping, stiffness = 2.0 * w_n, w_n**2
        rate = [
            r + dt * (a - damping * r - stiffness * o)
            for a, r, o in zip(acceleration, self.rate.tolist(), self.offset.tolist(), strict=True)
        ]
        self.rate = np.array(rate)
        offset = [o + dt * r for o, r in zip(self.offset.tolist(), rate, strict=True)]
        self.offset = np.array(offset).clip(-g.max_offset, g.max_offset)

    def _loaded(self, measurement: Measurement, planned: tuple[bool, bool]) -> tuple[bool, bool]:
        """The soles that are held on the ground by the IK and carry at least ``gains.min_foot_force``."""
        feet = (measurement.contacts.left_foot, measurement.contacts.right_foot)
        least = self.gains.min_foot_force
        return tuple(  # type: ignore[return-value]
            p and foot.cop is not None and foot.normal_force >= least
            for p, foot in zip(planned, feet, strict=True)
        )

    def _foot_wrenches(
        self, measurement: Measurement, zmp_desired: np.ndarray, loaded: tuple[bool, bool]
    ) -> tuple[np.ndarray, np.ndarray]:
        """The desired normal force (2,) [N] and CoP (2, 2) of each sole (NaN where not loaded): in
        double support the wrench distribution of ``z_d`` (or the point-foot ratio, CoPs NaN, without
        ``wrench_distribution``), in single support all of it on the stance sole, ``z_d`` in that sole."""
        feet = (measurement.contacts.left_foot, measurement.contacts.right_foot)
        forces = np.array([foot.normal_force if on else 0.0 for foot, on in zip(feet, loaded, strict=True)])
        cops = np.full((2, 2), np.nan)
        centres = (measurement.left_sole, measurement.right_sole)
        yaws = (measurement.left_yaw, measurement.right_yaw)
        if all(loaded):
            total = float(forces.sum())
            if self.gains.wrench_distribution:
                split = distribute_wrench(zmp_desired, total, centres, yaws, self.sole_half_size)
                return split.forces, split.cops
            difference = desired_force_difference(zmp_desired, *centres, total)
            return np.array([total + difference, total - difference]) / 2.0, cops
        for foot in range(2):
            if loaded[foot]:
                if self.sole_half_size == measurement.sole_half_size:  # the measured boxes
                    sole = measurement.sole_rectangles[foot]
                else:
                    sole = sole_rectangle(centres[foot], *self.sole_half_size, yaws[foot])
                cops[foot] = clamp_to_polygon(zmp_desired, sole, self.gains.polygon_margin)
        return forces, cops

    def _cop_admittance(
        self,
        measurement: Measurement,
        forces: np.ndarray,
        cops: np.ndarray,
        loaded: tuple[bool, bool],
        planned: tuple[bool, bool],
        active: bool,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Foot-CoP admittance (see the module docstring, item 4): the (roll, pitch) of each sole."""
        g = self.gains
        feet = (measurement.contacts.left_foot, measurement.contacts.right_foot)
        centres = (measurement.left_sole, measurement.right_sole)
        yaws = (measurement.left_yaw, measurement.right_yaw)
        blend = self.dt / (g.zmp_filter + self.dt) if g.zmp_filter > 0.0 else 1.0
        compliance = np.zeros((2, 2))
        # Each sole's 2-vectors element by element in Python floats (the operations of the array
        # expressions, in their order); the bounds by numpy's clip.
        for i, foot in enumerate(feet):
            if not planned[i]:  # in the air: the swing lands a flat sole
                self.tilts[i] = 0.0
                continue
            tilt = self.tilts[i].tolist()
            rate = [-t / g.cop_leak for t in tilt]
            if loaded[i] and foot.cop is not None:
                measured = _sole_torque(foot.normal_force, foot.cop, centres[i], yaws[i])
                pairs = zip(self.torques_filtered[i].tolist(), measured, strict=True)
                filtered = [f + blend * (m - f) for f, m in pairs]
                self.torques_filtered[i] = filtered
                if active and cops[i, 0] == cops[i, 0] and cops[i, 1] == cops[i, 1]:  # no NaN
                    desired = _sole_torque(forces[i], cops[i], centres[i], yaws[i])
                    error = [f - d for f, d in zip(filtered, desired, strict=True)]
                    rate = [r + g.cop_admittance * e for r, e in zip(rate, error, strict=True)]
                    compliance[i] = [g.cop_compliance * e for e in error]
            else:
                self.torques_filtered[i] = 0.0
            tilted = [t + self.dt * r for t, r in zip(tilt, rate, strict=True)]
            self.tilts[i] = np.array(tilted).clip(-g.max_foot_tilt, g.max_foot_tilt)
        tilts = (self.tilts + compliance).clip(-g.max_foot_tilt, g.max_foot_tilt)
        return tilts[0], tilts[1]

    def _force_difference(
        self, measurement: Measurement, forces: np.ndarray, act: bool
    ) -> tuple[float, float]:
        """Foot force difference control (Kajita et al. 2010): in double support the difference of the
        feet's heights ``dz = z_L - z_R`` obeys ``dz' = -A (dF_desired - dF_measured) - dz / leak``,
        ``dF = f_L - f_R`` (the desired forces: :meth:`_foot_wrenches`): lowering a foot loads it.
        Returns the (left, right) offsets ``(dz/2, -dz/2)``."""
        g, contacts = self.gains, measurement.contacts
        rate = -self.height_difference / g.force_difference_leak
        if act and g.force_difference_admittance > 0.0:
            f_left, f_right = contacts.left_foot.normal_force, contacts.right_foot.normal_force
            desired = forces[0] - forces[1]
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
