"""The tuning of a robot: plain dataclasses of gains and limits, one table each in a robot spec.

* :class:`ActuatorGains` -- the position servos of the generated MJCF (``[actuators]``);
* :class:`IKWeights` -- the whole-body IK's task weights and gains (``[ik]``);
* :class:`StabilizerGains` -- the stabilizer on the measured contact wrenches (``[walk.stabilizer]``);
* :class:`FallLimits` -- when the robot has fallen (``[fall]``).

The defaults are Talos's, measured on it (each attribute says how); a robot spec
(:mod:`humanoid_srf.params.spec`) gives its own values, field by field, and each ``validate`` names
the first bad field.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from humanoid_srf.params.types import ConfigError


def check_non_negative(value: object, field: str) -> float:
    """``value`` as a finite number >= 0, else a :class:`ConfigError` naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
        raise ConfigError(field, f"must be a finite number >= 0, got {value!r}")
    return float(value)


def check_positive(value: object, field: str) -> float:
    """``value`` as a finite number > 0, else a :class:`ConfigError` naming ``field``."""
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not math.isfinite(value)
        or value <= 0
    ):
        raise ConfigError(field, f"must be a finite number > 0, got {value!r}")
    return float(value)


def check_share(value: object, field: str) -> float:
    """``value`` as a finite share in (0, 1] (:func:`check_positive`, and at most 1), else a
    :class:`ConfigError` naming ``field``."""
    share = check_positive(value, field)
    if share > 1.0:
        raise ConfigError(field, f"must be in (0, 1], got {value!r}")
    return share


def check_fraction(value: object, field: str) -> float:
    """``value`` as a finite fraction in [0, 1] (:func:`check_non_negative`, and at most 1), else a
    :class:`ConfigError` naming ``field``."""
    fraction = check_non_negative(value, field)
    if fraction > 1.0:
        raise ConfigError(field, f"must be in [0, 1], got {value!r}")
    return fraction


def check_bound(value: object, field: str) -> float:
    """``value`` as a bound > 0 that may be ``inf`` (no bound), else a :class:`ConfigError` naming
    ``field``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
        raise ConfigError(field, f"must be a number > 0 (inf: no bound), got {value!r}")
    return float(value)


def check_count(value: object, field: str) -> int:
    """``value`` as a whole number >= 0, else a :class:`ConfigError` naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ConfigError(field, f"must be a whole number >= 0, got {value!r}")
    return value


def check_bool(value: object, field: str) -> bool:
    """``value`` if it is a boolean, else a :class:`ConfigError` naming ``field``."""
    if not isinstance(value, bool):
        raise ConfigError(field, f"must be true or false, got {value!r}")
    return value


def _validate_numbers(obj: object, prefix: str, positive: tuple[str, ...] = ()) -> None:
    """Every field of the dataclass ``obj`` a finite number >= 0 (> 0 for the names in ``positive``)."""
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        check = check_positive if f.name in positive else check_non_negative
        check(getattr(obj, f.name), f"{prefix}.{f.name}")


@dataclass(frozen=True)
class ActuatorGains:
    """Position servos of the generated MJCF, as multiples of each joint's URDF effort limit.

    Attributes:
        kp_per_effort_legs: stiffness kp of a leg joint per N m of its effort limit [1/rad].  Talos 100:
            about 30 000 N m/rad at the knee, the stance leg sinks a few mm under the weight.
        kv_per_effort_legs: damping kv of a leg joint per N m of its effort limit [s/rad].  Talos 2.2.
        upper_body_scale: factor on kp and kv of the joints that are not legs [-].  Talos 0.5.
        armature: rotor inertia reflected on each joint [kg m^2] (Talos 0.1: the SRDF's rotor inertia x
            gear ratio^2).
        min_damping: least passive joint damping [N m s/rad] (the URDF's when larger).  Talos 1.
    """

    kp_per_effort_legs: float = 100.0
    kv_per_effort_legs: float = 2.2
    upper_body_scale: float = 0.5
    armature: float = 0.1
    min_damping: float = 1.0

    def validate(self, prefix: str = "actuators") -> ActuatorGains:
        """Raise :class:`ConfigError` naming the first field that is not a finite number >= 0 (kp > 0)."""
        _validate_numbers(self, prefix, positive=("kp_per_effort_legs",))
        return self


