"""Closed-loop walking of Talos in MuJoCo: the MPC every T on the *measured* CoM state, whole-body IK at
100 Hz, MuJoCo at its own time step.

* The MPC (:mod:`humanoid_srf.mpc`) decides the CoM motion and the footsteps; the gait schedule
  (:mod:`humanoid_srf.gait`) decides when the support foot switches; the IK
  (:mod:`humanoid_srf.robot.ik`) turns the CoM and foot references into joint targets for the position
  actuators.
* The MPC works on the measured CoM position and velocity (and the acceleration it predicted, which
  nothing measures).  A measured state slightly outside X (5) (the full robot is not a LIPM) is
  replaced by its closest point of X (:class:`~humanoid_srf.mpc.FeasibleStateProjector`): every plan
  then lies in the certified set, and the projection distances are reported.
* At a foot switch the new support foot is where the swing foot *really* landed (measured sole), not
  where it was planned: the MPC keeps planning from reality.
* The IK integrates its own model (open-loop kinematics, stiff servos).  Its world and MuJoCo's drift
  apart by small foot slips; references are therefore passed relative to the support foot, i.e.
  shifted by ``ik_offset = IK support sole - measured support sole``.

The loop emits plain records (:class:`~humanoid_srf.records.FrameRecord`,
:class:`~humanoid_srf.records.PlanRecord`) through an optional sink and knows nothing of how
they are stored.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import mujoco
import numpy as np
import pinocchio as pin

from humanoid_srf.gait import GaitState, advance_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import FeasibleStateProjector, MPCPlan, WalkingMPC
from humanoid_srf.params import ConfigError, WalkingConfig
from humanoid_srf.records import FrameRecord, PlanRecord
from humanoid_srf.robot.ik import IKTargets, WholeBodyIK
from humanoid_srf.robot.mjcf import SOLE_CENTER_X, SOLE_HALF_LENGTH, SOLE_HALF_WIDTH, load_mujoco_model
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.robot.swing import minimum_jerk, pose_from_xy_yaw, swing_foot_trajectory
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.walking.geometry import outside_distance, support_polygon
from humanoid_srf.walking.sensing import ContactState, Sensors, trunk_tilt

#: A projection that moves the CoM by more than this [m] (or its velocity by 10x this [m/s]) counts as a
#: correction of the measured state in the summary.
PROJECTION_REPORT = 1e-3
#: Fall detection: base height [m] and trunk tilt [rad] limits.
MIN_BASE_HEIGHT = 0.6
MAX_TRUNK_TILT = 0.5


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

    def wrench(self, t: float) -> np.ndarray:
        """The 6-D ``xfrc_applied`` row at time ``t`` (zero outside the push)."""
        active = self.time <= t < self.time + self.duration
        return np.r_[self.force, 0.0, 0.0, 0.0, 0.0] if active else np.zeros(6)


@dataclass(frozen=True)
class WalkSettings:
    """How to walk.

    Attributes:
        duration: walking time after the initial weight shift [s].
        speed, lateral: CoM velocity command [m/s].
        stop_at: time [s, from the start of walking] of a stop command (None: never).
        ik_rate: IK (and actuator target) rate [Hz]; a multiple of 1/T.
        swing_height: apex height of the swing foot [m].
        double_support: time at both ends of a step during which the swing foot stays on the ground [s].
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
        max_velocity_correction: bound [m/s] on that correction.
        push: an optional horizontal push on the pelvis.
        feedback: plan from the measured CoM state (True, the closed loop) or from the MPC's own
            prediction (False: open loop, a diagnostic of the tracking alone).
    """

    duration: float = 20.0
    speed: float = 0.3
    lateral: float = 0.0
    stop_at: float | None = None
    ik_rate: float = 100.0
    swing_height: float = 0.05
    double_support: float = 0.1
    weight_shift: float = 1.5
    record_rate: float = 50.0
    ramp: float = 1.0
    com_lead: float = 0.0
    feedback: bool = True
    push: Push | None = None
    lag_compensation: float = 0.5
    settle: float = 1.5
    velocity_integral_gain: float = 0.5
    max_velocity_correction: float = 0.1

    def validate(self, config: WalkingConfig) -> WalkSettings:
        """Raise :class:`~humanoid_srf.params.ConfigError` naming the first bad field."""
        for name in ("duration", "ik_rate", "weight_shift", "record_rate", "swing_height"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ConfigError(f"walk.{name}", f"must be a finite number > 0, got {value}")
        for name in ("ramp", "com_lead", "settle", "velocity_integral_gain", "max_velocity_correction"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError(f"walk.{name}", f"must be a finite number >= 0, got {value}")
        for name in ("speed", "lateral"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"walk.{name}", f"must be finite, got {getattr(self, name)}")
        if self.push is not None and not (
            math.isfinite(self.push.time)
            and self.push.duration > 0
            and all(map(math.isfinite, self.push.force))
        ):
            raise ConfigError("walk.push", f"needs a finite time, force and a duration > 0, got {self.push}")
        if self.stop_at is not None and not (math.isfinite(self.stop_at) and self.stop_at >= 0.0):
            raise ConfigError("walk.stop_at", f"must be a time >= 0 s, got {self.stop_at}")
        T = config.mpc.sampling_time
        ticks = self.ik_rate * T
        if round(ticks) < 1 or abs(ticks - round(ticks)) > 1e-9:
            raise ConfigError("walk.ik_rate", f"{self.ik_rate} Hz is not a multiple of 1/T = {1 / T:g} Hz")
        if self.record_rate > self.ik_rate:
            raise ConfigError("walk.record_rate", f"must be at most ik_rate = {self.ik_rate} Hz")
        if not 0.0 <= self.double_support < config.mpc.step_duration / 2:
            raise ConfigError(
                "walk.double_support", f"must be in [0, t_s / 2 = {config.mpc.step_duration / 2} s)"
            )
        return self


@dataclass
class WalkSummary:
    """Outcome of a walk (the JSON of ``humanoid-srf walk --summary``).

    ``max_cop_margin_violation_m``: worst distance of the measured CoP (contact forces) outside the
    support polygon of the soles in contact; ``max_com_error_m``: worst horizontal distance between
    the measured CoM and the planned one; ``cop_tracking_*``: distance between the measured CoP and
    the plan's CoP (9) in single support; ``projected_states``: MPC samples whose measured state was
    moved into X by more than 1 mm (or 1 cm/s), ``max_projection_m`` the largest such move.
    """

    fell: bool
    fall_reason: str
    duration_s: float
    distance_m: float
    lateral_m: float
    steps: int
    mean_speed_mps: float
    max_cop_margin_violation_m: float
    max_com_error_m: float
    cop_tracking_median_m: float
    cop_tracking_p95_m: float
    realtime_factor: float
    certificate_holds: bool
    mpc_ms_median: float
    ik_ms_median: float
    projected_states: int
    max_projection_m: float
    final_com_speed_mps: float
    simulated_s: float

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


Sink = Callable[[FrameRecord | PlanRecord], None]


@dataclass
class _Robot:
    """The simulated robot and the models the controller uses on it."""

    robot: RobotModel
    mj_model: mujoco.MjModel
    mj_data: mujoco.MjData
    joint_map: JointMap
    sensors: Sensors
    ik: WholeBodyIK
    body_names: tuple[str, ...]
    body_ids: np.ndarray
    pelvis_body: int


def _load_robot(ik_dt: float) -> _Robot:
    robot = load_robot_model()
    mj_model = load_mujoco_model()
    mj_data = mujoco.MjData(mj_model)
    mujoco.mj_resetDataKeyframe(mj_model, mj_data, 0)
    mujoco.mj_forward(mj_model, mj_data)
    joint_map = JointMap.from_models(robot, mj_model)
    body_ids = np.arange(1, mj_model.nbody)
    names = tuple(mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_BODY, int(i)) for i in body_ids)
    return _Robot(
        robot,
        mj_model,
        mj_data,
        joint_map,
        Sensors(robot, joint_map, mj_model),
        WholeBodyIK(robot, ik_dt),
        names,
        body_ids,
        mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_BODY, "base_link"),
    )


def _sole_pose(centre: np.ndarray, z: float = 0.0) -> pin.SE3:
    """Flat pose of the sole frame whose box centre is at ``centre``."""
    return pose_from_xy_yaw(centre[0] - SOLE_CENTER_X, centre[1], 0.0, z)


@dataclass
class _Tracking:
    """Mutable bookkeeping of one walk."""

    gait: GaitState
    ik_feet: dict[Side, np.ndarray]
    """Sole centres in the IK's world, where the stance feet are held."""
    ik_offset: np.ndarray
    """IK support sole minus measured support sole (maps the MPC's world into the IK's)."""
    velocity_integral: np.ndarray = field(default_factory=lambda: np.zeros(2))
    """Integral of (command - measured CoM velocity) [m]."""
    settle_from: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None
    """(time, CoM, CoM velocity, goal) when the robot began standing after a stop (None: walking)."""
    lag: np.ndarray = field(default_factory=lambda: np.zeros(2))
    """Measured CoM minus the IK model's CoM at the last MPC sample (servo lag and compliance)."""
    plan: MPCPlan | None = None
    x_plan: np.ndarray = field(default_factory=lambda: np.zeros(6))
    steps: int = 0
    projected: int = 0
    max_projection: float = 0.0
    max_cop: float = 0.0
    max_com_error: float = 0.0
    mpc_ms: list[float] = field(default_factory=list)
    ik_ms: list[float] = field(default_factory=list)
    cop_errors: list[float] = field(default_factory=list)


