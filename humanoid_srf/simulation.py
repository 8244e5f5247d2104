"""Receding-horizon walking on the LIPM alone (no robot): the MPC closes the loop on its own model (15).

Useful to check the planner (tests, benchmarks) before it drives a humanoid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_srf.gait import GaitState, advance_gait, initial_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import MPCPlan, WalkingMPC
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Side


@dataclass(frozen=True)
class VelocityCommand:
    """From ``time`` on, walk at CoM velocity ``(vx, vy)``; ``stop=True`` commands a stop instead."""

    time: float
    vx: float = 0.0
    vy: float = 0.0
    stop: bool = False


def command_at(commands: Sequence[VelocityCommand], t: float) -> VelocityCommand:
    """The command in force at time ``t`` (the last one whose time has come)."""
    active = [c for c in commands if c.time <= t + 1e-9]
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
) -> list[LIPMSample]:
    """Walk for ``duration`` seconds following ``commands``.

    Starts from the feet side by side (:func:`~humanoid_srf.gait.initial_gait`) with the CoM at rest
    above the first support foot unless ``x0`` is given.  Raises
    :class:`~humanoid_srf.mpc.InfeasibleMPCError` if the MPC becomes infeasible.
    """
    T = config.mpc.sampling_time
    A0, B0 = axis_dynamics(T)
    A, B = two_axis(A0), two_axis(B0)
    mpc = WalkingMPC(config)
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
