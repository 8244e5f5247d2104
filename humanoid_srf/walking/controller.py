"""The walking controller: wires the estimator, the planner step, the tracker, the supervisor and the
metrics at every control tick (the IK rate, 100 Hz by default).

Per tick (``t`` the walking time, ``sub`` the tick within the MPC sample)::

    Supervisor.command(t) ─────────────────────────────┐ command (2,)
    every T:  PlannerStep.advance ── foot switch? ─► Tracker.reanchor, PlannerStep.land (measured sole)
              Supervisor.update(t, gait) ── STANDING? ─► Tracker.start_settling
              Measurement ─► lipm_state ─► PlannerStep.solve(state, Tracker.velocity_reference) ─► plan
    Tracker.reference(t, sub, plan, gait) ─► IK targets ─► Stabilizer.update (+ the ZMP shift) ─►
        stabilized_targets ─► WholeBodyIK ─► AngularMomentumFeedforward.update (the next tick's shift)
        ─► GravityCompensation.targets ─► RobotPlant.actuate (physics)
    StateEstimator.measure ─► ComOffsetObserver (the robot's CoM for the model's; latched at a switch)
        ─► Measurement ─► WalkMetrics, fall_reason, frame record
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin

from humanoid_srf.envelope import CommandEnvelope
from humanoid_srf.gait import GaitState
from humanoid_srf.params import WalkingConfig
from humanoid_srf.robot.gravity import GravityCompensation
from humanoid_srf.robot.ik import IKTargets, WholeBodyIK
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.walking.com_offset import ComOffsetObserver
from humanoid_srf.walking.estimator import VELOCITY_COORDINATES, Measurement, StateEstimator
from humanoid_srf.walking.metrics import WalkMetrics, WalkSummary, turning_covered
from humanoid_srf.walking.momentum import AngularMomentumFeedforward
from humanoid_srf.walking.planner_step import PlannerStep
from humanoid_srf.walking.plant import RobotPlant
from humanoid_srf.walking.settings import WalkSettings, pushes_force, pushes_wrench
from humanoid_srf.walking.stabilizer import Stabilizer, StabilizerOutput
from humanoid_srf.walking.supervisor import Supervisor, WalkMode, fall_reason
from humanoid_srf.walking.telemetry import Sink, frame_record, plan_record
from humanoid_srf.walking.tracker import Tracker, TrackingReference, ik_sole_centre, stabilized_targets

#: The modes in which the stabilizer acts (standing after a stop follows a double-support settle path).
_STABILIZED = (WalkMode.WALKING, WalkMode.STOPPING)


class WalkingController:
    """One walk of ``plant`` under the MPC of ``config``: :meth:`shift_weight`, then :meth:`tick` for
    every control period; :meth:`summary` at the end.  Records go to ``sink`` when given."""

    def __init__(
        self,
        config: WalkingConfig,
        settings: WalkSettings,
        plant: RobotPlant,
        sink: Sink | None = None,
        envelope: CommandEnvelope | None = None,
    ) -> None:
        self.config, self.settings, self.plant, self.sink = config, settings, plant, sink
        self.ik_dt = 1.0 / settings.ik_rate
        self.ticks_per_sample = round(settings.ik_rate * config.mpc.sampling_time)
        self.record_every = max(1, round(settings.ik_rate / settings.record_rate))
        #: Share of the CoP-implied acceleration in the MPC's initial state (fixed for the walk).
        self.acceleration_share = settings.acceleration_share(config)
        #: Share of the velocity innovation the MPC's initial state takes (the robot's by default).
        self.velocity_gain = settings.observer_gain(plant.robot.spec.walk)
        # One Pinocchio data for the estimator, the IK and the controller's own queries of the IK's model
        # (its CoM, its soles): each computes what it reads from scratch, and one copy of the kinematics
        # stays in the cache instead of three (``model.createData()`` also costs more than a tick).
        self.kinematics = plant.sensors.data
        self.ik = WholeBodyIK(plant.robot, self.ik_dt, data=self.kinematics)
        self.gravity = gravity_compensation(plant, settings, self.kinematics)
        """The servo targets that hold the IK's configuration against gravity (None: the IK's own)."""
        errors = settings.model_errors
        noise = (errors.velocity_noise, errors.noise_seed) if errors is not None else (0.0, 0)
        self.estimator = StateEstimator(plant.sensors, *noise)
        self.latency = errors is not None and errors.latency
        """One control period of latency: a tick uses the measurement of the tick before (a model error)."""
        window = settings.com_offset_steps(plant.robot.spec.walk) * config.mpc.step_duration
        self.com_offset = ComOffsetObserver(config.robot.omega, self.ik_dt, window) if window > 0.0 else None
        """The CoM offset observer (None: the model's CoM is taken for the robot's)."""
        self.measurement = self._observed(self.estimator.measure(plant.mj_data))
        self._latest = self.measurement
        self.q = plant.robot.q_ref.copy()
        self._servo_target = self.q
        """The servos' target of the last control period (the IK's configuration, compensated)."""
        self.base_start = plant.base_position()[:2]
        left, right = self.measurement.left_sole, self.measurement.right_sole
        gait = GaitState(Phase(0, Side.RIGHT, config.mpc.steps), right.copy())
        spec = plant.robot.spec
        self.planner = PlannerStep(
            config,
            gait,
            settings.yaw_parameters(config),
            settings.project_every_sample,
            settings.step_gain(config),
            settings.step_commitment(config, spec.walk),
        )
        self.fall_limits = spec.fall
        self.tracker = Tracker(
            config,
            settings,
            left,
            right,
            envelope,
            sole_center_x=spec.sole.center_x,
            double_support=settings.double_support_time(spec.walk),
        )
        timeline = settings.timeline()
        self.command_clipped = False
        if envelope is not None:
            timeline, self.command_clipped = timeline.saturated(envelope)
        max_yaw_rate = settings.yaw_parameters(config).max_rate(config.mpc.step_duration)
        timeline, self.yaw_clipped = timeline.yaw_limited(max_yaw_rate)
        self.timeline = timeline
        acceleration = settings.command_acceleration_bound(spec.walk)
        self.supervisor = Supervisor(settings, self.ik_dt, timeline, acceleration)
        self.metrics = WalkMetrics(disturbance=config.disturbance)
        gains = spec.walk.stabilizer if settings.stabilizer is None else settings.stabilizer
        # The half sizes of the sole box MuJoCo simulates (the configuration's sole spans it: the gate).
        self.stabilizer = Stabilizer(gains, config.robot.omega, self.ik_dt, spec.sole.half_size)
        self.momentum = AngularMomentumFeedforward(
            plant.robot.model, self.ik_dt, gains.angular_momentum, gains.angular_momentum_filter
        )
        self.last_stabilizer: StabilizerOutput | None = None
        self.time = 0.0
        """Walking time reached [s] (after the weight shift)."""
        self.simulated = 0.0
        """Simulated time [s], weight shift included."""
        self.fall = ""

    def shift_weight(self) -> str:
        """The initial weight shift over the first support foot (double support); returns the fall
        reason ("" when the robot stands)."""
        com_start = self.plant.robot.com(self.q, self.kinematics)
        for tick in range(round(self.settings.weight_shift * self.settings.ik_rate)):
            self._actuate(self.tracker.weight_shift_targets(tick, com_start))
            self.fall = self._fall_reason()
            if self.fall:
                break
        self.supervisor.mode = WalkMode.WALKING
        if self.com_offset is not None:  # the walk plans the corrected CoM from its first sample
            self.com_offset.latch()
            offset = self.com_offset.applied
            self.measurement = shifted_com(self.measurement, offset)
            self._latest = shifted_com(self._latest, offset)
        return self.fall

    def tick(self, index: int) -> str:
        """Control tick ``index`` of the walk (time ``index / ik_rate``); returns the fall reason."""
        t = index * self.ik_dt
        sub = index % self.ticks_per_sample
        command = self.supervisor.command(t)
        if sub == 0:
            self._sample(t, command)
            self.stabilizer.new_sample()
        if self.settings.pushes:
            self.plant.apply_wrench(pushes_wrench(self.settings.pushes, t))
        planner = self.planner
        assert planner.plan is not None
        reference = self.tracker.reference(t, sub, planner.plan, planner.x_plan, planner.gait)
        stabilized = self.stabilizer.update(
            reference.state,
            self.measurement,
            self.measurement.support_polygon(),
            active=self.supervisor.mode in _STABILIZED,
            planned_contacts=(reference.targets.left_contact, reference.targets.right_contact),
            zmp_shift=self.momentum.shift if self.momentum.share > 0.0 else None,
        )
        self.last_stabilizer = stabilized
        self._actuate(stabilized_targets(reference.targets, stabilized))
        self.time = t + self.ik_dt
        self._observe(index, reference, command)
        return self.fall

    def _observe(self, index: int, reference: TrackingReference, command: np.ndarray) -> None:
        """After the physics of tick ``index``: metrics, fall detection, and the frame record."""
        measurement = self.measurement
        polygon = measurement.support_polygon()
        tracking = self.supervisor.mode is not WalkMode.STANDING
        tracked = None if self.last_stabilizer is None else self.last_stabilizer.zmp_tracked
        self.metrics.record_tick(measurement, polygon, reference, tracking, self.config.robot.omega, tracked)
        self.fall = self._fall_reason()
        if self.sink and (index % self.record_every == 0 or self.fall):
            timings = (self.metrics.mpc_ms[-1] if self.metrics.mpc_ms else 0.0, self.metrics.ik_ms[-1])
            push = pushes_force(self.settings.pushes, index * self.ik_dt)
            references = (reference.com, command, self.last_stabilizer, push)
            self.sink(
                frame_record(
                    self.time, self.plant, measurement, polygon, references, timings, self.config.robot.omega
                )
            )

    def _fall_reason(self) -> str:
        """Why the robot fell ("" while it stands): the simulation diverged, or :func:`fall_reason`."""
        return self.plant.divergence or fall_reason(self.measurement, self.fall_limits)

    def _sample(self, t: float, command: np.ndarray) -> None:
        """The MPC sample at walking time ``t``: gait advance, foot switch, mode, plan."""
        measurement, planner, tracker = self.measurement, self.planner, self.tracker
        stopping, yaw_rate = self.supervisor.stop_commanded(t), self.supervisor.yaw_rate(t)
        if planner.plan is None and not stopping:
            planner.schedule_first_steps(yaw_rate)
        switched = planner.advance(walking=not stopping, yaw_rate=yaw_rate)
        if switched:
            self._switch_support()
        was_standing = self.supervisor.mode is WalkMode.STANDING
        mode = self.supervisor.update(t, planner.gait.standing)
        if mode is WalkMode.STANDING and not was_standing:
            tracker.start_settling(t, measurement)
        if self.settings.feedback and mode is not WalkMode.STANDING:
            tracker.com_offset = self._offset()
            tracker.update_lag(measurement.com, self.plant.robot.com(self.q, self.kinematics))
        settings = self.settings
        standing = mode is WalkMode.STANDING
        state = planner.initial_state(
            measurement,
            self.stabilizer.zmp_filtered,
            settings.feedback,
            self.acceleration_share,
            settings.acceleration_cop_margin,
            velocity_gain=1.0 if standing else self.velocity_gain,
        )
        velocity = state[list(VELOCITY_COORDINATES)]
        self.metrics.record_velocity_estimate(measurement.com_velocity[:2] - velocity, standing)
        self.metrics.record_one_step_error(
            planner.one_step_error(state),
            standing=standing,
            switch=switched,
            sample=planner.gait.phase.sample,
        )
        reference = tracker.velocity_reference(
            command, measurement.com_velocity, stopping, planner.gait.support_yaw
        )
        swing = planner.gait.phase.support.other
        touching = measurement.contacts.left if swing is Side.LEFT else measurement.contacts.right
        output = planner.solve(state, reference, measurement.sole(swing) if touching else None)
        self.metrics.record_plan(output.projection, output.milliseconds, standing=standing)
        if self.sink:
            self.sink(plan_record(t, output.plan, self.config.robot.com_height))

    def _switch_support(self) -> None:
        """After a foot switch: the new support foot is where the sole really is; the IK keeps its feet
        where its model has them."""
        support = self.planner.gait.phase.support
        measured = self.measurement.sole(support)
        robot, q = self.plant.robot, self.q
        self.tracker.reanchor(
            ik_sole_centre(robot, q, Side.LEFT, self.kinematics),
            ik_sole_centre(robot, q, Side.RIGHT, self.kinematics),
            support,
            measured,
            self.planner.gait.support_yaw,
            (self.measurement.left_yaw, self.measurement.right_yaw),
        )
        self.planner.land(measured)
        self.metrics.steps += 1
        if self.com_offset is not None:
            self.com_offset.latch()

    def _actuate(self, targets: IKTargets) -> None:
        """IK step to ``targets``, one control period of physics (the servos sent the IK's configuration,
        compensated for gravity), then measure."""
        q_previous = self.q
        self.q, _, info = self.ik.solve(self.q, targets)
        if self.momentum.share > 0.0:
            self.momentum.update(q_previous, self.q)
        self.metrics.ik_ms.append(info.solve_time * 1e3)
        target = self.q if self.gravity is None else self.gravity.targets(self.q, targets)
        self.plant.actuate(self._servo_target, target)
        self._servo_target = target
        self.simulated += self.ik_dt
        latest = self._observed(self.estimator.measure(self.plant.mj_data))
        self.measurement, self._latest = (self._latest, latest) if self.latency else (latest, latest)

    def _offset(self) -> np.ndarray:
        """The CoM offset estimate (2,) [m] (zeros without an observer)."""
        return np.zeros(2) if self.com_offset is None else self.com_offset.applied.copy()

    def _observed(self, measurement: Measurement) -> Measurement:
        """``measurement`` (as read) into the CoM offset observer, and moved by the offset it applies
        (:func:`shifted_com`); unchanged without an observer."""
        if self.com_offset is None:
            return measurement
        if measurement.contacts.cop is not None:
            self.com_offset.update(measurement.com, measurement.contacts.cop)
        return shifted_com(measurement, self.com_offset.applied)

    def summary(
        self, wall: float, certificate_holds: bool, turning_certified: tuple[float, ...] | None = None
    ) -> WalkSummary:
        """The summary of the walk so far (``wall``: its compute time [s]; ``turning_certified``: Theta
        when the gate certified turning for it)."""
        return self.metrics.summary(
            fall_reason=self.fall,
            duration=self.time,
            displacement=self.plant.base_position()[:2] - self.base_start,
            final=self.measurement,
            simulated=self.simulated,
            wall=wall,
            # A turned step is covered only by the certificate of turning (Theta).
            certificate_holds=certificate_holds
            and turning_covered(self.planner.increments_used, turning_certified),
            turning=(sorted(self.planner.increments_used), self.yaw_clipped),
            turning_certified=turning_certified,
        )


def gravity_compensation(
    plant: RobotPlant, settings: WalkSettings, data: pin.Data | None = None
) -> GravityCompensation | None:
    """The gravity compensation of ``settings`` (its share, or the robot spec's) on the servos of
    ``plant``, computed in ``data``; None when its share is 0."""
    share = settings.gravity_share(plant.robot.spec.walk)
    return GravityCompensation(plant.robot, plant.servo_stiffness, share, data) if share else None


def shifted_com(measurement: Measurement, offset: np.ndarray) -> Measurement:
    """``measurement`` with its CoM moved by the horizontal ``offset`` (2,) [m] (the CoM offset
    observer's: the robot's CoM estimated from its model's)."""
    com = measurement.com.copy()
    com[:2] += offset
    return dataclasses.replace(measurement, com=com)