def walk(
    config: WalkingConfig,
    settings: WalkSettings,
    certificate_holds: bool,
    sink: Sink | None = None,
    progress: Callable[[str], None] | None = None,
) -> WalkSummary:
    """Walk Talos in MuJoCo with the MPC of ``config``; returns the summary (``fell`` when it fell).

    ``certificate_holds`` is only reported: the gate that refuses uncertified parameters is the caller's
    (:func:`humanoid_srf.walking.gate.certified_walk`).
    """
    settings.validate(config)
    T = config.mpc.sampling_time
    ticks_per_sample = round(settings.ik_rate * T)
    ik_dt = 1.0 / settings.ik_rate
    r = _load_robot(ik_dt)
    physics_steps = max(1, round(ik_dt / r.mj_model.opt.timestep))
    record_every = max(1, round(settings.ik_rate / settings.record_rate))
    h, omega = config.robot.com_height, config.robot.omega
    A0, B0 = (two_axis(M) for M in axis_dynamics(T))
    mpc = WalkingMPC(config)
    projector = FeasibleStateProjector(config)

    q = r.robot.q_ref.copy()
    left0, right0 = r.sensors.sole_centres(r.mj_data)
    base0 = r.mj_data.qpos[:2].copy()
    track = _Tracking(
        gait=GaitState(Phase(0, Side.RIGHT, config.mpc.steps), right0.copy(), left0.copy()),
        ik_feet={Side.LEFT: left0.copy(), Side.RIGHT: right0.copy()},
        ik_offset=np.zeros(2),
    )
    start_wall = time.perf_counter()

    def step_physics(targets: IKTargets) -> None:
        nonlocal q
        q_previous = q
        q, _, info = r.ik.solve(q, targets)
        track.ik_ms.append(info.solve_time * 1e3)
        # Ramp the targets over the physics steps: a jump of one IK step makes torque spikes.
        for ctrl in r.joint_map.interpolated_ctrl(q_previous, q, physics_steps):
            r.mj_data.ctrl[:] = ctrl
            mujoco.mj_step(r.mj_model, r.mj_data)

    def fall_reason(contacts: ContactState) -> str:
        if r.mj_data.qpos[2] < MIN_BASE_HEIGHT:
            return f"base height {r.mj_data.qpos[2]:.2f} m"
        tilt = trunk_tilt(r.mj_data)
        if tilt > MAX_TRUNK_TILT:
            return f"trunk tilt {tilt:.2f} rad"
        if contacts.other_geoms:
            return f"non-foot contact with the floor: {', '.join(contacts.other_geoms)}"
        return ""

    # Initial weight shift (double support): the CoM moves to rest above the first support foot, at the
    # LIPM height, along a minimum-jerk path.
    com_start = r.robot.com(q)
    com_goal = np.r_[right0 + 0.25 * (left0 - right0), h]
    n_shift = round(settings.weight_shift * settings.ik_rate)
    reason = ""
    for i in range(n_shift):
        blend, _ = minimum_jerk(min(1.0, (i + 1) / (0.8 * n_shift)))
        step_physics(
            IKTargets(com_start + blend * (com_goal - com_start), _sole_pose(left0), _sole_pose(right0))
        )
        reason = fall_reason(r.sensors.contacts(r.mj_data))
        if reason:
            break
    if progress and not reason:
        progress(f"weight shifted over the right foot in {settings.weight_shift:.1f} s")

    def switch_support() -> None:
        """After a foot switch: the new support foot is where the sole really is."""
        gait = track.gait
        side = gait.phase.support
        left, right = r.sensors.sole_centres(r.mj_data)
        measured = left if side is Side.LEFT else right
        ik_left = _ik_sole_centre(r.robot, q, Side.LEFT)
        ik_right = _ik_sole_centre(r.robot, q, Side.RIGHT)
        track.ik_feet = {Side.LEFT: ik_left, Side.RIGHT: ik_right}
        track.ik_offset = track.ik_feet[side] - measured
        track.gait = GaitState(gait.phase, measured, gait.swing_start, gait.walking)
        track.steps += 1

    def mpc_step(t: float, command: np.ndarray, stopping: bool) -> None:
        if track.plan is not None:
            previous = track.gait.phase.support
            track.gait = advance_gait(track.gait, track.plan, config, walking=not stopping)
            if track.gait.phase.support != previous:
                switch_support()
        com, vcom = r.sensors.com(r.mj_data)
        if track.gait.standing and track.settle_from is None:
            left, right = r.sensors.sole_centres(r.mj_data)
            track.settle_from = (t, com[:2].copy(), vcom[:2].copy(), (left + right) / 2)
        if settings.feedback and track.settle_from is None:
            track.lag = com[:2] - (r.robot.com(q)[:2] - track.ik_offset)
        predicted = track.x_plan if track.plan is None else A0 @ track.x_plan + B0 @ track.plan.jerk
        measured = predicted.copy()
        measured[[0, 3]], measured[[1, 4]] = com[:2], vcom[:2]
        if track.plan is None:
            measured[[2, 5]] = 0.0
        if not settings.feedback and track.plan is not None:
            measured = predicted
        wall = time.perf_counter()
        projection = projector.project(measured, track.gait.support_foot, track.gait.phase)
        # Integral action on the velocity command: the full robot's CoP differs from the LIPM's by
        # slowly varying offsets (posture, servo sag) that a velocity-tracking MPC alone leaves as a
        # steady-state velocity error.  Only the reference changes, never the certified constraints.
        if settings.feedback and not stopping:
            track.velocity_integral += T * (command - vcom[:2])
        correction = np.clip(
            settings.velocity_integral_gain * track.velocity_integral,
            -settings.max_velocity_correction,
            settings.max_velocity_correction,
        )
        reference = command if stopping else command + correction
        track.plan = mpc.plan(projection.state, track.gait.support_foot, track.gait.phase, reference)
        track.x_plan = projection.state
        track.mpc_ms.append((time.perf_counter() - wall) * 1e3)
        if (
            projection.position_shift > PROJECTION_REPORT
            or projection.velocity_shift > 10 * PROJECTION_REPORT
        ):
            track.projected += 1
        track.max_projection = max(track.max_projection, projection.position_shift)
        if sink:
            plan = track.plan
            sink(
                PlanRecord(
                    t, plan.footsteps, plan.states[:, [0, 3]], plan.cop, plan.support_foot, com_height=h
                )
            )

    def ik_targets(t: float, sub: int) -> tuple[IKTargets, np.ndarray, np.ndarray]:
        """IK targets ``sub + 1`` IK steps after the last MPC sample, and the CoM reference (MPC world).

        Standing after a stop, both feet stay down and the CoM follows :func:`settle_path` to the middle
        of the feet: the LIPM of the MPC has no double support, in which the load sharing of the feet
        (not the MPC) decides the CoP.
        """
        plan, gait = track.plan, track.gait
        assert plan is not None
        tau = (sub + 1) * ik_dt
        A_tau, B_tau = axis_dynamics(tau + settings.com_lead)
        x_ref = two_axis(A_tau) @ track.x_plan + two_axis(B_tau) @ plan.jerk
        com_ref = np.array([x_ref[0], x_ref[3], h])
        # The MPC plans from the measured CoM; the IK moves its own model by the planned increments (it
        # starts each sample where it is, not where the lagging robot is), hence the lag is subtracted.
        lag_weight = settings.lag_compensation
        support, swing = gait.phase.support, gait.phase.support.other
        contact = {support: True, swing: True}
        poses = {side: _sole_pose(track.ik_feet[side]) for side in (Side.LEFT, Side.RIGHT)}
        velocity = {Side.LEFT: None, Side.RIGHT: None}
        if gait.standing and track.settle_from is not None:
            start, c0, v0, goal = track.settle_from
            com_ref[:2], velocity_2d = settle_path(c0, v0, goal, t + ik_dt - start, settings.settle)
            x_ref[[1, 4]] = velocity_2d
            # The settle path is feed-forward: the lag it started with fades out as the CoM comes to rest.
            lag_weight *= max(0.0, 1.0 - (t + ik_dt - start) / settings.settle)
        elif len(plan.footsteps):
            t_step = gait.phase.sample * T + tau
            t_s, ds = config.mpc.step_duration, settings.double_support
            target = plan.footsteps[0] + track.ik_offset
            if ds < t_step < t_s - ds:
                contact[swing] = False
                sample = swing_foot_trajectory(
                    (*track.ik_feet[swing], 0.0),  # where the swing foot lifted off
                    (*target, 0.0),
                    t_step - ds,
                    t_s - 2 * ds,
                    settings.swing_height,
                )
                poses[swing] = sample.pose
                poses[swing].translation[0] -= SOLE_CENTER_X
                velocity[swing] = sample.velocity
            elif t_step >= t_s - ds:
                poses[swing] = _sole_pose(target)
        offset = np.r_[track.ik_offset - lag_weight * track.lag, 0.0]
        targets = IKTargets(
            com=com_ref + offset,
            left_foot=poses[Side.LEFT],
            right_foot=poses[Side.RIGHT],
            left_contact=contact[Side.LEFT],
            right_contact=contact[Side.RIGHT],
            com_velocity=np.array([x_ref[1], x_ref[4], 0.0]),
            left_foot_velocity=velocity[Side.LEFT],
            right_foot_velocity=velocity[Side.RIGHT],
        )
        cop_ref = np.array([x_ref[0] - x_ref[2] / omega**2, x_ref[3] - x_ref[5] / omega**2])
        return targets, com_ref, cop_ref

    def emit_frame(
        t: float,
        measured: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
        contacts: ContactState,
        polygon: np.ndarray,
        com_ref: np.ndarray,
    ) -> None:
        """One frame from the measurements of this tick: (CoM, CoM velocity, left sole, right sole)."""
        com, vcom, left, right = measured
        assert sink is not None
        sink(
            FrameRecord(
                time=t,
                body_names=r.body_names,
                body_positions=r.mj_data.xpos[r.body_ids],
                body_quats_wxyz=r.mj_data.xquat[r.body_ids],
                com=com,
                com_reference=com_ref,
                cop_measured=None if contacts.cop is None else np.r_[contacts.cop, 0.0],
                capture_point=np.r_[com[:2] + vcom[:2] / omega, 0.0],
                support_polygon=np.c_[polygon, np.zeros(len(polygon))],
                left_foot=np.r_[left, 0.0],
                right_foot=np.r_[right, 0.0],
                com_velocity=vcom[:2],
                velocity_command=command,
                cop_bounds=np.c_[polygon.min(axis=0), polygon.max(axis=0)],
                mpc_ms=track.mpc_ms[-1] if track.mpc_ms else 0.0,
                ik_ms=track.ik_ms[-1],
            )
        )

    n_ticks = 0 if reason else round(settings.duration * settings.ik_rate)
    sim_time = 0.0
    command = np.zeros(2)
    for tick in range(n_ticks):
        t = tick * ik_dt
        sub = tick % ticks_per_sample
        stopping = settings.stop_at is not None and t >= settings.stop_at - 1e-9
        rise = 1.0 if settings.ramp == 0.0 else min(1.0, (t + ik_dt) / settings.ramp)
        command = np.zeros(2) if stopping else rise * np.array([settings.speed, settings.lateral])
        if sub == 0:
            mpc_step(t, command, stopping)
        if settings.push is not None:
            r.mj_data.xfrc_applied[r.pelvis_body] = settings.push.wrench(t)
        targets, com_ref, cop_ref = ik_targets(t, sub)
        step_physics(targets)
        sim_time = t + ik_dt

        contacts = r.sensors.contacts(r.mj_data)
        left, right = r.sensors.sole_centres(r.mj_data)
        soles = [c for c, touching in ((left, contacts.left), (right, contacts.right)) if touching]
        polygon = support_polygon(soles or [left, right], SOLE_HALF_LENGTH, SOLE_HALF_WIDTH)
        if contacts.cop is not None:
            track.max_cop = max(track.max_cop, outside_distance(contacts.cop, polygon))
            if len(soles) == 1 and track.settle_from is None:  # single support: the LIPM's CoP is real
                track.cop_errors.append(float(np.linalg.norm(contacts.cop - cop_ref)))
        com_now, vcom_now = r.sensors.com(r.mj_data)
        track.max_com_error = max(track.max_com_error, float(np.linalg.norm(com_now[:2] - com_ref[:2])))
        reason = fall_reason(contacts)
        if sink and (tick % record_every == 0 or reason):
            emit_frame(sim_time, (com_now, vcom_now, left, right), contacts, polygon, com_ref)
        if reason:
            break
        if progress and tick and tick % round(2.0 * settings.ik_rate) == 0:
            base_x = r.mj_data.qpos[0] - base0[0]
            progress(f"t = {t:5.1f} s, base x = {base_x:6.2f} m, steps {track.steps}")

    wall = time.perf_counter() - start_wall
    simulated = sim_time + (settings.weight_shift if n_ticks or not reason else 0.0)
    distance, lateral = (r.mj_data.qpos[:2] - base0).tolist()
    _, vcom_end = r.sensors.com(r.mj_data)
    return WalkSummary(
        fell=bool(reason),
        fall_reason=reason,
        duration_s=sim_time,
        distance_m=distance,
        lateral_m=lateral,
        steps=track.steps,
        mean_speed_mps=distance / sim_time if sim_time > 0 else 0.0,
        max_cop_margin_violation_m=track.max_cop,
        max_com_error_m=track.max_com_error,
        cop_tracking_median_m=float(np.median(track.cop_errors)) if track.cop_errors else 0.0,
        cop_tracking_p95_m=float(np.percentile(track.cop_errors, 95)) if track.cop_errors else 0.0,
        realtime_factor=simulated / wall if wall > 0 else 0.0,
        certificate_holds=certificate_holds,
        mpc_ms_median=float(np.median(track.mpc_ms)) if track.mpc_ms else 0.0,
        ik_ms_median=float(np.median(track.ik_ms)) if track.ik_ms else 0.0,
        projected_states=track.projected,
        max_projection_m=track.max_projection,
        final_com_speed_mps=float(np.linalg.norm(vcom_end[:2])),
        simulated_s=simulated,
    )


def settle_path(
    start: np.ndarray, velocity: np.ndarray, goal: np.ndarray, t: float, duration: float
) -> tuple[np.ndarray, np.ndarray]:
    """Quintic from ``start`` moving at ``velocity`` (zero acceleration) to rest at ``goal`` in
    ``duration``: position and velocity at time ``t`` (clamped to the end)."""
    s = min(max(t / duration, 0.0), 1.0)
    d, vT = np.asarray(goal) - start, np.asarray(velocity) * duration
    a3, a4, a5 = 10 * d - 6 * vT, -15 * d + 8 * vT, 6 * d - 3 * vT
    position = start + vT * s + a3 * s**3 + a4 * s**4 + a5 * s**5
    rate = vT + 3 * a3 * s**2 + 4 * a4 * s**3 + 5 * a5 * s**4
    return position, (rate / duration if s < 1.0 else np.zeros(2))


def _ik_sole_centre(robot: RobotModel, q: np.ndarray, side: Side) -> np.ndarray:
    """(x, y) of the sole box centre in the IK's model at ``q``."""
    pose = robot.frame_pose(q, robot.sole_id(side.value))
    return (pose.translation + pose.rotation @ np.array([SOLE_CENTER_X, 0.0, 0.0]))[:2]
