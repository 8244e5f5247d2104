"""The tracker: IK targets from the plan, at every control tick.

* **CoM reference**: the plan's CoM, ``tau`` after its sample, by the LIPM dynamics (15) under the
  plan's first jerk.
* **Swing foot**: lifts off after ``double_support``, follows :func:`~humanoid_srf.robot.swing.
  swing_foot_trajectory` to the plan's first footstep and lands ``double_support`` before the switch.
* **Two worlds**: the IK integrates its own model (open-loop kinematics, stiff servos), which drifts from
  MuJoCo's by small foot slips, in position and in yaw.  References are passed relative to the support
  foot by :class:`WorldMap`, the planar rigid motion that takes the measured support sole onto the IK's
  and turns about it by what the stance feet slipped in yaw (:meth:`Tracker.reanchor`), re-anchored at
  every foot switch: the swing foot lands where the plan put it, at the plan's yaw, in MuJoCo's world,
  and the yaw slips of the stance feet do not accumulate.
* **Lag compensation**: the position servos lag the IK; a fraction of the measured lag (measured CoM
  minus IK model CoM, in the MPC's world) is anticipated in the CoM target.
* **Velocity integral**: the full robot's CoP differs from the LIPM's by slowly varying offsets, which a
  velocity-tracking MPC alone leaves as a steady-state velocity error; an integral of it is added to the
  MPC's velocity *reference* (never to its certified constraints).
* **Turning**: each foot is held at the yaw it was sent to (the stance feet where they landed, the
  swing foot interpolating from its lift-off yaw to the plan's first footstep yaw, both in the IK's
  world); the IK's pelvis and torso follow the mean heading of the feet.  Velocities are compared in
  the support foot's frame.
* **Settling**: standing after a stop, both feet stay down and the CoM, its velocity, acceleration and
  CoP follow :func:`settle_path`: the capture point caught where it is, then moved to the middle of
  the feet (a double support the MPC's LIPM does not model).
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from humanoid_srf.envelope import CommandEnvelope
from humanoid_srf.gait import GaitState
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import MPCPlan
from humanoid_srf.params import WalkingConfig
from humanoid_srf.robot.ik import IKTargets
from humanoid_srf.robot.model import RobotModel
from humanoid_srf.robot.swing import minimum_jerk, pose_from_xy_yaw, swing_foot_trajectory
from humanoid_srf.schedule import Side
from humanoid_srf.walking.estimator import Measurement
from humanoid_srf.walking.settings import WalkSettings
from humanoid_srf.walking.stabilizer import StabilizerOutput

#: The weight shift reaches the CoM goal at this fraction of its duration, then holds it.
WEIGHT_SHIFT_MOTION = 0.8
#: Where the CoM rests after the weight shift: this fraction of the way from the first support sole
#: to the other one (0: above the support sole centre).
WEIGHT_SHIFT_FRACTION = 0.25


_NO_HEIGHT = np.zeros(1)
_NO_HEIGHT.flags.writeable = False


@dataclass(frozen=True)
class WorldMap:
    """The planar rigid motion from the MPC's world (MuJoCo's, measured) into the IK's: ``to_ik(p) =
    ik_anchor + R(yaw) (p - mpc_anchor)``, ``yaw`` [rad] how far the IK's world is turned against
    MuJoCo's (:meth:`Tracker.reanchor`), the anchors the support sole centre in each world [m].  The
    identity by default."""

    mpc_anchor: tuple[float, float] = (0.0, 0.0)
    ik_anchor: tuple[float, float] = (0.0, 0.0)
    yaw: float = 0.0

    @functools.cached_property
    def _rotation(self) -> tuple[float, float]:
        return math.cos(self.yaw), math.sin(self.yaw)

    def to_ik(self, x: float, y: float) -> tuple[float, float]:
        """The IK world's point of the MPC world's ``(x, y)``."""
        c, s = self._rotation
        dx, dy = x - self.mpc_anchor[0], y - self.mpc_anchor[1]
        return self.ik_anchor[0] + c * dx - s * dy, self.ik_anchor[1] + s * dx + c * dy

    def turn_to_ik(self, x: float, y: float) -> tuple[float, float]:
        """The IK world's vector of the MPC world's vector ``(x, y)`` (a velocity: turned, not moved)."""
        c, s = self._rotation
        return c * x - s * y, s * x + c * y

    def to_mpc(self, x: float, y: float) -> tuple[float, float]:
        """The MPC world's point of the IK world's ``(x, y)`` (the inverse of :meth:`to_ik`)."""
        c, s = self._rotation
        dx, dy = x - self.ik_anchor[0], y - self.ik_anchor[1]
        return self.mpc_anchor[0] + c * dx + s * dy, self.mpc_anchor[1] - s * dx + c * dy


def _angle(difference: float) -> float:
    """A difference of yaws [rad] brought into [-pi, pi]."""
    return math.remainder(difference, math.tau)


def _horizontal(xy: np.ndarray) -> np.ndarray:
    """``(x, y, 0)`` (3,) of a horizontal vector ``xy`` (2,) (``np.r_[xy, 0.0]`` without its cost)."""
    return np.concatenate((xy, _NO_HEIGHT))


def sole_pose(centre: np.ndarray, center_x: float, z: float = 0.0, yaw: float = 0.0) -> pin.SE3:
    """Flat pose, turned by ``yaw`` [rad], of the sole frame whose box centre is at ``centre`` (x, y)
    (the box centre lies ``center_x`` [m], the spec's ``sole.center_x``, ahead of the frame along the
    foot)."""
    if yaw == 0.0:
        return pose_from_xy_yaw(centre[0] - center_x, centre[1], 0.0, z)
    x = centre[0] - center_x * math.cos(yaw)
    return pose_from_xy_yaw(x, centre[1] - center_x * math.sin(yaw), yaw, z)


def ik_sole_centre(robot: RobotModel, q: np.ndarray, side: Side, data: pin.Data | None = None) -> np.ndarray:
    """(x, y) of the sole box centre in the IK's model at ``q`` (``data``: the Pinocchio data to
    compute it in, a new one when None)."""
    pose = robot.frame_pose(q, robot.sole_id(side.value), data)
    return (pose.translation + pose.rotation @ np.array([robot.spec.sole.center_x, 0.0, 0.0]))[:2]


def settle_path(
    start: np.ndarray, velocity: np.ndarray, goal: np.ndarray, t: float, duration: float, omega: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The LIPM (9) brought to rest at ``goal`` from the CoM ``start`` moving at ``velocity``: its
    CoM position, velocity and acceleration at time ``t`` (2, each).

    The capture point (14) moves from where it starts, ``xi_0 = start + velocity / omega``, to ``goal``
    along a quintic with zero rate and curvature at both ends, ``xi(t) = goal + (xi_0 - goal) sigma(t /
    duration)``, ``sigma(s) = 1 - 10 s^3 + 15 s^4 - 6 s^5``, and rests there after ``duration``.  The
    CoM follows the capture point, ``c' = omega (xi - c)``, from ``start``: ``c = c_p + (start -
    c_p(0)) exp(-omega t)`` with ``c_p = sum_k (-1 / omega)^k xi^(k)`` (exact for a polynomial), so
    the CoP it needs, ``p = xi - xi' / omega``, starts at ``xi_0`` (capture, no jump) and never leaves
    the segment from ``xi_0`` to ``goal`` by more than ``1.875 |xi_0 - goal| / (omega duration)``: a
    robot arriving with its CoM moving is caught where it can be, then moved between the feet.
    ``duration = 0`` moves the capture point to ``goal`` at once."""
    start, velocity, goal = (np.asarray(v, dtype=float) for v in (start, velocity, goal))
    delta = start + velocity / omega - goal  # xi_0 - goal
    if duration > 0.0:
        c_p, c_p_rate, c_p_curvature = _settle_shape(duration, omega)
        tau = min(max(t, 0.0), duration)
        shape = (c_p(tau), c_p_rate(tau), c_p_curvature(tau))
        decay, late, c_p_start = math.exp(-omega * tau), max(t - duration, 0.0), c_p(0.0)
    else:
        shape, decay, late, c_p_start = (0.0, 0.0, 0.0), 1.0, max(t, 0.0), 0.0
    # The CoM's offset from the goal: delta * c_p(t) plus the homogeneous part, which starts at the
    # CoM's own offset less delta * c_p(0); after the end (c_p = 0 there), an exponential approach.
    homogeneous = (start - goal - delta * c_p_start) * decay
    offset = delta * shape[0] + homogeneous
    rate = delta * shape[1] - omega * homogeneous
    curvature = delta * shape[2] + omega**2 * homogeneous
    if late > 0.0:  # at rest on the capture point: c - goal decays as exp(-omega t)
        fade = math.exp(-omega * late)
        offset, rate, curvature = offset * fade, -omega * offset * fade, omega**2 * offset * fade
    return goal + offset, rate, curvature


