"""What the walking loop measures in MuJoCo: the CoP of the floor contact forces (``Sensors.contacts``).

Checked against statics worked out by hand (standing still: the CoP is under the CoM and carries the
weight; pushed by a known horizontal force: the CoP shifts by the force's moment over the weight),
against MuJoCo's own accumulation of the contact wrenches (``cfrc_ext``), and for which sole touches.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from humanoid_srf.params import builtin_spec
from humanoid_srf.robot.mjcf import SOLE_BOX_GEOMS, load_mujoco_model
from humanoid_srf.robot.model import JointMap, load_robot_model
from humanoid_srf.walking.geometry import outside_distance, sole_rectangle, support_polygon
from humanoid_srf.walking.sensing import Sensors

TALOS = builtin_spec("talos")
SOLE_HALF_LENGTH, SOLE_HALF_WIDTH = TALOS.sole.half_size

SETTLE_STEPS = 1000  # 2 s of physics at 2 ms


@pytest.fixture(scope="module")
def rig():
    """The robot as ``walking.loop._load_robot`` builds it: Pinocchio model, MJCF, joint map, sensors."""
    robot = load_robot_model(TALOS)
    mj_model = load_mujoco_model(TALOS)
    joint_map = JointMap.from_models(robot, mj_model)
    return robot, mj_model, joint_map, Sensors(robot, joint_map, mj_model)


def _weight(mj_model: mujoco.MjModel) -> float:
    return float(mj_model.body_mass.sum() * -mj_model.opt.gravity[2])


def _keyframe(rig) -> mujoco.MjData:
    robot, mj_model, joint_map, _ = rig
    data = mujoco.MjData(mj_model)
    mujoco.mj_resetDataKeyframe(mj_model, data, mj_model.key("half_sitting").id)
    # The servos hold the keyframe posture (``ctrl`` is in actuator order, mapped by joint name).
    data.ctrl[:] = joint_map.pin_q_to_ctrl(robot.q_ref)
    mujoco.mj_forward(mj_model, data)
    return data


def _settle(rig, push: np.ndarray | None = None) -> mujoco.MjData:
    _, mj_model, _, _ = rig
    data = _keyframe(rig)
    if push is not None:  # a constant horizontal force at the CoM of the base
        data.xfrc_applied[mj_model.body("base_link").id, :3] = [push[0], push[1], 0.0]
    for _ in range(SETTLE_STEPS):
        mujoco.mj_step(mj_model, data)
    return data


def _cop_from_contact_wrench(mj_model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, float]:
    """CoP on the floor plane z = 0 and normal force, from MuJoCo's per-body external wrenches."""
    mujoco.mj_rnePostConstraint(mj_model, data)
    force, torque = np.zeros(3), np.zeros(3)  # total contact wrench about the world origin
    for body in range(1, mj_model.nbody):
        wrench = data.cfrc_ext[body]  # (torque, force) about subtree_com of the body's root
        reference = data.subtree_com[mj_model.body_rootid[body]]
        force += wrench[3:]
        torque += wrench[:3] + np.cross(reference, wrench[3:])
    # The wrench about p = (p_x, p_y, 0) has no horizontal torque: tau_x = p_y f_z, tau_y = -p_x f_z.
    return np.array([-torque[1], torque[0]]) / force[2], float(force[2])


def test_standing_still_the_cop_is_under_the_com_and_carries_the_weight(rig):
    _, mj_model, _, sensors = rig
    data = _settle(rig)
    com, com_velocity = sensors.com(data)
    assert np.abs(com_velocity).max() < 5e-3  # settled
    contacts = sensors.contacts(data)
    assert contacts.left and contacts.right and contacts.other_geoms == ()
    assert contacts.normal_force == pytest.approx(_weight(mj_model), rel=0.01)
    np.testing.assert_allclose(contacts.cop, com[:2], atol=3e-3)
    # Independent reduction of the same contact forces.
    cop, normal = _cop_from_contact_wrench(mj_model, data)
    np.testing.assert_allclose(contacts.cop, cop, atol=1e-5)
    assert contacts.normal_force == pytest.approx(normal, rel=1e-6)
    left, right = sensors.sole_centres(data)
    polygon = support_polygon([left, right], SOLE_HALF_LENGTH, SOLE_HALF_WIDTH)
    assert outside_distance(contacts.cop, polygon) == 0.0


