"""How to walk: the settings of one walk (:class:`WalkSettings`) and the pushes applied during it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_srf.mpc import StepCommitment
from humanoid_srf.params import ConfigError, WalkingConfig, YawParameters
from humanoid_srf.params.gains import (
    StabilizerGains,
    check_bound,
    check_count,
    check_fraction,
    check_share,
)
from humanoid_srf.params.spec import WalkTuning
from humanoid_srf.simulation import lateral_step_gain
from humanoid_srf.tolerances import RATIO_TOL, TIME_TOL
from humanoid_srf.walking.commands import CommandTimeline
from humanoid_srf.walking.model_errors import ModelErrors


@dataclass(frozen=True)
class Push:
    """A horizontal force on the pelvis (``base_link``) during the walk (a robustness test).

    Attributes:
        time: start [s, from the start of walking].
        force: (fx, fy) world frame [N].
        duration: how long it acts [s].
    """

    time: float
    force: tuple[float, float]
    duration: float = 0.1

    def active(self, t: float) -> bool:
        """Whether the push acts at time ``t`` (within :data:`~humanoid_srf.tolerances.TIME_TOL`: the
        loop samples ``t`` on a tick grid, and a push of 0.1 s from 1.6 s must act on exactly 10 ticks
        of 10 ms, not 11)."""
        return self.time - TIME_TOL <= t < self.time + self.duration - TIME_TOL

    def wrench(self, t: float) -> np.ndarray:
        """The 6-D ``xfrc_applied`` row at time ``t`` (zero outside the push)."""
        return np.r_[self.force, 0.0, 0.0, 0.0, 0.0] if self.active(t) else np.zeros(6)

    @property
    def impulse(self) -> float:
        """Magnitude of the impulse [N s]."""
        return float(np.hypot(*self.force) * self.duration)


def pushes_force(pushes: tuple[Push, ...], t: float) -> np.ndarray | None:
    """Sum of the forces (fx, fy) [N] of the pushes acting at time ``t``; None when none acts."""
    active = [push.force for push in pushes if push.active(t)]
    return np.sum(active, axis=0) if active else None


def pushes_wrench(pushes: tuple[Push, ...], t: float) -> np.ndarray:
    """Sum of the wrenches (6,) of the pushes acting at time ``t`` (:func:`pushes_force`, no torque)."""
    force = pushes_force(pushes, t)
    return np.zeros(6) if force is None else np.r_[force, 0.0, 0.0, 0.0, 0.0]


#: Default share of the CoP-implied CoM acceleration in the MPC's initial state (configurations
#: without a disturbance box; :meth:`WalkSettings.acceleration_share`).  0.75: at 0.3 m/s, 20 s, the CoP
#: tracking median is 15.2 mm against 16.5 with 0 (the plan's own acceleration); 1 fell at 0.45 m/s
#: with the stabilizer without foot-CoP admittance (``CHANGELOG.md``).
MEASURED_ACCELERATION = 0.75

#: Largest yaw-rate command accepted [rad/s]: half a turn per second is no walking command (the yaw
#: schedule limits the rate it walks far below, see :meth:`~humanoid_srf.params.YawParameters.max_rate`).
MAX_YAW_RATE = math.pi


def check_yaw_rate(value: object, field_name: str) -> float:
    """``value`` as a yaw rate [rad/s]: a finite number within +-:data:`MAX_YAW_RATE`, else a
    :class:`~humanoid_srf.params.ConfigError` naming ``field_name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(field_name, f"must be a finite yaw rate in rad/s, got {value!r}")
    if abs(value) > MAX_YAW_RATE:
        raise ConfigError(
            field_name, f"|{value}| rad/s is more than {MAX_YAW_RATE:.4f} rad/s (half a turn/s)"
        )
    return float(value)


