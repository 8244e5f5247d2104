"""Gravity compensation through the position servos: the static torques, the weight shares, and the
sag they take out of the simulated Talos."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from humanoid_srf.params import builtin_spec, talos
from humanoid_srf.params.spec import check_walkable
from humanoid_srf.robot.gravity import GravityCompensation, static_joint_torques
from humanoid_srf.robot.ik import IKTargets
from humanoid_srf.robot.model import load_robot_model
from humanoid_srf.walking.plant import RobotPlant


@pytest.fixture(scope="module")
def robot():  # type: ignore[no-untyped-def]
    return load_robot_model(builtin_spec("talos"))


def _standing_targets(robot, q: np.ndarray, left: bool = True, right: bool = True) -> IKTargets:  # type: ignore[no-untyped-def]
    return IKTargets(
        robot.com(q),
        robot.frame_pose(q, robot.left_sole_id),
        robot.frame_pose(q, robot.right_sole_id),
        left_contact=left,
        right_contact=right,
    )


@pytest.mark.parametrize("sides", [("left",), ("right",), ("left", "right")])
def test_the_static_torques_hold_the_floating_base_on_the_soles(robot, sides: tuple[str, ...]) -> None:  # type: ignore[no-untyped-def]
    """The base rows vanish (the soles carry the weight: their vertical forces sum to m g), and a
    finite difference of the potential energy at fixed soles gives the joint torques: moving joint j
    by ``eps`` while the base moves to keep the soles still does the work ``tau_j eps``."""
    data = robot.model.createData()
    soles = tuple(robot.sole_id(side) for side in sides)
    q = robot.q_ref
    tau = static_joint_torques(robot, q, soles, data)
    np.testing.assert_allclose(tau[:6], 0.0, atol=1e-8)
    gravity = pin.computeGeneralizedGravity(robot.model, robot.model.createData(), q)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    jacobians = [pin.computeFrameJacobian(robot.model, data, q, sole, frame) for sole in soles]
    stacked = np.vstack(jacobians)
    wrenches = np.linalg.lstsq(stacked[:, :6].T, gravity[:6], rcond=None)[0]
    weight = robot.mass * np.linalg.norm(robot.model.gravity.linear)
    assert wrenches[2::6].sum() == pytest.approx(weight, rel=1e-9)
    # On one sole: the joint torque of a leg joint against the energy of a sole-fixed motion.
    if len(soles) == 1:
        j = 6 + robot.joint_names.index(f"leg_{sides[0]}_2_joint")
        motion = np.zeros(robot.model.nv)
        motion[j] = 1.0
        base = np.linalg.solve(jacobians[0][:, :6], -jacobians[0][:, j])  # the sole stays still
        motion[:6] = base
        eps = 1e-6
        energy = [
            -robot.mass
            * robot.model.gravity.linear
            @ robot.com(pin.integrate(robot.model, q, s * eps * motion))
            for s in (1.0, -1.0)
        ]
        assert (energy[0] - energy[1]) / (2 * eps) == pytest.approx(tau[j], rel=1e-4, abs=1e-3)


@pytest.mark.parametrize("share", [-0.1, 1.5, float("nan"), True, "0.5"])
def test_a_share_outside_0_1_is_refused(robot, share: object, walk_tuning_refused) -> None:  # type: ignore[no-untyped-def]
    """By the settings and by the robot spec, naming the field."""
    walk_tuning_refused("gravity_compensation", share)
    if isinstance(share, float):
        with pytest.raises(ValueError, match="share"):
            GravityCompensation(robot, np.full(robot.model.nv, 1e4), share)


def test_no_share_sends_the_ik_configuration_unchanged(robot) -> None:  # type: ignore[no-untyped-def]
    compensation = GravityCompensation(robot, np.full(robot.model.nv, 1e4), 0.0)
    q = robot.q_ref
    assert compensation.targets(q, _standing_targets(robot, q)) is q


def _sag(share: float) -> float:
    """The largest joint of Talos's legs off its target [rad] after 0.5 s standing at ``q_ref``."""
    plant = RobotPlant.load(check_walkable(talos()), 0.01)
    robot = plant.robot
    compensation = GravityCompensation(robot, plant.servo_stiffness, share)
    target = compensation.targets(robot.q_ref, _standing_targets(robot, robot.q_ref))
    for _ in range(50):
        plant.actuate(target, target)
    q, _ = plant.sensors.configuration(plant.mj_data)
    legs = [7 + k for k, name in enumerate(robot.joint_names) if name.startswith("leg_")]
    return float(np.abs(q[legs] - robot.q_ref[legs]).max())


def test_compensated_servos_hold_the_legs_where_the_ik_sends_them() -> None:
    """Standing on both feet, the legs of the simulated Talos sag under its weight; with the static
    torques sent through the servos they stay a fraction of that from their targets."""
    sag, compensated = _sag(0.0), _sag(1.0)
    assert sag > 1e-3
    assert compensated < 0.2 * sag