@pytest.mark.parametrize("push", [(40.0, 0.0), (0.0, 30.0), (-30.0, -20.0)])
def test_a_known_push_shifts_the_cop_by_its_moment_over_the_weight(rig, push):
    """Statics in the sagittal and frontal planes: with a horizontal force ``f`` at height ``z_f`` the
    floor reaction balances the moments about the CoP, ``m g (c - p) + z_f f = 0``, so
    ``p = c + z_f f / (m g)`` (the tangential reaction acts in the floor plane, it has no moment there)."""
    _, mj_model, _, sensors = rig
    push = np.asarray(push)
    data = _settle(rig, push)
    com, com_velocity = sensors.com(data)
    assert np.abs(com_velocity).max() < 5e-3
    contacts = sensors.contacts(data)
    weight = _weight(mj_model)
    height = data.xipos[mj_model.body("base_link").id][2]
    expected = com[:2] + height * push / weight
    assert np.linalg.norm(expected - com[:2]) > 0.02  # the push moves the CoP by centimetres
    np.testing.assert_allclose(contacts.cop, expected, atol=1e-3)
    assert contacts.normal_force == pytest.approx(weight, rel=0.01)


def test_no_contact_no_cop(rig):
    _, mj_model, _, sensors = rig
    data = _keyframe(rig)
    data.qpos[2] += 0.2  # the whole robot 20 cm above the floor
    mujoco.mj_forward(mj_model, data)
    contacts = sensors.contacts(data)
    assert contacts.cop is None and contacts.normal_force == 0.0
    assert not contacts.left and not contacts.right and contacts.other_geoms == ()


@pytest.mark.parametrize(("roll", "touching"), [(0.03, "right"), (-0.03, "left")])
def test_rolled_robot_touches_with_one_sole_only(rig, roll, touching):
    """Rolled about the x axis (positive roll lifts the left foot), the robot is lowered until the
    lower sole's box sinks 1 mm into the floor: only that sole is reported, and the CoP lies under it."""
    _, mj_model, _, sensors = rig
    data = _keyframe(rig)
    quat = pin.Quaternion(pin.rpy.rpyToMatrix(roll, 0.0, 0.0)) * pin.Quaternion(*data.qpos[3:7])
    data.qpos[3:7] = [quat.w, quat.x, quat.y, quat.z]
    mujoco.mj_forward(mj_model, data)
    box = mj_model.geom(SOLE_BOX_GEOMS[0 if touching == "left" else 1]).id
    half = mj_model.geom_size[box]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = data.geom_xpos[box] + (signs * half) @ data.geom_xmat[box].reshape(3, 3).T
    data.qpos[2] -= corners[:, 2].min() + 1e-3
    mujoco.mj_forward(mj_model, data)
    contacts = sensors.contacts(data)
    assert (contacts.left, contacts.right) == (touching == "left", touching == "right")
    assert contacts.other_geoms == () and contacts.normal_force > 0.0
    centre = data.geom_xpos[box][:2]
    sole = sole_rectangle(centre, SOLE_HALF_LENGTH, SOLE_HALF_WIDTH)
    assert outside_distance(contacts.cop, sole) < 1e-3


def _reference_contacts(sensors: Sensors, mj_model: mujoco.MjModel, data: mujoco.MjData) -> list[np.ndarray]:
    """The per-foot forces and moments summed one ``mj_data.contact[i]`` at a time (the loop the
    vectorised reading replaced)."""
    floor = mj_model.geom("floor").id
    soles = [mj_model.geom(g).id for g in SOLE_BOX_GEOMS]
    forces, moments, wrench = [np.zeros(3), np.zeros(3)], [np.zeros(2), np.zeros(2)], np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        geom = contact.geom2 if contact.geom1 == floor else contact.geom1
        if floor in (contact.geom1, contact.geom2) and geom in soles:
            mujoco.mj_contactForce(mj_model, data, i, wrench)
            world = np.asarray(contact.frame).reshape(3, 3).T @ wrench[:3]
            world[2] = abs(world[2])
            forces[soles.index(geom)] += world
            moments[soles.index(geom)] += world[2] * np.asarray(contact.pos[:2])
    return [*forces, *moments]


@pytest.mark.parametrize("push", [None, (40.0, 0.0), (-30.0, -20.0)])
def test_contact_sums_are_the_per_contact_loop_to_the_last_bit(rig, push):
    _, mj_model, _, sensors = rig
    data = _settle(rig, None if push is None else np.asarray(push))
    contacts = sensors.contacts(data)
    left_force, right_force, left_moment, right_moment = _reference_contacts(sensors, mj_model, data)
    np.testing.assert_array_equal(contacts.left_foot.force, left_force)
    np.testing.assert_array_equal(contacts.right_foot.force, right_force)
    np.testing.assert_array_equal(contacts.left_foot.cop, left_moment / left_force[2])
    np.testing.assert_array_equal(
        contacts.cop, (left_moment + right_moment) / (left_force[2] + right_force[2])
    )