@dataclass(frozen=True)
class IKWeights:
    """Cost weights and error gains (fraction of the error corrected per step) of the walking tasks.

    Attributes:
        com: weight of the CoM task [-].
        com_gain: fraction of the CoM error corrected per IK step [-].
        swing: weight of the swing foot's pose task [-].
        swing_gain: fraction of the swing foot's error corrected per step [-].
        stance_gain: fraction of a stance sole's error corrected per step (an equality) [-].
        pelvis: weight of the pelvis orientation task [-].
        torso: weight of the torso orientation task [-].
        orientation_gain: fraction of an orientation error corrected per step [-].
        posture: weight of the posture regulariser (towards the reference posture) [-].
        posture_gain: fraction of the posture error corrected per step [-].
        damping: Tikhonov damping of the generalised velocity [-].
    """

    com: float = 1000.0
    com_gain: float = 0.5
    swing: float = 300.0
    swing_gain: float = 0.5
    stance_gain: float = 0.5
    pelvis: float = 30.0
    torso: float = 30.0
    orientation_gain: float = 0.3
    posture: float = 0.5
    posture_gain: float = 0.05
    damping: float = 1e-4

    def validate(self, prefix: str = "ik") -> IKWeights:
        """Raise :class:`ConfigError` naming the first field that is not a finite number >= 0."""
        _validate_numbers(self, prefix, positive=("damping",))
        return self


