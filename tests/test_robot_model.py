"""Talos models: committed MJCF up to date, Pinocchio/MuJoCo agreement, joint map, standing in MuJoCo."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from humanoid_srf.params import Polygon, builtin_spec, talos_nominal
from humanoid_srf.robot.mjcf import (
    FLOOR_GEOM,
    MESHDIR_PLACEHOLDER,
    SOLE_BOX_GEOMS,
    generate_xml,
    load_mujoco_model,
)
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.robot.paths import ROBOTS_ENV_VAR, RobotDataNotFoundError, robots_dir

TALOS = builtin_spec("talos")
SOLE_HALF_LENGTH, SOLE_HALF_WIDTH = TALOS.sole.half_size
SOLE_CENTER_X = TALOS.sole.center_x


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return load_robot_model(TALOS)


@pytest.fixture(scope="module")
def mj_model() -> mujoco.MjModel:
    return load_mujoco_model(TALOS)


@pytest.fixture(scope="module")
def joint_map(robot: RobotModel, mj_model: mujoco.MjModel) -> JointMap:
    return JointMap.from_models(robot, mj_model)


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_committed_mjcf_is_up_to_date(name: str) -> None:
    spec = builtin_spec(name)
    committed = spec.mjcf_path.read_text()
    assert generate_xml(spec) == committed, "run `python -m humanoid_srf.robot.mjcf` and commit the result"
    assert f'meshdir="{MESHDIR_PLACEHOLDER}"' in committed
    assert str(robots_dir()) not in committed


def test_missing_files_give_clear_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(FileNotFoundError, match="MJCF model not found"):
        load_mujoco_model(dataclasses.replace(TALOS, source=tmp_path / "robot.toml"))
    monkeypatch.setenv(ROBOTS_ENV_VAR, str(tmp_path / "no_robots_here"))
    with pytest.raises(RobotDataNotFoundError, match="no_robots_here"):
        load_mujoco_model(TALOS)


def test_model_structure(robot: RobotModel, mj_model: mujoco.MjModel) -> None:
    assert (robot.nq, robot.nv) == (39, 38)
    assert (mj_model.nq, mj_model.nv, mj_model.nu) == (39, 38, 32)
    assert mj_model.opt.timestep == pytest.approx(0.002)
    assert mj_model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    dof_armature = mj_model.dof_armature[6:]
    np.testing.assert_allclose(dof_armature, 0.1)
    # The SRDF gives rotor parameters (armature 0.1) for all joints but the grippers.
    pm = robot.model
    arm = {n: pm.armature[pm.joints[pm.getJointId(n)].idx_v] for n in robot.joint_names}
    assert all(a == pytest.approx(0.1) for n, a in arm.items() if not n.startswith("gripper"))
    colliding = [
        mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_GEOM, g)
        for g in range(mj_model.ngeom)
        if mj_model.geom_contype[g] or mj_model.geom_conaffinity[g]
    ]
    assert sorted(colliding) == sorted([FLOOR_GEOM, *SOLE_BOX_GEOMS])


def test_sole_box_matches_foot_mesh(mj_model: mujoco.MjModel) -> None:
    """The sole box spans the ankle mesh footprint and its bottom lies in the sole frame plane."""
    gid = mj_model.geom("left_sole_box").id
    np.testing.assert_allclose(mj_model.geom_size[gid], [SOLE_HALF_LENGTH, SOLE_HALF_WIDTH, 0.005])
    np.testing.assert_allclose(mj_model.geom_pos[gid], [SOLE_CENTER_X, 0.0, 0.005])
    body = mj_model.body("leg_left_6_link").id
    verts = []
    for g in np.flatnonzero(mj_model.geom_bodyid == body):
        mesh = mj_model.geom_dataid[g]
        if mj_model.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH or mesh < 0:
            continue
        start, count = mj_model.mesh_vertadr[mesh], mj_model.mesh_vertnum[mesh]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, mj_model.geom_quat[g])
        verts.append(mj_model.mesh_vert[start : start + count] @ rot.reshape(3, 3).T + mj_model.geom_pos[g])
    pts = np.vstack(verts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    assert hi[0] - lo[0] == pytest.approx(2 * SOLE_HALF_LENGTH, abs=1e-3)
    assert hi[1] - lo[1] == pytest.approx(2 * SOLE_HALF_WIDTH, abs=1e-3)
    assert 0.5 * (hi[0] + lo[0]) == pytest.approx(SOLE_CENTER_X, abs=1e-3)
    assert lo[2] == pytest.approx(-0.107, abs=1e-3)  # sole frame is 0.107 m below the ankle


def test_pinocchio_and_mujoco_agree(robot: RobotModel, mj_model: mujoco.MjModel, joint_map: JointMap) -> None:
    data = mujoco.MjData(mj_model)
    pdata = robot.model.createData()
    rng = np.random.default_rng(1234)
    assert robot.mass == pytest.approx(mj_model.body_subtreemass[0], abs=1e-4)
    bodies = {robot.left_sole_id: "left_sole_link", robot.right_sole_id: "right_sole_link"}
    for _ in range(10):
        q = pin.randomConfiguration(robot.model)
        q[:3] = rng.normal(size=3)
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()
        data.qpos[:] = joint_map.pin_to_mujoco_qpos(q)
        mujoco.mj_forward(mj_model, data)
        com = pin.centerOfMass(robot.model, pdata, q)
        pin.updateFramePlacements(robot.model, pdata)
        assert np.linalg.norm(com - data.subtree_com[0]) < 1e-6
        for fid, name in bodies.items():
            bid = mj_model.body(name).id
            assert np.linalg.norm(pdata.oMf[fid].translation - data.xpos[bid]) < 1e-6
            assert np.abs(pdata.oMf[fid].rotation - data.xmat[bid].reshape(3, 3)).max() < 1e-6
        np.testing.assert_allclose(joint_map.mujoco_to_pin_q(data.qpos), q, atol=1e-12)
        v = rng.normal(size=robot.nv)
        data.qvel[:] = joint_map.pin_to_mujoco_qvel(q, v)
        np.testing.assert_allclose(joint_map.mujoco_to_pin_v(data.qpos, data.qvel), v, atol=1e-12)
        # CoM velocity checks the base-frame/world-frame velocity conventions end to end.
        pin.centerOfMass(robot.model, pdata, q, v)
        mujoco.mj_forward(mj_model, data)
        mujoco.mj_subtreeVel(mj_model, data)
        assert np.linalg.norm(pdata.vcom[0] - data.subtree_linvel[0]) < 1e-6


def test_ctrl_maps_by_name(robot: RobotModel, mj_model: mujoco.MjModel, joint_map: JointMap) -> None:
    q = pin.randomConfiguration(robot.model)
    ctrl = joint_map.pin_q_to_ctrl(q)
    for a in range(mj_model.nu):
        jname = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.actuator_trnid[a, 0])
        assert ctrl[a] == q[robot.model.joints[robot.model.getJointId(jname)].idx_q]
    ramp = joint_map.interpolated_ctrl(robot.q_ref, q, 5)
    assert ramp.shape == (5, mj_model.nu)
    np.testing.assert_allclose(ramp[-1], ctrl)


def test_keyframe_is_half_sitting(robot: RobotModel, mj_model: mujoco.MjModel, joint_map: JointMap) -> None:
    key = mj_model.key("half_sitting").id
    np.testing.assert_allclose(mj_model.key_qpos[key], joint_map.pin_to_mujoco_qpos(robot.q_ref), atol=1e-12)
    np.testing.assert_allclose(mj_model.key_ctrl[key], joint_map.pin_q_to_ctrl(robot.q_ref), atol=1e-12)


def test_stands_for_two_seconds(mj_model: mujoco.MjModel) -> None:
    data = mujoco.MjData(mj_model)
    mujoco.mj_resetDataKeyframe(mj_model, data, mj_model.key("half_sitting").id)
    mujoco.mj_forward(mj_model, data)
    z0 = data.qpos[2]
    sole_boxes = {mj_model.geom(n).id for n in SOLE_BOX_GEOMS}
    floor = mj_model.geom(FLOOR_GEOM).id
    heights = []
    for _ in range(int(2.0 / mj_model.opt.timestep)):
        mujoco.mj_step(mj_model, data)
        heights.append(data.qpos[2])
        for c in data.contact[: data.ncon]:
            assert {c.geom1, c.geom2} <= sole_boxes | {floor} and floor in (c.geom1, c.geom2)
    heights = np.asarray(heights)
    assert np.abs(heights - z0).max() < 5e-3
    assert np.abs(heights[-250:] - heights[-1]).max() < 1e-4  # settled
    assert data.ncon >= 8  # both soles flat on the floor (4 corners each)


def test_mpc_sole_is_the_simulated_sole_box(mj_model: mujoco.MjModel) -> None:
    """One source of truth: the talos preset's support polygon P and CoM height are the MJCF's sole box
    (both feet, as loaded in MuJoCo) and the robot layer's walking height."""
    config = talos_nominal()
    for name in SOLE_BOX_GEOMS:
        half_length, half_width, _ = mj_model.geom_size[mj_model.geom(name).id]
        assert config.robot.sole == Polygon.centred_rectangle(2 * half_length, 2 * half_width)
    assert (SOLE_HALF_LENGTH, SOLE_HALF_WIDTH) == (0.1104, 0.0672)
    assert (TALOS.sole.length, TALOS.sole.width) == (0.2208, 0.1344)
    assert config.robot.com_height == TALOS.walking.com_height == 0.85
