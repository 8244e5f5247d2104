"""Closed-loop walking of Talos in MuJoCo: MPC every T on the measured CoM, whole-body IK at 100 Hz,
MuJoCo at its own time step.

The MPC (:mod:`humanoid_srf.mpc`) decides the CoM motion and the footsteps; the gait schedule
(:mod:`humanoid_srf.gait`) decides when the support foot switches; the IK
(:mod:`humanoid_srf.robot.ik`) turns the CoM and foot references into joint position targets for the
position actuators.  The loop emits plain records (:class:`WalkFrame`, :class:`PlanFrame`) through an
optional sink, and knows nothing of how they are stored.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from humanoid_srf.gait import GaitState, advance_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import InfeasibleMPCError, MPCPlan, WalkingMPC
from humanoid_srf.params import WalkingConfig
from humanoid_srf.robot.ik import IKTargets, WholeBodyIK
from humanoid_srf.robot.mjcf import SOLE_CENTER_X, SOLE_HALF_LENGTH, SOLE_HALF_WIDTH, load_mujoco_model
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.robot.swing import pose_from_xy_yaw, swing_foot_trajectory
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.walking.sensing import ContactState, Sensors, trunk_tilt


@dataclass(frozen=True)
class WalkSettings:
    """How to walk.

    Attributes:
        duration: walking time after the initial weight shift [s].
        speed, lateral: CoM velocity command [m/s].
        stop_at: time [s, from the start of walking] of a stop command (None: never).
        ik_rate: IK (and actuator target) rate [Hz]; a multiple of 1/T.
        swing_height: apex height of the swing foot [m].
        double_support: time at both ends of a step when the swing foot stays on the ground [s].
        weight_shift: duration of the initial CoM shift over the first support foot [s].
        record_rate: rate of the emitted frames [Hz].
    """

    duration: float = 20.0
    speed: float = 0.3
    lateral: float = 0.0
    stop_at: float | None = None
    ik_rate: float = 100.0
    swing_height: float = 0.05
    double_support: float = 0.1
    weight_shift: float = 2.0
    record_rate: float = 50.0


@dataclass(frozen=True)
class WalkFrame:
    """One emitted frame of the simulated robot (world frame, metres, seconds)."""

    time: float
    qpos: np.ndarray
    com: np.ndarray
    com_reference: np.ndarray
    com_velocity: np.ndarray
    velocity_command: np.ndarray
    cop: np.ndarray | None
    capture_point: np.ndarray
    support_polygon: np.ndarray
    support_foot: np.ndarray
    mpc_ms: float
    ik_ms: float


@dataclass(frozen=True)
class PlanFrame:
    """One MPC solution, as planned (world frame)."""

    time: float
    support_foot: np.ndarray
    footsteps: np.ndarray
    predicted_com: np.ndarray
    predicted_cop: np.ndarray


@dataclass
class WalkSummary:
    """Outcome of a walk (the JSON of ``humanoid-srf walk --summary``)."""

    fell: bool
    fall_reason: str
    duration_s: float
    distance_m: float
    lateral_m: float
    steps: int
    mean_speed_mps: float
    max_cop_margin_violation_m: float
    max_com_error_m: float
    realtime_factor: float
    certificate_holds: bool
    mpc_ms_median: float
    ik_ms_median: float
    measured_state_rejections: int
    final_com_speed_mps: float


Sink = Callable[[WalkFrame | PlanFrame], None]


@dataclass
class _Robot:
    robot: RobotModel
    mj_model: mujoco.MjModel
    mj_data: mujoco.MjData
    joint_map: JointMap
    sensors: Sensors
    ik: WholeBodyIK


def _load_robot(ik_dt: float) -> _Robot:
    robot = load_robot_model()
    mj_model = load_mujoco_model()
    mj_data = mujoco.MjData(mj_model)
    mujoco.mj_resetDataKeyframe(mj_model, mj_data, 0)
    mujoco.mj_forward(mj_model, mj_data)
    joint_map = JointMap.from_models(robot, mj_model)
    return _Robot(
        robot, mj_model, mj_data, joint_map, Sensors(robot, joint_map, mj_model), WholeBodyIK(robot, ik_dt)
    )


def _sole_centre(robot: RobotModel, q: np.ndarray, side: Side) -> np.ndarray:
    pose = robot.frame_pose(q, robot.sole_id(side.value))
    return (pose.translation + pose.rotation @ np.array([SOLE_CENTER_X, 0.0, 0.0]))[:2]


def _sole_pose(centre: np.ndarray, z: float = 0.0) -> pin.SE3:
    return pose_from_xy_yaw(centre[0] - SOLE_CENTER_X, centre[1], 0.0, z)


def _rectangle(centre: np.ndarray) -> np.ndarray:
    hl, hw = SOLE_HALF_LENGTH, SOLE_HALF_WIDTH
    corners = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
    return centre + corners


def _outside_distance(point: np.ndarray, polygon: np.ndarray) -> float:
    """Distance of ``point`` outside the convex polygon (counter-clockwise vertices); 0 inside."""
    worst = -np.inf
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        worst = max(worst, float(normal @ (point - a)))
    return max(worst, 0.0)


def _support_polygon(left: np.ndarray | None, right: np.ndarray | None) -> np.ndarray:
    """Convex hull (counter-clockwise) of the soles in contact."""
    points = np.vstack([_rectangle(c) for c in (left, right) if c is not None])
    centre = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    points = points[order]
    hull: list[np.ndarray] = []
    for p in np.vstack([points, points[:1]]):  # monotone chain on the angular order (gift wrap light)
        while len(hull) >= 2 and np.cross(hull[-1] - hull[-2], p - hull[-1]) <= 0:
            hull.pop()
        hull.append(p)
    return np.array(hull[:-1])


def walk(
    config: WalkingConfig,
    settings: WalkSettings,
    certificate_holds: bool,
    sink: Sink | None = None,
    progress: Callable[[str], None] | None = None,
) -> WalkSummary:
    """Walk Talos in MuJoCo with the MPC of ``config``; returns the summary (``fell`` when it fell)."""
    T = config.mpc.sampling_time
    ticks_per_sample = round(settings.ik_rate * T)
    if ticks_per_sample < 1 or abs(ticks_per_sample - settings.ik_rate * T) > 1e-9:
        raise ValueError(f"ik_rate {settings.ik_rate} Hz must be a multiple of 1/T = {1 / T} Hz")
    ik_dt = 1.0 / settings.ik_rate
    r = _load_robot(ik_dt)
    physics_steps = max(1, round(ik_dt / r.mj_model.opt.timestep))
    record_every = max(1, round(settings.ik_rate / settings.record_rate))
    h = config.robot.com_height
    A0, B0 = axis_dynamics(T)

    q = r.robot.q_ref.copy()
    left0, right0 = _sole_centre(r.robot, q, Side.LEFT), _sole_centre(r.robot, q, Side.RIGHT)
    feet = {Side.LEFT: left0, Side.RIGHT: right0}
    gait = GaitState(Phase(0, Side.RIGHT, config.mpc.steps), right0.copy(), left0.copy())
    mpc = WalkingMPC(config)
    base_x0, base_y0 = float(r.mj_data.qpos[0]), float(r.mj_data.qpos[1])

    stats = {"cop": 0.0, "com": 0.0, "rejections": 0, "steps": 0}
    mpc_ms: list[float] = []
    ik_ms: list[float] = []
    fell, reason = False, ""
    start_wall = time.perf_counter()
    sim_time = 0.0

    def step_physics(targets: IKTargets) -> float:
        nonlocal q
        q_previous = q
        q, _, info = r.ik.solve(q, targets)
        # Ramp the targets over the physics steps: a jump of one IK step makes torque spikes.
        for ctrl in r.joint_map.interpolated_ctrl(q_previous, q, physics_steps):
            r.mj_data.ctrl[:] = ctrl
            mujoco.mj_step(r.mj_model, r.mj_data)
        return info.solve_time * 1e3

    def check_fall(contacts: ContactState) -> str:
        if r.mj_data.qpos[2] < 0.6:
            return f"base height {r.mj_data.qpos[2]:.2f} m"
        tilt = trunk_tilt(r.mj_data)
        if tilt > 0.5:
            return f"trunk tilt {tilt:.2f} rad"
        if contacts.other_geoms:
            return f"non-foot contact with the floor: {', '.join(contacts.other_geoms)}"
        return ""

    # Initial weight shift: CoM from its standing position to rest above the first support foot, at
    # the LIPM height (double support, feet fixed).
    com_start = r.robot.com(q)
    com_goal = np.r_[right0 + np.array([0.0, 0.25 * (left0[1] - right0[1])]), h]
    n_shift = round(settings.weight_shift * settings.ik_rate)
    for i in range(n_shift):
        s = min(1.0, (i + 1) / (0.8 * n_shift))
        blend = s**3 * (10 - 15 * s + 6 * s**2)
        targets = IKTargets(
            com=com_start + blend * (com_goal - com_start),
            left_foot=_sole_pose(left0),
            right_foot=_sole_pose(right0),
        )
        step_physics(targets)
        reason = check_fall(r.sensors.contacts(r.mj_data))
        if reason:
            fell = True
            break
    if progress:
        progress(f"weight shifted over the right foot in {settings.weight_shift:.1f} s")

    plan: MPCPlan | None = None
    x_plan = np.zeros(6)
    n_ticks = round(settings.duration * settings.ik_rate)
    for tick in range(n_ticks if not fell else 0):
        t = tick * ik_dt
        sub = tick % ticks_per_sample
        stopping = settings.stop_at is not None and t >= settings.stop_at - 1e-9
        command = np.zeros(2) if stopping else np.array([settings.speed, settings.lateral])
        if sub == 0:
            if plan is not None:
                previous_support = gait.phase.support
                gait = advance_gait(gait, plan, config, walking=not stopping)
                if gait.phase.support != previous_support:
                    feet[gait.phase.support] = gait.support_foot.copy()
                    stats["steps"] += 1
            com_meas, vcom_meas = r.sensors.com(r.mj_data)
            predicted = x_plan if plan is None else two_axis(A0) @ x_plan + two_axis(B0) @ plan.jerk
            measured = predicted.copy()
            measured[[0, 3]] = com_meas[:2]
            measured[[1, 4]] = vcom_meas[:2]
            if plan is None:
                measured[[2, 5]] = 0.0
            wall = time.perf_counter()
            try:
                plan = mpc.plan(measured, gait.support_foot, gait.phase, command)
                x_plan = measured
            except InfeasibleMPCError:
                # The measured state left the feasible set (model mismatch): follow the prediction.
                stats["rejections"] += 1
                plan = mpc.plan(predicted, gait.support_foot, gait.phase, command)
                x_plan = predicted
            mpc_ms.append((time.perf_counter() - wall) * 1e3)
            if sink:
                sink(PlanFrame(t, plan.support_foot, plan.footsteps, plan.states[:, [0, 3]], plan.cop))

        # CoM reference: the planned cubic between samples.
        tau = (sub + 1) * ik_dt
        A_tau, B_tau = axis_dynamics(tau)
        x_ref = two_axis(A_tau) @ x_plan + two_axis(B_tau) @ plan.jerk
        com_ref = np.array([x_ref[0], x_ref[3], h])

        support = gait.phase.support
        swing = support.other
        contact = {support: True, swing: True}
        swing_pose = _sole_pose(feet[swing])
        if not gait.standing:
            t_step = gait.phase.sample * T + tau
            t_s = config.mpc.step_duration
            ds = settings.double_support
            if ds < t_step < t_s - ds:
                contact[swing] = False
                sample = swing_foot_trajectory(
                    (*gait.swing_start, 0.0),
                    (*plan.footsteps[0], 0.0),
                    t_step - ds,
                    t_s - 2 * ds,
                    settings.swing_height,
                )
                swing_pose = sample.pose
                swing_pose.translation[0] -= SOLE_CENTER_X
            elif t_step >= t_s - ds:
                swing_pose = _sole_pose(plan.footsteps[0])
        foot_pose = {support: _sole_pose(gait.support_foot), swing: swing_pose}
        targets = IKTargets(
            com=com_ref,
            left_foot=foot_pose[Side.LEFT],
            right_foot=foot_pose[Side.RIGHT],
            left_contact=contact[Side.LEFT],
            right_contact=contact[Side.RIGHT],
        )
        ik_ms.append(step_physics(targets))
        sim_time = t + ik_dt

        contacts = r.sensors.contacts(r.mj_data)
        touching = {Side.LEFT: contacts.left, Side.RIGHT: contacts.right}
        in_contact = [
            (gait.support_foot if side is support else feet[side])
            if side is support or touching[side]
            else None
            for side in (Side.LEFT, Side.RIGHT)
        ]
        polygon = _support_polygon(*in_contact)
        if contacts.cop is not None:
            stats["cop"] = max(stats["cop"], _outside_distance(contacts.cop, polygon))
        com_now, vcom_now = r.sensors.com(r.mj_data)
        stats["com"] = max(stats["com"], float(np.linalg.norm(com_now[:2] - com_ref[:2])))
        reason = check_fall(contacts)
        if sink and (tick % record_every == 0 or reason):
            omega = config.robot.omega
            sink(
                WalkFrame(
                    time=sim_time,
                    qpos=r.mj_data.qpos.copy(),
                    com=com_now,
                    com_reference=com_ref,
                    com_velocity=vcom_now[:2],
                    velocity_command=command,
                    cop=None if contacts.cop is None else np.r_[contacts.cop, 0.0],
                    capture_point=np.r_[com_now[:2] + vcom_now[:2] / omega, 0.0],
                    support_polygon=polygon,
                    support_foot=gait.support_foot.copy(),
                    mpc_ms=mpc_ms[-1],
                    ik_ms=ik_ms[-1],
                )
            )
        if reason:
            fell = True
            break
        if progress and tick % round(2.0 * settings.ik_rate) == 0 and tick:
            progress(f"t = {t:5.1f} s, base x = {r.mj_data.qpos[0] - base_x0:6.2f} m, steps {stats['steps']}")

    wall = time.perf_counter() - start_wall
    total_sim = sim_time + settings.weight_shift
    distance = float(r.mj_data.qpos[0] - base_x0)
    _, vcom_end = r.sensors.com(r.mj_data)
    return WalkSummary(
        fell=fell,
        fall_reason=reason,
        duration_s=sim_time,
        distance_m=distance,
        lateral_m=float(r.mj_data.qpos[1] - base_y0),
        steps=int(stats["steps"]),
        mean_speed_mps=distance / sim_time if sim_time > 0 else 0.0,
        max_cop_margin_violation_m=float(stats["cop"]),
        max_com_error_m=float(stats["com"]),
        realtime_factor=total_sim / wall if wall > 0 else 0.0,
        certificate_holds=certificate_holds,
        mpc_ms_median=float(np.median(mpc_ms)) if mpc_ms else 0.0,
        ik_ms_median=float(np.median(ik_ms)) if ik_ms else 0.0,
        measured_state_rejections=int(stats["rejections"]),
        final_com_speed_mps=float(np.linalg.norm(vcom_end[:2])),
    )