@dataclass(frozen=True)
class StabilizerGains:
    """Gains of the stabilizer (:class:`~humanoid_srf.walking.stabilizer.Stabilizer`), the table
    ``[walk.stabilizer]`` of a robot spec; the reasons and the measurements behind each default are in the
    stabilizer section of ``docs/walking.md`` (walks of talos, one gain changed at a time).

    Attributes:
        enabled: False passes the plan through (the IK target is the plan's CoM).
        dcm_gain: ``k_dcm`` [-], ZMP shift per metre of DCM error; the DCM error then decays at the rate
            ``(k_dcm - 1) omega``.  1.25: in ``1 / (0.25 omega)`` = 1.18 s, 8 % of it within a sample
            (0.1 s, after which the MPC replans from the measured DCM).  With the CoP following ``z_d``
            (foot-CoP admittance) a larger gain pulls the CoP off the plan more than it catches up on
            the DCM: 20 s at 0.3 m/s, CoP median 13.4 / 13.9 / 15.0 mm and DCM 5.1 / 5.2 / 5.2 mm with
            1.0 / 1.25 / 1.5 (2.0: CoP 17.6 mm).  1.0 (the error neither grows nor decays within a
            sample) tracks the CoP best but leaves the DCM to the MPC alone; 1.25 keeps a decay (the push and
            Monte Carlo campaigns of ``docs/campaigns.md`` are measured with it).
        zmp_admittance: ``k_zmp`` [-], CoM acceleration per ZMP error, in units of ``omega^2``.
        return_frequency: ``w_n`` [rad/s] of the spring-damper returning the CoM offset to zero.
        zmp_filter: time constant [s] of the low-pass on the measured ZMP (and on each sole's torque).
        max_offset: bound [m] on each component of the CoM offset.
        polygon_margin: ``z_d`` is kept this far inside the support polygon [m].
        reset_at_sample: restart the CoM offset at each MPC sample (the plan restarts from the measured
            state, which holds what the offset did).
        force_difference_admittance: foot force difference control in double support [m/(N s)]: the
            feet's height difference moves at this rate per newton of error of ``f_L - f_R`` (0: off).
        force_difference_leak: time constant [s] with which that height difference returns to zero.
        cop_admittance: ``A_cop`` [rad/(N m s)] of the foot-CoP admittance: roll/pitch rate of a loaded
            sole's target per N m of torque error (0: off).  0.002: a 2 cm CoP error under the weight
            (900 N, 18 N m) tilts the sole by 0.36 mrad per 10 ms tick, ~4 mrad (the median tilt
            walking) in a step's 0.1 s sample.  Halved or doubled it tracks the CoP 1-2 mm worse; off,
            4.4 mm worse (median) and 14 mm (p95) at 0.3 m/s.
        cop_compliance: ``C_cop`` [rad/(N m)]: roll/pitch of a loaded sole's target per N m of torque
            error, at once (0: off).  1e-4: 1.8 mrad for the 2 cm error above, the part of the answer
            the damping term would take ~50 ms to build; 1.6 mm (median) better than without, 2e-4 is
            2.3 mm worse.
        cop_leak: time constant [s] with which a sole's tilt returns to flat.  0.5 s: long against
            the CoP errors (a 0.1 s sample), short against a stance (0.6 s), so that a stance does not
            end on a tilt left by an old error; 0.25 and 1 s change the CoP tracking by under 2 mm.
        max_foot_tilt: bound [rad] on each of a sole's roll and pitch offsets.  0.05: a safety bound,
            4.5 x the largest tilt walking 15 s at 0.4 m/s (11 mrad).
        wrench_distribution: in double support, the desired force and CoP of each sole come from
            :func:`~humanoid_srf.walking.distribution.distribute_wrench` (the force difference control
            uses its forces, the CoP admittance its CoPs); False: the point-foot pressure ratio
            (:func:`desired_force_difference`) and no CoP admittance in double support (CoP 1.9 mm
            worse at 0.3 m/s, 4.3 mm at 0.4 m/s).
        angular_momentum: share [-] of the angular-momentum shift added to the tracked ZMP
            (:mod:`~humanoid_srf.walking.momentum`; 0: the LIPM's CoP, 1: the ZMP with which the whole
            body's CoM accelerates as the plan's), in [0, 1].  1: 20 s of ``talos`` at 0.3 m/s,
            the largest x velocity one-step error is 43.8 / 27.4 / 17.9 mm/s with 0 / 0.5 / 1 (with the
            filter below), and the median distance of the measured CoP to the ZMP tracked 15.7 / 11.0 /
            10.7 mm; 0.45 m/s: 58 mm/s with 0, 24 with 1.  Sideways (0.15 m/s) it changes the lateral
            errors by under 3 mm/s (``docs/walking.md``, Angular momentum).
        angular_momentum_filter: time constant [s] of the low-pass on the momentum rate (0: none).
            0.02 s, the ZMP filter's: the rate of the IK's configurations is exact but rings at lift-off
            and touch-down; at 0.3 m/s the largest x velocity error is 27.4 / 17.9 / 25.3 mm/s with 0 /
            0.02 / 0.05 s.
        min_foot_force: a sole carrying less than this normal force [N] is not loaded (no admittance,
            no share in the distribution).  20 N: 2 % of Talos's weight, what a sole carries for a
            tick or two at touch-down and lift-off, when its CoP (a torque over a small force) is
            mostly noise.
    """

    enabled: bool = True
    dcm_gain: float = 1.25
    zmp_admittance: float = 1.0
    return_frequency: float = 0.0
    zmp_filter: float = 0.02
    max_offset: float = 0.05
    polygon_margin: float = 0.01
    reset_at_sample: bool = True
    force_difference_admittance: float = 0.0
    force_difference_leak: float = 0.1
    cop_admittance: float = 0.002
    cop_compliance: float = 1e-4
    cop_leak: float = 0.5
    max_foot_tilt: float = 0.05
    wrench_distribution: bool = True
    angular_momentum: float = 1.0
    angular_momentum_filter: float = 0.02
    min_foot_force: float = 20.0

    def validate(self, prefix: str = "walk.stabilizer") -> StabilizerGains:
        """Raise :class:`~humanoid_srf.params.ConfigError` naming the first bad gain: the leaks are
        times > 0 s (inf: no leak), every other number finite and >= 0, the switches booleans."""
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.type in (bool, "bool"):
                check_bool(value, f"{prefix}.{f.name}")
            elif f.name.endswith("_leak"):
                if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0.0:
                    raise ConfigError(
                        f"{prefix}.{f.name}", f"must be a time > 0 s (inf: no leak), got {value!r}"
                    )
            else:
                check_non_negative(value, f"{prefix}.{f.name}")
        if self.angular_momentum > 1.0:
            raise ConfigError(
                f"{prefix}.angular_momentum", f"is a share in [0, 1], got {self.angular_momentum}"
            )
        return self


@dataclass(frozen=True)
class FallLimits:
    """When the robot has fallen.

    Attributes:
        min_base_height: the floating base below this height [m] (Talos 0.6 m: its pelvis stands at
            about 1.0 m and at 0.9 m with the knees bent for walking; 0.6 m is a collapse).
        max_trunk_tilt: the base's z axis further than this from the vertical [rad] (0.5 rad = 29°;
            the walking trunk stays within a few degrees).
    """

    min_base_height: float = 0.6
    max_trunk_tilt: float = 0.5

    def validate(self, prefix: str = "fall") -> FallLimits:
        """Raise :class:`ConfigError` naming the first field that is not a finite number > 0."""
        _validate_numbers(self, prefix, positive=("min_base_height", "max_trunk_tilt"))
        return self


__all__ = [
    "ActuatorGains",
    "FallLimits",
    "IKWeights",
    "StabilizerGains",
    "check_bool",
    "check_bound",
    "check_non_negative",
    "check_positive",
]