@functools.lru_cache(maxsize=8)
def _settle_shape(
    duration: float, omega: float
) -> tuple[np.polynomial.Polynomial, np.polynomial.Polynomial, np.polynomial.Polynomial]:
    """``c_p`` of :func:`settle_path` and its first two derivatives, polynomials in t [s]: they depend
    on the settle's duration and omega only, and the settle asks for them at every tick."""
    # sigma as a polynomial in t: its coefficients in s = t / duration, rescaled
    sigma = np.polynomial.Polynomial([1.0, 0.0, 0.0, -10.0, 15.0, -6.0])
    sigma = sigma(np.polynomial.Polynomial([0.0, 1.0 / duration]))
    c_p = sum(((-1.0 / omega) ** k) * sigma.deriv(k) for k in range(1, 6)) + sigma
    return c_p, c_p.deriv(), c_p.deriv(2)


def stabilized_targets(targets: IKTargets, stabilized: StabilizerOutput) -> IKTargets:
    """The IK targets moved by the stabilizer's offsets: the CoM target, and the soles the IK holds on
    the ground (their height difference in double support, their roll and pitch about their own axes);
    a swing foot is left as the swing trajectory has it."""
    com = targets.com + _horizontal(stabilized.com_offset)
    feet = [targets.left_foot, targets.right_foot]
    contacts = (targets.left_contact, targets.right_contact)
    for i, (held, tilt) in enumerate(zip(contacts, stabilized.foot_tilts, strict=True)):
        if not held:
            continue
        pose = feet[i].copy()
        if all(contacts):
            pose.translation[2] += stabilized.foot_heights[i]
        if tilt[0] != 0.0 or tilt[1] != 0.0:
            pose.rotation = pose.rotation @ pin.rpy.rpyToMatrix(float(tilt[0]), float(tilt[1]), 0.0)
        feet[i] = pose
    moved = copy.copy(targets)  # a shallow copy: every field but these three is shared, as replace would
    moved.com, moved.left_foot, moved.right_foot = com, feet[0], feet[1]
    return moved


