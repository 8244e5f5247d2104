"""Whole-body IK: convergence with fixed feet, swing trajectories, and closed loop in MuJoCo."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from humanoid_srf.robot.constants import WALKING_COM_HEIGHT
from humanoid_srf.robot.ik import IKTargets, WholeBodyIK
from humanoid_srf.robot.mjcf import FLOOR_GEOM, load_mujoco_model
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.robot.swing import pose_from_xy_yaw, swing_foot_trajectory

IK_DT = 0.01


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return load_robot_model()


def _within_limits(robot: RobotModel, q: np.ndarray, tol: float = 1e-9) -> bool:
    lo, hi = robot.model.lowerPositionLimit[7:], robot.model.upperPositionLimit[7:]
    return bool(np.all(q[7:] >= lo - tol) and np.all(q[7:] <= hi + tol))


def _smooth(tau: float) -> float:
    tau = min(max(tau, 0.0), 1.0)
    return tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)


def test_ik_converges_to_shifted_lowered_com(robot: RobotModel) -> None:
    ik = WholeBodyIK(robot, IK_DT)
    q = robot.q_ref.copy()
    left = robot.frame_pose(q, robot.left_sole_id)
    right = robot.frame_pose(q, robot.right_sole_id)
    target = robot.com(q) + np.array([0.0, 0.05, 0.0])
    target[2] = WALKING_COM_HEIGHT
    targets = IKTargets(com=target, left_foot=left, right_foot=right)
    times = []
    for _ in range(150):
        q, v, info = ik.solve(q, targets)
        times.append(info.solve_time)
        assert _within_limits(robot, q)
        assert np.all(np.abs(v[6:]) <= robot.model.velocityLimit[6:] + 1e-9)
    assert np.linalg.norm(robot.com(q) - target) < 1e-3
    for fid, pose in ((robot.left_sole_id, left), (robot.right_sole_id, right)):
        assert np.linalg.norm(pin.log6(robot.frame_pose(q, fid).actInv(pose)).vector) < 1e-6
    assert np.median(times) < 5e-3  # ~0.2 ms on a quiet machine; generous for shared CI cores


def test_ik_swing_foot_and_limits(robot: RobotModel) -> None:
    """Single support: the swing sole reaches a raised, rotated target; a joint-limit clash stays bounded."""
    ik = WholeBodyIK(robot, IK_DT)
    q = robot.q_ref.copy()
    left = robot.frame_pose(q, robot.left_sole_id)
    lc = left.translation
    swing = pose_from_xy_yaw(0.15, -0.2, -0.2, z=0.05)
    targets = IKTargets(
        com=np.array([lc[0] - 0.006, lc[1] - 0.01, WALKING_COM_HEIGHT]),
        left_foot=left,
        right_foot=swing,
        right_contact=False,
    )
    for _ in range(200):
        q, _, info = ik.solve(q, targets)
        assert _within_limits(robot, q)
    reached = robot.frame_pose(q, robot.right_sole_id)
    assert np.linalg.norm(reached.translation - swing.translation) < 2e-3
    assert np.linalg.norm(pin.log3(reached.rotation.T @ swing.rotation)) < 1e-2
    assert info.stance_error < 1e-6
    # Unreachable CoM height: joints saturate at their limits, never beyond.
    targets.com = np.array([lc[0], lc[1], 0.3])
    for _ in range(100):
        q, _, info = ik.solve(q, targets)
        assert _within_limits(robot, q)
    assert np.all(np.isfinite(q))


def test_swing_trajectory_shape() -> None:
    start, end, duration, height = (0.0, -0.1, 0.0), (0.3, -0.12, 0.4), 0.8, 0.05
    ts = np.linspace(0.0, duration, 401)
    samples = [swing_foot_trajectory(start, end, t, duration, height) for t in ts]
    pos = np.array([s.pose.translation for s in samples])
    vel = np.array([s.velocity for s in samples])
    np.testing.assert_allclose(pos[0], [0.0, -0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(pos[-1], [0.3, -0.12, 0.0], atol=1e-12)
    assert pos[:, 2].max() == pytest.approx(height)
    assert pos[200, 2] == pytest.approx(height)
    np.testing.assert_allclose(vel[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(vel[-1], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.gradient(pos, ts, axis=0)[2:-2], vel[2:-2, :3], atol=1e-3)
    for s in samples:  # flat sole
        assert s.pose.rotation[2, 2] == pytest.approx(1.0)
    yaw_end = np.arctan2(samples[-1].pose.rotation[1, 0], samples[-1].pose.rotation[0, 0])
    assert yaw_end == pytest.approx(0.4)


def test_mujoco_shift_and_lift(robot: RobotModel) -> None:
    """IK at 100 Hz drives the position servos: CoM over the left foot, right foot up 5 cm, no fall."""
    mj_model = load_mujoco_model()
    jmap = JointMap.from_models(robot, mj_model)
    data = mujoco.MjData(mj_model)
    mujoco.mj_resetDataKeyframe(mj_model, data, mj_model.key("half_sitting").id)
    mujoco.mj_forward(mj_model, data)
    ik = WholeBodyIK(robot, IK_DT)
    n_sub = round(IK_DT / mj_model.opt.timestep)
    q = jmap.mujoco_to_pin_q(data.qpos)
    left = robot.frame_pose(q, robot.left_sole_id)
    right = robot.frame_pose(q, robot.right_sole_id)
    com0 = robot.com(q)
    over_left = left.act(np.array([-0.006, -0.01, 0.0]))
    com1 = np.array([over_left[0], over_left[1], WALKING_COM_HEIGHT])
    t_shift, t_lift, t_hold, lift = 2.0, 0.8, 1.0, 0.05
    rx, ry = right.translation[:2]
    right_sole = mj_model.body("right_sole_link").id
    right_box = mj_model.geom("right_sole_box").id
    floor = mj_model.geom(FLOOR_GEOM).id
    limit = mj_model.actuator_forcerange[:, 1]
    peak_ratio = np.zeros(mj_model.nu)
    foot_z = []
    for k in range(round((t_shift + t_lift + t_hold) / IK_DT)):
        t = k * IK_DT
        targets = IKTargets(com=com0 + _smooth(t / t_shift) * (com1 - com0), left_foot=left, right_foot=right)
        if t >= t_shift:  # lift to the apex of the swing bell, then hold
            t_swing = min(t - t_shift, t_lift / 2)
            sample = swing_foot_trajectory((rx, ry, 0.0), (rx, ry, 0.0), t_swing, t_lift, lift)
            targets.right_contact = False
            targets.right_foot = sample.pose
            targets.right_foot_velocity = sample.velocity
        q_prev = q
        q, _, _ = ik.solve(q, targets)
        assert _within_limits(robot, q)
        for ctrl in jmap.interpolated_ctrl(q_prev, q, n_sub):
            data.ctrl[:] = ctrl
            mujoco.mj_step(mj_model, data)
            peak_ratio = np.maximum(peak_ratio, np.abs(data.actuator_force) / limit)
        assert data.qpos[2] > 0.85, f"fell at t = {t:.2f} s"
        if t >= t_shift + t_lift / 2:
            foot_z.append(data.xpos[right_sole][2])
    # Holding the lifted foot: 5 cm commanded; servo compliance of the stance leg costs ~6 mm.
    assert min(foot_z) > 0.04
    assert all(right_box not in (c.geom1, c.geom2) for c in data.contact[: data.ncon])
    assert data.ncon >= 4 and all(floor in (c.geom1, c.geom2) for c in data.contact[: data.ncon])
    # CoM (MuJoCo) ends up over the left sole; base upright.
    com_mj = data.subtree_com[0]
    assert np.linalg.norm(com_mj[:2] - com1[:2]) < 0.02
    assert abs(com_mj[2] - WALKING_COM_HEIGHT) < 0.01
    assert np.abs(data.qvel[:3]).max() < 0.05
    assert peak_ratio.max() < 0.8  # torque margin on every joint
