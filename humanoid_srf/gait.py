"""Gait bookkeeping shared by the LIPM simulation and the robot walking loop.

The MPC's schedule decides *when* the support foot switches (:func:`~humanoid_srf.schedule.next_phase`);
the MPC's solution decides *where* the new support foot lands (its first predicted footstep).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from humanoid_srf.mpc import MPCPlan
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Phase, Side, is_switch, next_phase


@dataclass(frozen=True)
class GaitState:
    """Where the feet are and where the gait is.

    Attributes:
        phase: the schedule phase (sample in step, support side, steps in use).
        support_foot: position (2,) of the current support foot.
        walking: False once a stop has been commanded: no new step enters the horizon.
        support_yaw: world yaw of the current support foot [rad] (the planned one: the MPC's frame).
    """

    phase: Phase
    support_foot: np.ndarray
    walking: bool = True
    support_yaw: float = 0.0

    @property
    def standing(self) -> bool:
        return self.phase.steps == 0


def initial_gait(
    config: WalkingConfig, support: Side = Side.RIGHT, origin: np.ndarray | None = None
) -> GaitState:
    """Both feet side by side at ``feet_separation`` around ``origin``; the first step starts now."""
    origin = np.zeros(2) if origin is None else np.asarray(origin, dtype=float)
    half = config.robot.feet_separation / 2
    support_foot = origin + np.array([0.0, support.sign * half])
    return GaitState(phase=Phase(0, support, config.mpc.steps), support_foot=support_foot)


def advance_gait(gait: GaitState, plan: MPCPlan, config: WalkingConfig, walking: bool) -> GaitState:
    """The gait one sample later, after ``plan`` was applied; at a switch the swing foot lands on the
    plan's first footstep, turned by its planned yaw.  ``walking=False`` commands a stop (no new step
    enters the horizon)."""
    following = next_phase(gait.phase, config.mpc, walking)
    if not is_switch(gait.phase, following):
        return replace(gait, phase=following, walking=walking)
    yaw = float(plan.footstep_yaws[0]) if len(plan.footstep_yaws) else gait.support_yaw
    return GaitState(
        phase=following, support_foot=np.array(plan.footsteps[0]), walking=walking, support_yaw=yaw
    )