@dataclass
class VelocityIntegral:
    """Leaky, saturated integral of the CoM velocity error (2,) [m], and the correction it adds to the
    MPC's velocity reference.

    ``integral <- clip(exp(-dt / leak) integral + dt error, +-limit / gain)``; ``correction = gain *
    integral``.  Saturating the state, not only the output, is the anti-windup: when a command cannot be
    reached, the integral stops at the bound and the correction leaves it as soon as the error changes
    sign.  The leak forgets a stale correction after a command change.

    Attributes:
        gain: [1/s] (0 disables the correction).
        limit: bound on each component of the correction [m/s].
        leak: time constant of the leak [s] (``inf``: none).
        integral: the state [m].
    """

    gain: float
    limit: float
    leak: float = math.inf
    integral: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def update(self, error: np.ndarray, dt: float) -> None:
        """Integrate ``error`` [m/s] over ``dt`` [s]."""
        bound = self.limit / self.gain if self.gain > 0.0 else math.inf
        decay = math.exp(-dt / self.leak)
        self.integral = np.clip(decay * self.integral + dt * np.asarray(error), -bound, bound)

    def correction(self) -> np.ndarray:
        """The velocity correction [m/s]."""
        return np.clip(self.gain * self.integral, -self.limit, self.limit)


@dataclass(frozen=True)
class SettleStart:
    """Where the robot began standing after a stop: time [s], CoM (2,), CoM velocity (2,), goal (2,)."""

    time: float
    com: np.ndarray
    com_velocity: np.ndarray
    goal: np.ndarray


@dataclass(frozen=True)
class TrackingReference:
    """What the tracker sends to the IK this tick, and the references it came from (MPC world).

    Attributes:
        targets: the IK targets (IK world).
        com: CoM reference (3,).
        cop: CoP (9) of the reference state (2,).
        state: the reference state (6,), layout (16), at the end of this tick.
    """

    targets: IKTargets
    com: np.ndarray
    cop: np.ndarray
    state: np.ndarray