@dataclass(frozen=True)
class WalkSettings:
    """How to walk.

    Attributes:
        duration: walking time after the initial weight shift [s].
        speed, lateral: constant CoM velocity command [m/s], reached after ``ramp``, in the frame of
            the support foot (forward, leftward).
        yaw_rate: constant yaw-rate command [rad/s] (counter-clockwise), reached after ``ramp``; the
            walk quantises it to the increments per step of ``yaw`` (:mod:`humanoid_srf.yaw`).
        yaw: the yaw schedule's set Theta of increments and its inward/outward limits; None (the
            default): the configuration's (:attr:`~humanoid_srf.params.WalkingConfig.yaw`, its
            ``[yaw]`` table), see :meth:`yaw_parameters`.
        commands: a command timeline instead (:class:`~humanoid_srf.walking.commands.CommandTimeline`,
            its own ramp between entries); ``speed``, ``lateral`` and ``yaw_rate`` are then ignored.
        stop_at: time [s, from the start of walking] of a stop command (None: never).
        ik_rate: IK (and actuator target) rate [Hz]; a multiple of 1/T.
        swing_height: apex height of the swing foot [m].
        double_support: time at both ends of a step during which the swing foot stays on the ground [s]
            (None: the robot spec's ``walk.double_support``, Talos 0.05, G1 0.1).
        weight_shift: duration of the initial CoM shift over the first support foot [s].
        record_rate: rate of the emitted frames [Hz]; at most ``ik_rate``.
        ramp: time over which the velocity command rises from 0 to (speed, lateral) [s].
        com_lead: how far ahead on the planned CoM trajectory the IK is sent [s] (compensates the lag of
            the position servos).
        lag_compensation: fraction of the measured CoM lag (measured minus IK model CoM at the last MPC
            sample) that the IK target anticipates (0: none, 1: all).
        settle: after a stop, once the MPC's schedule stands on its last support foot, time [s] in
            which the CoM is brought to rest between both feet (double support, see :func:`settle_path`).
        velocity_integral_gain: gain [1/s] of the integral of the velocity error added to the MPC's
            velocity reference (0 disables it).
        max_velocity_correction: bound [m/s] on that correction; the integral's *state* is saturated at
            the same bound (anti-windup: a command the robot cannot reach does not wind it up).
        velocity_integral_leak: time constant [s] with which the integral forgets (leaks); ``inf``
            disables the leak.  60 s: long against a step (0.8 s) and the ramp (1 s), so that the
            steady-state correction stays (the residual velocity error is 1 / (gain x leak) = 1/30 of
            the correction), while a stale correction fades after a command change.  Sensitivity, 20 s
            at 0.3 m/s: inf 5.41 m, 60 s 5.35 m, 30 s 5.31 m, 10 s 5.19 m walked.
        pushes: horizontal pushes on the pelvis (they may overlap: their forces add).
        stabilizer: gains of the ZMP stabilizer between plan and IK (:mod:`~humanoid_srf.walking.stabilizer`);
            None: the robot spec's ``[walk.stabilizer]``.
        project_every_sample: plan from the projection of every measured state onto X (True), or
            from the measured state itself with the projector only on the fault path (False, the
            default; :meth:`~humanoid_srf.walking.planner_step.PlannerStep.solve`), so that the MPC
            plans from what was measured and a projection says the certificate did not cover a step.
            False by default: on the 120 paired Monte Carlo cases of seed 0 (model errors, 10 s) and
            60 of seed 1 with pushes, neither falls, and the CoP tracking median is 24.0 against
            24.8 mm (24.3 against 23.7 mm with the pushes; ``docs/walking.md``).  The projector returns
            a state inside X unchanged, so True plans the same as False from every state in X and
            differs only in the path taken (the projector's extra QP, a full solve).
        measured_acceleration: share [0, 1] of the CoP-implied CoM acceleration in the MPC's initial
            state (:meth:`~humanoid_srf.walking.planner_step.PlannerStep.initial_state`); None (the
            default): :meth:`acceleration_share`, i.e. 0 when the configuration's disturbance box D
            is non-zero but allows no acceleration error (then the acceleration is the plan's own, and
            the one-step error's acceleration coordinate is 0, inside D, by construction), else
            :data:`MEASURED_ACCELERATION`.
        lateral_step_gain: ``k`` [-] of the MPC's nominal steps (:class:`~humanoid_srf.mpc.WalkingMPC`:
            the cost pulls a sideways step towards ``k`` times the command's); None (the default):
            :meth:`step_gain`, the ``k`` with which the LIPM closed loop walks the largest lateral
            command the envelope lets through (:func:`humanoid_srf.simulation.lateral_step_gain`;
            ``talos`` 1.56).  Only the cost: the certificate does not depend on it.  Sensitivity,
            ``talos``, 10 s at 0.15 m/s sideways (left / right): 1 walks 1.19 / -1.38 m with no
            projection, 1.56 1.34 / -1.52 m with 3 / 7 projected states, 2 1.37 / -1.52 m with 6 / 9
            (``docs/walking.md``, Sideways nominal steps).
        acceleration_cop_margin: the measured CoP is clamped this far inside the support sole before it
            gives that acceleration [m] (1 cm: constraint (10) wants it in the sole at sample 0).
        feedback: plan from the measured CoM state (True, the closed loop) or from the MPC's own
            prediction (False: open loop, a diagnostic of the tracking alone).
        landing_commitment: weight of the MPC's pin of the landing step (:class:`~humanoid_srf.mpc.
            StepCommitment`, the units of ``CostWeights.footstep``) over the last samples of a step: the
            step is held where the swing sole touched down (else at the last plan's step), since a step
            moved once the foot is landing becomes a landing error.  A cost term: the certificate does
            not depend on it.  1e4 (the footstep weight 10 times 1000): 20 s of ``talos`` at
            (0.3, 0.1) m/s, the switch's position error (the landing error) is 11.9 / 3.1 / 2.9 / 2.8
            mm along x and 15.4 / 5.7 / 5.5 / 5.5 mm along y with 0 / 1e3 / 1e4 / 1e5, the samples
            outside D 23 / 13 / 13 / 13 of 199; 0.15 m/s sideways 36 / 36 / 24 / 24; 2 samples instead
            of 1 change neither (``docs/walking.md``, Landing where the step is).  None: the robot
            spec's ``walk.landing_commitment`` (Talos 1e4, G1 100).
        landing_commitment_samples: the last samples of a step the pin acts in (None: those that lie in
            the double support before the switch, ``round(double_support / T)``: 1 for G1's 0.1 s, none
            for Talos's 0.05 s).  Sensitivity, ``talos`` 20 s (``docs/walking.md``, Landing where the
            step is), samples outside D of 199 with 0 / 1 samples: 0.3 m/s 1 / 0, 0.45 m/s 6 / 23, the
            turn in place at 0.3 rad/s 0 / 8, the circle at (0.2 m/s, 0.2 rad/s) 14 / 11: 1 moves the
            errors, it does not remove them.
        velocity_observer_gain: share [-] of the velocity innovation (the measured CoM velocity minus the last
            plan's prediction (15)) that the MPC's initial state takes at each sample while walking
            (:func:`~humanoid_srf.walking.estimator.observed_velocity`; standing after a stop: the measured
            velocity); 1: the measured velocity; None (the default): the robot spec's
            ``walk.velocity_observer_gain`` (Talos 0.05, G1 1).  The certificate covers the state the MPC
            plans from, the estimate; the summary's ``velocity_estimate_gap_max_mps`` says how far it was from
            the measured velocity.  Sensitivity, ``talos`` (with a box D sized with 0.05 on the walks alone,
            ``docs/walking.md``), 0.2 / 0.1 / 0.05: samples outside D of the 60 s random timelines of seeds 7,
            21 and 33 (of 599 each) 10-30 / 1 / 0-1; the model-error campaign's first 30 cases inside D 0 / 5
            / 17; 15 s at 0.3 m/s with 20 mm/s of velocity noise, the estimate's rms error to the true
            velocity 8.1 / 8.1 / 8.4 mm/s (measured: 19.2) (``docs/walking.md``, The velocity observer).
        command_acceleration: the fastest [m/s^2] the velocity command is followed (the norm of its change per
            second; :class:`~humanoid_srf.walking.commands.RateLimitedCommand`): a change of command (a
            timeline's entry, the ramp from rest) reaches the MPC no faster, a stop at once; ``inf``: as
            commanded; None (the default): the robot spec's ``walk.command_acceleration`` (Talos 0.1, G1
            ``inf``).  The MPC replans its steps from the command: a fast change moves the landing step late
            and drives the whole body off the LIPM for a step.  Sensitivity, ``talos`` (with a box D sized
            with 0.1 on the walks alone, ``docs/walking.md``), inf / 0.2 / 0.1 / 0.05: samples outside D of
            the 60 s random timelines of seeds 7, 21 and 33 (of 599 each) 7-8 / 2-6 / 0-1 / 0, the command
            followed 0 / 47-67 / 99-141 / 147-170 mm/s (rms) from the timeline's; 0.3 m/s reached 3 s after
            the start with 0.1 (``docs/walking.md``, Following the command).
        com_offset_window: the window [steps] of the CoM offset observer
            (:class:`~humanoid_srf.walking.com_offset.ComOffsetObserver`), which estimates how far the
            robot's CoM is from its model's (a payload, link masses): the MPC plans and the stabilizer
            regulates the corrected CoM, and the IK is sent the offset less; 0: no observer (the
            model's CoM is the robot's); None (the default): the robot spec's
            ``walk.com_offset_window`` (Talos 4, two gait cycles; G1 0).
        gravity_compensation: the share [-] of the static joint torques of the IK's configuration sent
            through the position servos as target offsets (``tau / kp``, the spec's nominal stiffness;
            :class:`~humanoid_srf.robot.gravity.GravityCompensation`), in [0, 1]; 0: the servos are sent
            the IK's configuration and sag under the load; None (the default): the robot spec's
            ``walk.gravity_compensation`` (Talos 0.25, G1 0).  Sensitivity, ``talos``, 0 / 0.25 / 0.5 /
            0.75 / 1: the worst of the six 60 s random timelines of ``docs/walking.md`` needs 1.04 /
            0.96 / 0.87 / 1.02 / 1.25 D; the model-error campaign (200 cases) has 183 / 190 / 185 /
            159 of them inside D with seed 0, 187 / 192 / 182 with seed 1.
        model_errors: how the simulated robot and its sensing differ from the controller's models
            (:class:`~humanoid_srf.walking.model_errors.ModelErrors`: payload, masses, friction, gains,
            velocity noise, latency); None: none, the nominal walk.
    """

    duration: float = 20.0
    speed: float = 0.3
    lateral: float = 0.0
    stop_at: float | None = None
    commands: CommandTimeline | None = None
    ik_rate: float = 100.0
    swing_height: float = 0.05
    double_support: float | None = None
    weight_shift: float = 1.5
    record_rate: float = 50.0
    ramp: float = 1.0
    com_lead: float = 0.0
    feedback: bool = True
    pushes: tuple[Push, ...] = ()
    lag_compensation: float = 0.5
    settle: float = 1.5
    velocity_integral_gain: float = 0.5
    max_velocity_correction: float = 0.1
    velocity_integral_leak: float = 60.0
    stabilizer: StabilizerGains | None = None
    measured_acceleration: float | None = None
    project_every_sample: bool = False
    acceleration_cop_margin: float = 0.01
    lateral_step_gain: float | None = None
    model_errors: ModelErrors | None = None
    yaw_rate: float = 0.0
    yaw: YawParameters | None = None
    landing_commitment: float | None = None
    landing_commitment_samples: int | None = None
    velocity_observer_gain: float | None = None
    command_acceleration: float | None = None
    com_offset_window: int | None = None
    gravity_compensation: float | None = None

    def timeline(self) -> CommandTimeline:
        """The command timeline of this walk (the constant ``(speed, lateral)`` unless ``commands``)."""
        if self.commands is not None:
            return self.commands
        return CommandTimeline.constant(self.speed, self.lateral, self.ramp, self.yaw_rate)

    def acceleration_share(self, config: WalkingConfig) -> float:
        """The share of the CoP-implied acceleration the loop plans from (``measured_acceleration``
        when given): 0 when ``config.disturbance`` is a non-zero box whose acceleration half-widths are
        0 (the certificate covers no acceleration error, so the loop does not make one), otherwise
        :data:`MEASURED_ACCELERATION`."""
        if self.measured_acceleration is not None:
            return self.measured_acceleration
        box = config.disturbance
        if not box.is_zero and all(b.x[2] == 0.0 and b.y[2] == 0.0 for b in box.boxes):
            return 0.0
        return MEASURED_ACCELERATION

    def double_support_time(self, walk: WalkTuning) -> float:
        """``double_support`` [s], or the robot's (``walk``: its spec's tuning) when None."""
        return walk.double_support if self.double_support is None else self.double_support

    def command_acceleration_bound(self, walk: WalkTuning) -> float:
        """``command_acceleration`` [m/s^2], or the robot's (``walk``: its spec's tuning) when None."""
        bound = self.command_acceleration
        return walk.command_acceleration if bound is None else bound

    def gravity_share(self, walk: WalkTuning) -> float:
        """``gravity_compensation`` [-], or the robot's (``walk``: its spec's tuning) when None."""
        share = self.gravity_compensation
        return walk.gravity_compensation if share is None else share

    def com_offset_steps(self, walk: WalkTuning) -> int:
        """``com_offset_window`` [steps], or the robot's (``walk``: its spec's tuning) when None."""
        steps = self.com_offset_window
        return walk.com_offset_window if steps is None else steps

    def observer_gain(self, walk: WalkTuning) -> float:
        """``velocity_observer_gain``, or the robot's (``walk``: its spec's tuning) when None."""
        gain = self.velocity_observer_gain
        return walk.velocity_observer_gain if gain is None else gain

    def step_commitment(self, config: WalkingConfig, walk: WalkTuning) -> StepCommitment:
        """The MPC's pin of the landing step (:class:`~humanoid_srf.mpc.StepCommitment`):
        ``landing_commitment`` (None: the robot's, ``walk.landing_commitment``) over
        ``landing_commitment_samples`` samples (None: the samples that lie in the double support before
        a switch, ``round(double_support / T)``: none for Talos's 0.05 s at T = 0.1 s)."""
        samples = self.landing_commitment_samples
        if samples is None:
            samples = round(self.double_support_time(walk) / config.mpc.sampling_time)
        weight = walk.landing_commitment if self.landing_commitment is None else self.landing_commitment
        return StepCommitment(weight, samples)

    def step_gain(self, config: WalkingConfig) -> float:
        """The MPC's lateral step gain (``lateral_step_gain`` when given, else the LIPM's calibration
        :func:`~humanoid_srf.simulation.lateral_step_gain` for ``config``)."""
        if self.lateral_step_gain is not None:
            return self.lateral_step_gain
        return lateral_step_gain(config)

    def yaw_parameters(self, config: WalkingConfig) -> YawParameters:
        """The Theta and limits this walk turns by: ``yaw`` when given, else ``config.yaw`` (the
        configuration's ``[yaw]``)."""
        return config.yaw if self.yaw is None else self.yaw

    def turns(self) -> bool:
        """Whether the walk is commanded to turn (a yaw rate anywhere in its timeline)."""
        return any(entry.yaw_rate != 0.0 for entry in self.timeline().entries)

    def validate(self, config: WalkingConfig) -> WalkSettings:
        """Raise :class:`~humanoid_srf.params.ConfigError` naming the first bad field."""
        for name in ("duration", "ik_rate", "weight_shift", "record_rate", "swing_height"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ConfigError(f"walk.{name}", f"must be a finite number > 0, got {value}")
        for name in (
            "ramp",
            "com_lead",
            "settle",
            "velocity_integral_gain",
            "max_velocity_correction",
            "landing_commitment",
        ):
            value = getattr(self, name)
            if value is None and name == "landing_commitment":  # the robot spec's
                continue
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError(f"walk.{name}", f"must be a finite number >= 0, got {value}")
        if self.stabilizer is not None:
            self.stabilizer.validate()
        if self.velocity_observer_gain is not None:
            check_share(self.velocity_observer_gain, "walk.velocity_observer_gain")
        if self.command_acceleration is not None:
            check_bound(self.command_acceleration, "walk.command_acceleration")
        if self.com_offset_window is not None:
            check_count(self.com_offset_window, "walk.com_offset_window")
        if self.gravity_compensation is not None:
            check_fraction(self.gravity_compensation, "walk.gravity_compensation")
        if self.measured_acceleration is not None and not 0.0 <= self.measured_acceleration <= 1.0:
            raise ConfigError(
                "walk.measured_acceleration", f"must be in [0, 1], got {self.measured_acceleration}"
            )
        samples = self.landing_commitment_samples
        per_step = config.mpc.samples_per_step
        if samples is not None and (
            isinstance(samples, bool) or not isinstance(samples, int) or not 0 <= samples < per_step
        ):
            raise ConfigError(
                "walk.landing_commitment_samples", f"must be an integer in [0, {per_step}), got {samples!r}"
            )
        gain = self.lateral_step_gain
        if gain is not None and not (math.isfinite(gain) and gain > 0.0):
            raise ConfigError("walk.lateral_step_gain", f"must be a finite number > 0, got {gain}")
        if not (math.isfinite(self.acceleration_cop_margin) and self.acceleration_cop_margin >= 0.0):
            raise ConfigError(
                "walk.acceleration_cop_margin",
                f"must be a finite number >= 0, got {self.acceleration_cop_margin}",
            )
        if not self.velocity_integral_leak > 0.0:  # inf is allowed (no leak); nan is not
            raise ConfigError(
                "walk.velocity_integral_leak",
                f"must be a time > 0 s (inf: no leak), got {self.velocity_integral_leak}",
            )
        for name in ("speed", "lateral"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"walk.{name}", f"must be finite, got {getattr(self, name)}")
        check_yaw_rate(self.yaw_rate, "walk.yaw_rate")
        if self.yaw is not None and not isinstance(self.yaw, YawParameters):
            raise ConfigError("walk.yaw", f"must be YawParameters or None, got {self.yaw!r:.60}")
        self.yaw_parameters(config).validate()
        self._validate_events()
        self._validate_rates(config)
        return self

    def _validate_events(self) -> None:
        """The checks of :meth:`validate` on the pushes, the model errors and the stop time."""
        for i, push in enumerate(self.pushes):
            if not (
                math.isfinite(push.time)
                and math.isfinite(push.duration)
                and push.duration > 0
                and len(push.force) == 2
                and all(map(math.isfinite, push.force))
            ):
                raise ConfigError(
                    f"walk.pushes[{i}]", f"needs a finite time, force (fx, fy) and a duration > 0, got {push}"
                )
        if self.model_errors is not None:
            if not isinstance(self.model_errors, ModelErrors):
                raise ConfigError(
                    "walk.model_errors", f"must be ModelErrors or None, got {self.model_errors!r}"
                )
            self.model_errors.validate()
        if self.stop_at is not None and not (math.isfinite(self.stop_at) and self.stop_at >= 0.0):
            raise ConfigError("walk.stop_at", f"must be a time >= 0 s, got {self.stop_at}")

    def _validate_rates(self, config: WalkingConfig) -> None:
        """The checks of :meth:`validate` on the rates and the double support against ``config``'s
        periods."""
        T = config.mpc.sampling_time
        ticks = self.ik_rate * T
        if round(ticks) < 1 or abs(ticks - round(ticks)) > RATIO_TOL:
            raise ConfigError("walk.ik_rate", f"{self.ik_rate} Hz is not a multiple of 1/T = {1 / T:g} Hz")
        if self.record_rate > self.ik_rate:
            raise ConfigError("walk.record_rate", f"must be at most ik_rate = {self.ik_rate} Hz")
        if self.double_support is not None and not 0.0 <= self.double_support < config.mpc.step_duration / 2:
            raise ConfigError(
                "walk.double_support", f"must be in [0, t_s / 2 = {config.mpc.step_duration / 2} s)"
            )
