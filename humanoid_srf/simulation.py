"""Receding-horizon walking on the LIPM alone (no robot): the MPC closes the loop on its own model (15).

Useful to check the planner (tests, benchmarks) before it drives a humanoid.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_srf.envelope import command_envelope
from humanoid_srf.gait import GaitState, advance_gait, initial_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import MPCPlan, WalkingMPC
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Side
from humanoid_srf.tolerances import TIME_TOL


@dataclass(frozen=True)
class VelocityCommand:
    """From ``time`` on, walk at CoM velocity ``(vx, vy)``; ``stop=True`` commands a stop instead."""

    time: float
    vx: float = 0.0
    vy: float = 0.0
    stop: bool = False


def command_at(commands: Sequence[VelocityCommand], t: float) -> VelocityCommand:
    """The command in force at time ``t`` (the last one whose time has come)."""
    active = [c for c in commands if c.time <= t + TIME_TOL]
    return max(active, key=lambda c: c.time) if active else VelocityCommand(0.0)


@dataclass(frozen=True)
class LIPMSample:
    """One sampling instant of the closed loop: the state, the gait and the plan made there."""

    time: float
    x: np.ndarray
    gait: GaitState
    plan: MPCPlan


def standing_state(gait: GaitState) -> np.ndarray:
    """CoM at rest above the support foot (a state that can stay put forever)."""
    x = np.zeros(6)
    x[[0, 3]] = gait.support_foot
    return x


def simulate_lipm(
    config: WalkingConfig,
    commands: Sequence[VelocityCommand],
    duration: float,
    x0: np.ndarray | None = None,
    support: Side = Side.RIGHT,
    lateral_step_gain: float = 1.0,
) -> list[LIPMSample]:
    """Walk for ``duration`` seconds following ``commands``.

    Starts from the feet side by side (:func:`~humanoid_srf.gait.initial_gait`) with the CoM at rest
    above the first support foot unless ``x0`` is given; ``lateral_step_gain`` is the MPC's
    (:class:`~humanoid_srf.mpc.WalkingMPC`).  Raises
    :class:`~humanoid_srf.mpc.InfeasibleMPCError` if the MPC becomes infeasible.
    """
    T = config.mpc.sampling_time
    A0, B0 = axis_dynamics(T)
    A, B = two_axis(A0), two_axis(B0)
    mpc = WalkingMPC(config, lateral_step_gain=lateral_step_gain)
    gait = initial_gait(config, support)
    x = standing_state(gait) if x0 is None else np.asarray(x0, dtype=float)
    samples: list[LIPMSample] = []
    for i in range(round(duration / T)):
        t = i * T
        command = command_at(commands, t)
        velocity = np.zeros(2) if command.stop else np.array([command.vx, command.vy])
        plan = mpc.plan(x, gait.support_foot, gait.phase, velocity, mpc.nominal_separation(velocity[1]))
        samples.append(LIPMSample(t, x, gait, plan))
        x = A @ x + B @ plan.jerk
        gait = advance_gait(gait, plan, config, walking=not command.stop)
    return samples


#: The two lateral step gains :func:`lateral_step_gain` walks the LIPM with.
PROBE_GAINS = (1.0, 1.5)
#: Length of a probe walk [s], and the time [s] from which its steady lateral velocity is fitted.
PROBE_DURATION, PROBE_SETTLE = 10.0, 4.0


def lateral_walking_ratio(config: WalkingConfig, velocity: float, gain: float) -> float:
    """The steady lateral CoM velocity of the LIPM closed loop commanded ``(0, velocity)`` [m/s], with
    the lateral step gain ``gain``, over ``velocity`` (1: it walks its command); the slope of a
    least-squares line through the CoM's lateral position from :data:`PROBE_SETTLE` on."""
    command = [VelocityCommand(0.0, 0.0, velocity)]
    samples = simulate_lipm(config, command, PROBE_DURATION, lateral_step_gain=gain)
    t = np.array([s.time for s in samples])
    y = np.array([s.x[3] for s in samples])
    steady = t >= PROBE_SETTLE
    return float(np.polyfit(t[steady], y[steady], 1)[0]) / velocity


def lateral_step_gain(config: WalkingConfig) -> float:
    """:func:`calibrated_lateral_step_gain`, cached per (hashable) configuration: the walk, a campaign's
    cases and the tests asking again get it at once."""
    try:
        hash(config)
    except TypeError:
        return calibrated_lateral_step_gain(config)
    return _cached_lateral_step_gain(config)


@functools.lru_cache(maxsize=16)
def _cached_lateral_step_gain(config: WalkingConfig) -> float:
    return calibrated_lateral_step_gain(config)


def calibrated_lateral_step_gain(config: WalkingConfig) -> float:
    """The lateral step gain ``k`` [-] with which the LIPM closed loop walks the largest lateral
    command the walk applies (the envelope's border times its walk fraction, where every larger
    sideways command saturates).

    The cost's CoP term pulls a sideways step in (a wide step asks for a larger CoM sway), so with the
    nominal step of the command (``k = 1``) the MPC walks sideways at a fraction of it (``talos``: 0.78
    at 0.162 m/s).  Near that command the ratio walked is affine in ``k`` until S caps the wide step: two
    probe walks (:data:`PROBE_GAINS`) give the line, and ``k`` is where it reaches 1 (``talos``:
    1.56, which walks 0.98 of it).  Below the border the ratio differs (``talos`` with 1.56: 1.05 at
    0.15 m/s, 1.03 at 0.1, 0.92 at 0.06, 0.55 at 0.02), where the walk's velocity integral has room to
    make it up; the border is where it has none.  About 0.4 s of QPs (:func:`lateral_step_gain` caches
    it).  Returns 1 when the step pull does not move the lateral velocity (a ratio change below 1e-3:
    ``hrp2``, footstep weight 1e-3).
    """
    envelope = command_envelope(config)
    velocity = envelope.walk_fraction * envelope.radius(np.array([0.0, 1.0]))
    low, high = PROBE_GAINS
    r_low, r_high = (lateral_walking_ratio(config, velocity, k) for k in PROBE_GAINS)
    if r_high - r_low < 1e-3:
        return 1.0
    return low + (1.0 - r_low) * (high - low) / (r_high - r_low)