class Tracker:
    """Turns the current plan into IK targets at every control tick (see the module docstring)."""

    def __init__(
        self,
        config: WalkingConfig,
        settings: WalkSettings,
        left: np.ndarray,
        right: np.ndarray,
        envelope: CommandEnvelope | None = None,
        *,
        sole_center_x: float,
        double_support: float,
    ):
        self.config = config
        self.settings = settings
        #: Where the sole box centre lies ahead of the sole frame [m] (the spec's ``sole.center_x``).
        self.sole_center_x = sole_center_x
        #: Both feet on the ground at each end of a step [s] (``WalkSettings.double_support_time``).
        self.double_support = double_support
        self.ik_dt = 1.0 / settings.ik_rate
        #: Sole centres in the IK's world, where the stance feet are held.
        self.ik_feet = {Side.LEFT: np.array(left, dtype=float), Side.RIGHT: np.array(right, dtype=float)}
        #: The yaws [rad] the feet are held at (IK world).
        self.foot_yaws = {Side.LEFT: 0.0, Side.RIGHT: 0.0}
        #: The MPC's world into the IK's, re-anchored at the support sole at every foot switch.
        self.world = WorldMap()
        #: The yaw misalignment of the worlds [rad], IK minus MuJoCo: what the stance feet slipped.
        self._misalignment = 0.0
        #: The measured yaw of each sole when it last landed (None before its first landing).
        self._landed_yaw: dict[Side, float | None] = {Side.LEFT: None, Side.RIGHT: None}
        #: Measured CoM minus the IK model's CoM at the last MPC sample (servo lag and compliance).
        self.lag = np.zeros(2)
        #: The CoM offset estimate [m] (MPC world): the IK's model CoM is sent this far from the plan's.
        self.com_offset = np.zeros(2)
        self.velocity_integral = VelocityIntegral(
            settings.velocity_integral_gain, settings.max_velocity_correction, settings.velocity_integral_leak
        )
        self.settle: SettleStart | None = None
        #: The velocity reference (command + integral) is kept inside its border.
        self.envelope = envelope
        self._tick_dynamics: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._held_poses: dict[Side, tuple[tuple[float, float, float], pin.SE3]] = {}

    # ------------------------------------------------------------------------- at an MPC sample
    def weight_shift_targets(self, tick: int, com_start: np.ndarray) -> IKTargets:
        """IK targets of tick ``tick`` of the initial weight shift: the CoM goes from ``com_start`` to
        rest over the right (first support) sole, at the LIPM height, along a minimum-jerk path."""
        left, right = self.ik_feet[Side.LEFT], self.ik_feet[Side.RIGHT]
        goal = np.r_[right + WEIGHT_SHIFT_FRACTION * (left - right), self.config.robot.com_height]
        n_ticks = round(self.settings.weight_shift * self.settings.ik_rate)
        blend, _ = minimum_jerk(min(1.0, (tick + 1) / (WEIGHT_SHIFT_MOTION * n_ticks)))
        return IKTargets(
            com_start + blend * (goal - com_start), self._held_pose(Side.LEFT), self._held_pose(Side.RIGHT)
        )

    def reanchor(
        self,
        ik_left: np.ndarray,
        ik_right: np.ndarray,
        support: Side,
        measured: np.ndarray,
        support_yaw: float = 0.0,
        measured_yaws: tuple[float, float] | None = None,
    ) -> None:
        """After a foot switch: the IK holds its feet where its model has them (the new support foot at
        the yaw it was sent to land at: its planned yaw ``support_yaw`` in the IK's world), and the map
        between the worlds is re-measured at the new support sole (``measured``, MPC world), turned by
        the yaw misalignment of the worlds (``measured_yaws``, the measured yaws of the left and right
        soles; None: a map without rotation).

        The misalignment is what the stance feet slipped: the IK holds a stance foot still, so the turn
        of its measured yaw from its landing to the next switch turns MuJoCo's world against the IK's
        (a turning Talos: about 3 mrad per step, always the same way).  A landing's own twist is not
        in it: sent to a yaw, a G1 sole lands a few mrad off it every step, and counting that as a
        misalignment would wind the map up by that at every step.  The map turns by the mean of the
        misalignment at this switch and the one before: walking straight at 0.45 m/s, Talos's stance
        foot swings +-17 mrad in yaw, one way on a left step and the other on a right one, which a map
        turned a step late would double."""
        self.ik_feet = {Side.LEFT: ik_left, Side.RIGHT: ik_right}
        self.foot_yaws[support] = float(support_yaw) + self.world.yaw
        yaw = 0.0
        if measured_yaws is not None:
            measured_yaw = {Side.LEFT: measured_yaws[0], Side.RIGHT: measured_yaws[1]}
            stance = support.other
            landed = self._landed_yaw[stance]
            before = self._misalignment
            if landed is not None:  # yaws in (-pi, pi]: their difference mod 2 pi
                self._misalignment = before - _angle(measured_yaw[stance] - landed)
            self._landed_yaw[support] = measured_yaw[support]
            yaw = 0.5 * (self._misalignment + before)
        ik = self.ik_feet[support].tolist()
        self.world = WorldMap((float(measured[0]), float(measured[1])), (ik[0], ik[1]), yaw)

    def start_settling(self, t: float, measurement: Measurement) -> None:
        """The robot stands on its last support foot from ``t`` on: settle between both feet."""
        goal = (measurement.left_sole + measurement.right_sole) / 2
        self.settle = SettleStart(t, measurement.com[:2].copy(), measurement.com_velocity[:2].copy(), goal)

    def update_lag(self, measured_com: np.ndarray, ik_com: np.ndarray) -> None:
        """Re-measure the servo lag from the measured CoM (corrected by :attr:`com_offset`) and the IK
        model's CoM (3,)."""
        ik = np.array(self.world.to_mpc(float(ik_com[0]), float(ik_com[1])))
        self.lag = measured_com[:2] - self.com_offset - ik

    def velocity_reference(
        self, command: np.ndarray, measured_velocity: np.ndarray, stopping: bool, yaw: float = 0.0
    ) -> np.ndarray:
        """The MPC's velocity reference (2,): the command plus the integral correction (the command
        alone once a stop is commanded, when the integral is frozen); both in the frame of the support
        foot, whose world yaw is ``yaw`` [rad] (the measured velocity is world)."""
        velocity = measured_velocity[:2]
        if yaw != 0.0:
            c, s = math.cos(yaw), math.sin(yaw)
            velocity = np.array([c * velocity[0] + s * velocity[1], -s * velocity[0] + c * velocity[1]])
        if self.settings.feedback and not stopping:
            self.velocity_integral.update(command - velocity, self.config.mpc.sampling_time)
        if stopping:
            return command
        reference = command + self.velocity_integral.correction()
        if self.envelope is not None:
            reference, _ = self.envelope.saturate(reference, fraction=1.0)
        return reference

    # ---------------------------------------------------------------------------- at every tick
    def _held_pose(self, side: Side) -> pin.SE3:
        """A copy of :func:`sole_pose` of the foot held at ``ik_feet[side]``, ``foot_yaws[side]``, which
        is built again only when these change (at a foot switch)."""
        centre, yaw = self.ik_feet[side], self.foot_yaws[side]
        key = (float(centre[0]), float(centre[1]), yaw)
        held = self._held_poses.get(side)
        if held is None or held[0] != key:
            held = self._held_poses[side] = (key, sole_pose(centre, self.sole_center_x, yaw=yaw))
        return held[1].copy()

    def _dynamics(self, sub: int) -> tuple[np.ndarray, np.ndarray]:
        """The two-axis ``(A, B)`` of (15) over ``tau = (sub + 1) ik_dt + com_lead``, from the last MPC
        sample to the end of tick ``sub``: computed once per ``sub`` (the same few every sample)."""
        cached = self._tick_dynamics.get(sub)
        if cached is None:
            A_tau, B_tau = axis_dynamics((sub + 1) * self.ik_dt + self.settings.com_lead)
            cached = self._tick_dynamics[sub] = (two_axis(A_tau), two_axis(B_tau))
        return cached

    def reference(
        self, t: float, sub: int, plan: MPCPlan, x_plan: np.ndarray, gait: GaitState
    ) -> TrackingReference:
        """IK targets ``sub + 1`` IK steps after the last MPC sample (made at ``t - sub * ik_dt`` from
        ``x_plan``), and the CoM and CoP references."""
        tau = (sub + 1) * self.ik_dt
        A_tau, B_tau = self._dynamics(sub)
        x_ref = A_tau @ x_plan + B_tau @ plan.jerk
        com_ref = np.array([x_ref[0], x_ref[3], self.config.robot.com_height])
        # The MPC plans from the measured CoM; the IK moves its own model by the planned increments (it
        # starts each sample where it is, not where the lagging robot is), hence the lag is subtracted.
        lag_weight = self.settings.lag_compensation
        poses = {side: self._held_pose(side) for side in (Side.LEFT, Side.RIGHT)}
        contact = {Side.LEFT: True, Side.RIGHT: True}
        velocity: dict[Side, np.ndarray | None] = {Side.LEFT: None, Side.RIGHT: None}
        if gait.standing and self.settle is not None:
            elapsed = t + self.ik_dt - self.settle.time
            position, rate, curvature = settle_path(
                self.settle.com,
                self.settle.com_velocity,
                self.settle.goal,
                elapsed,
                self.settings.settle,
                self.config.robot.omega,
            )
            com_ref[:2] = x_ref[[0, 3]] = position
            x_ref[[1, 4]], x_ref[[2, 5]] = rate, curvature
            # The settle path starts at the measured CoM and velocity: the servo lag is in it already,
            # and anticipating it again pushes the CoM on the way it was going (on G1's 6 cm sole,
            # off the last foot's outer edge after a stop).
            lag_weight = 0.0
        elif len(plan.footsteps):
            self._swing(
                gait, gait.phase.sample * self.config.mpc.sampling_time + tau, plan, poses, contact, velocity
            )
        # The IK's CoM target (the reference less the lag, in the IK's world), its velocity and the plan's
        # CoP (9) element by element in Python floats.
        x, (cx, cy, cz) = x_ref.tolist(), com_ref.tolist()
        lag_x, lag_y = self.lag.tolist()
        offset_x, offset_y = self.com_offset.tolist()
        ik_x, ik_y = self.world.to_ik(cx - lag_weight * lag_x - offset_x, cy - lag_weight * lag_y - offset_y)
        vx, vy = self.world.turn_to_ik(x[1], x[4])
        omega2 = self.config.robot.omega**2
        targets = IKTargets(
            com=np.array([ik_x, ik_y, cz]),
            left_foot=poses[Side.LEFT],
            right_foot=poses[Side.RIGHT],
            left_contact=contact[Side.LEFT],
            right_contact=contact[Side.RIGHT],
            com_velocity=np.array([vx, vy, 0.0]),
            left_foot_velocity=velocity[Side.LEFT],
            right_foot_velocity=velocity[Side.RIGHT],
        )
        cop_ref = np.array([x[0] - x[2] / omega2, x[3] - x[5] / omega2])
        return TrackingReference(targets, com_ref, cop_ref, x_ref)

    def _swing(
        self,
        gait: GaitState,
        t_step: float,
        plan: MPCPlan,
        poses: dict[Side, pin.SE3],
        contact: dict[Side, bool],
        velocity: dict[Side, np.ndarray | None],
    ) -> None:
        """Swing-foot pose, velocity and contact at ``t_step`` into the step (IK world), in place."""
        swing = gait.phase.support.other
        t_s, ds = self.config.mpc.step_duration, self.double_support
        target = np.array(self.world.to_ik(*plan.footsteps[0].tolist()))
        target_yaw = (float(plan.footstep_yaws[0]) if len(plan.footstep_yaws) else 0.0) + self.world.yaw
        if ds < t_step < t_s - ds:
            contact[swing] = False
            sample = swing_foot_trajectory(
                (*self.ik_feet[swing], self.foot_yaws[swing]),  # where the swing foot lifted off
                (*target, target_yaw),
                t_step - ds,
                t_s - 2 * ds,
                self.settings.swing_height,
            )
            poses[swing] = sample.pose
            center_x = self.sole_center_x
            if sample.pose.rotation[1, 0] == 0.0:  # not turned: the frame is center_x behind along x
                poses[swing].translation[0] -= center_x
            else:
                poses[swing].translation[:2] -= center_x * sample.pose.rotation[:2, 0]
            velocity[swing] = sample.velocity
        elif t_step >= t_s - ds:
            poses[swing] = sole_pose(target, self.sole_center_x, yaw=target_yaw)
