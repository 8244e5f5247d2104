"""The plain records the walking loop emits (:mod:`humanoid_srf.records`), built from its measurements
and references; the loop hands them to a sink and knows nothing of how they are stored."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from humanoid_srf.lipm import capture_point
from humanoid_srf.mpc import MPCPlan
from humanoid_srf.records import FrameRecord, PlanRecord
from humanoid_srf.walking.estimator import Measurement
from humanoid_srf.walking.plant import RobotPlant
from humanoid_srf.walking.stabilizer import StabilizerOutput

Sink = Callable[[FrameRecord | PlanRecord], None]


def plan_record(t: float, plan: MPCPlan, com_height: float) -> PlanRecord:
    """The plan made at walking time ``t``."""
    return PlanRecord(
        t,
        plan.footsteps,
        plan.states[:, [0, 3]],
        plan.cop,
        plan.support_foot,
        footstep_yaws=plan.footstep_yaws if len(plan.footstep_yaws) == len(plan.footsteps) else None,
        support_yaw=plan.support_yaw,
        com_height=com_height,
    )


def frame_record(
    t: float,
    plant: RobotPlant,
    measurement: Measurement,
    polygon: np.ndarray,
    references: tuple[np.ndarray, np.ndarray, StabilizerOutput | None, np.ndarray | None],
    timings_ms: tuple[float, float],
    omega: float,
) -> FrameRecord:
    """One frame at time ``t``: the bodies of ``plant``, the measurement of this tick and its support
    ``polygon`` (k, 2); ``references`` = (CoM reference (3,), velocity command (2,), the stabilizer's
    output (DCM and ZMP references) or None, the push force (fx, fy) acting now or None); the (MPC, IK)
    wall times [ms]."""
    com_reference, command, stabilized, push_force = references
    com, vcom = measurement.com, measurement.com_velocity
    cop = measurement.contacts.cop
    data = plant.mj_data
    return FrameRecord(
        time=t,
        body_names=plant.body_names,
        body_positions=data.xpos[plant.body_ids],
        body_quats_wxyz=data.xquat[plant.body_ids],
        com=com,
        com_reference=com_reference,
        cop_measured=None if cop is None else np.r_[cop, 0.0],
        capture_point=np.r_[capture_point(com[:2], vcom[:2], omega), 0.0],
        support_polygon=np.c_[polygon, np.zeros(len(polygon))],
        left_foot=np.r_[measurement.left_sole, 0.0],
        right_foot=np.r_[measurement.right_sole, 0.0],
        com_velocity=vcom[:2],
        velocity_command=command,
        cop_bounds=np.c_[polygon.min(axis=0), polygon.max(axis=0)],
        mpc_ms=timings_ms[0],
        ik_ms=timings_ms[1],
        dcm_reference=None if stabilized is None else stabilized.dcm_reference,
        zmp_reference=None if stabilized is None else stabilized.zmp_reference,
        zmp_desired=None if stabilized is None else stabilized.zmp_desired,
        push_force=None if push_force is None else np.r_[push_force[:2], 0.0],
        push_point=None if push_force is None else data.xpos[plant.pushed_body],
        left_foot_yaw=measurement.left_yaw,
        right_foot_yaw=measurement.right_yaw,
    )
