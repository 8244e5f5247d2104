"""Whole-body IK: convergence with fixed feet, swing trajectories, and closed loop in MuJoCo."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import proxsuite
import pytest

from humanoid_srf.params import builtin_spec
from humanoid_srf.robot.ik import KKT_STATUS, IKTargets, WholeBodyIK, equality_constrained_minimum
from humanoid_srf.robot.mjcf import FLOOR_GEOM, load_mujoco_model
from humanoid_srf.robot.model import JointMap, RobotModel, load_robot_model
from humanoid_srf.robot.swing import pose_from_xy_yaw, swing_foot_trajectory
from humanoid_srf.robot.tasks import ComTask, FramePoseTask, Kinematics, OrientationTask, PostureTask

IK_DT = 0.01


TALOS = builtin_spec("talos")
WALKING_COM_HEIGHT = TALOS.walking.com_height


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return load_robot_model(TALOS)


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


def _reference_qp(
    ik: WholeBodyIK, q: np.ndarray, targets: IKTargets, *, all_rows: bool = False
) -> tuple[np.ndarray, ...]:
    """The QP of one step written out directly: the cost rows stacked by ``np.vstack``, the posture
    task's as its weight on the joints' diagonal (``all_rows``: stacked with the others, as the
    definition ``sum_k w_k ||J_k v - e_k||^2`` reads)."""
    kin = Kinematics(ik.robot.model, ik.robot.model.createData(), q, ik.dt)
    rows = [(task, *task.rows(kin)) for task in ik.walking_tasks(targets)]
    kept = [(t, J, e) for t, J, e in rows if all_rows or not isinstance(t, PostureTask)]
    stacked = [(t, J, e) for t, J, e in kept if not t.equality]
    cost = [(np.sqrt(t.weight) * J, np.sqrt(t.weight) * e) for t, J, e in stacked]
    Jc, ec = np.vstack([J for J, _ in cost]), np.concatenate([e for _, e in cost])
    H = Jc.T @ Jc
    H[np.diag_indices(ik.robot.nv)] += ik.weights.damping
    g = -(Jc.T @ ec)
    if not all_rows:
        for t, _, e in rows:
            if isinstance(t, PostureTask):
                H[np.diag_indices(ik.robot.nv)[0][6:], np.diag_indices(ik.robot.nv)[1][6:]] += t.weight
                g[6:] -= t.weight * e
    A = np.vstack([J for t, J, _ in rows if t.equality])
    return H, g, A, np.concatenate([e for t, _, e in rows if t.equality])


def test_the_qp_written_into_kept_buffers_is_the_stacked_one_to_the_last_bit(robot: RobotModel) -> None:
    """The IK writes the cost rows into a buffer kept per row count (double and single support have
    different counts): the QP is the one stacked afresh, bit for bit, whichever layout came before; and
    the posture task on the diagonal is its 32 rows in the product, to rounding."""
    ik = WholeBodyIK(robot, IK_DT)
    q = robot.q_ref.copy()
    left, right = robot.frame_pose(q, robot.left_sole_id), robot.frame_pose(q, robot.right_sole_id)
    com = robot.com(q)
    for step in range(6):
        swing = step % 3 == 1
        targets = IKTargets(com + np.array([0.0, 0.01 * step, 0.0]), left, right, right_contact=not swing)
        if swing:
            targets.right_foot = pose_from_xy_yaw(
                right.translation[0] + 0.01, right.translation[1], 0.05, 0.02
            )
            targets.right_foot_velocity = np.array([0.1, 0.0, 0.05, 0.0, 0.0, 0.1])
        kin = Kinematics(robot.model, ik._data, q, IK_DT)
        built = ik._assemble(kin, ik.walking_tasks(targets))
        for actual, expected in zip(built, _reference_qp(ik, q, targets), strict=True):
            np.testing.assert_array_equal(actual, expected)
        for actual, expected in zip(built, _reference_qp(ik, q, targets, all_rows=True), strict=True):
            np.testing.assert_allclose(actual, expected, rtol=1e-12, atol=1e-9)
        q, _, info = ik.solve(q, targets)
    assert info.com_error > 0.0 and 0.0 < info.stance_error < 0.05  # the residuals, computed when read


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
    mj_model = load_mujoco_model(TALOS)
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


# ------------------------------------------------------------------------ task Jacobians (finite differences)
#
# Each task's rows ``(J, e)`` ask for ``J v = e`` with ``e = gain * error / dt``: the velocity that reduces
# the error.  So along ``q (+) delta`` (``pin.integrate``, the free flyer moving in its local frame) the
# error must change by ``-J delta``.  Central differences with step 1e-6 are accurate to ~1e-9 here.


def _near_reference(robot: RobotModel, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return pin.integrate(robot.model, robot.q_ref, 0.1 * rng.normal(size=robot.nv))


def _error_derivative(robot: RobotModel, error, q: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """d error(q (+) delta) / d delta at delta = 0, by central differences, shape (m, nv)."""
    columns = []
    for i in range(robot.nv):
        step = np.zeros(robot.nv)
        step[i] = eps
        forward = error(pin.integrate(robot.model, q, step))
        backward = error(pin.integrate(robot.model, q, -step))
        columns.append((forward - backward) / (2 * eps))
    return np.array(columns).T


def _pose(robot: RobotModel, q: np.ndarray, frame_id: int) -> pin.SE3:
    return robot.frame_pose(q, frame_id)


@pytest.mark.parametrize("seed", [0, 1])
def test_com_task_jacobian_is_minus_the_derivative_of_its_error(robot: RobotModel, seed: int) -> None:
    q = _near_reference(robot, seed)
    kin = Kinematics(robot.model, robot.model.createData(), q, IK_DT)
    np.testing.assert_allclose(kin.com, robot.com(q), atol=1e-12)
    target = robot.com(q) + np.array([0.004, -0.008, 0.002])
    J, e = ComTask(target, gain=0.5).rows(kin)
    derivative = _error_derivative(robot, lambda qq: target - robot.com(qq), q)
    np.testing.assert_allclose(J, -derivative, atol=1e-7)
    np.testing.assert_allclose(e, 0.5 * (target - robot.com(q)) / IK_DT, atol=1e-12)
    # A far target: the error-correction speed is capped at 1 m/s, in the error's direction.
    _, e_far = ComTask(robot.com(q) + np.array([0.0, 0.3, -0.4]), gain=0.5).rows(kin)
    np.testing.assert_allclose(e_far, [0.0, 0.6, -0.8], atol=1e-12)
    masked, _ = ComTask(target, mask=np.array([True, True, False])).rows(kin)
    np.testing.assert_array_equal(masked, J[:2])


@pytest.mark.parametrize("seed", [0, 1])
def test_posture_task_jacobian_is_minus_the_derivative_of_its_error(robot: RobotModel, seed: int) -> None:
    q = _near_reference(robot, seed)
    kin = Kinematics(robot.model, robot.model.createData(), q, IK_DT)
    J, _ = PostureTask(robot.q_ref).rows(kin)
    derivative = _error_derivative(robot, lambda qq: robot.q_ref[7:] - qq[7:], q)
    np.testing.assert_allclose(J, -derivative, atol=1e-7)


@pytest.mark.parametrize("frame", ["left_sole_id", "right_sole_id", "torso_id"])
def test_frame_pose_task_jacobian_at_its_target(robot: RobotModel, frame: str) -> None:
    """At zero error (the stance feet) ``J = Jlog6(T^-1 T*) J_local`` is exactly minus the derivative
    of the error ``log6(T^-1 T*)``."""
    q = _near_reference(robot, 2)
    fid = getattr(robot, frame)
    kin = Kinematics(robot.model, robot.model.createData(), q, IK_DT)
    target = _pose(robot, q, fid)
    J, e = FramePoseTask(fid, target).rows(kin)
    np.testing.assert_allclose(e, 0.0, atol=1e-12)
    derivative = _error_derivative(robot, lambda qq: pin.log6(_pose(robot, qq, fid).actInv(target)).vector, q)
    np.testing.assert_allclose(J, -derivative, atol=1e-7)


@pytest.mark.parametrize("offset", [0.01, 0.05])
def test_frame_pose_task_jacobian_near_its_target_is_first_order(robot: RobotModel, offset: float) -> None:
    """Away from the target the task's Jacobian ``Jlog6(M) J_local`` (M = T^-1 T*) is a first-order
    approximation: the exact derivative of ``-log6(M)`` is ``Jlog6(M^-1) J_local`` (the relation pink
    uses).  The finite differences match the exact form to 1e-7 and the task's within |error|."""
    q = _near_reference(robot, 3)
    fid = robot.right_sole_id
    kin = Kinematics(robot.model, robot.model.createData(), q, IK_DT)
    twist = offset * np.array([1.0, -0.5, 0.8, 0.6, -0.4, 1.0])
    target = _pose(robot, q, fid) * pin.exp6(twist)
    J, _ = FramePoseTask(fid, target).rows(kin)
    derivative = _error_derivative(robot, lambda qq: pin.log6(_pose(robot, qq, fid).actInv(target)).vector, q)
    M = kin.pose(fid).actInv(target)
    np.testing.assert_allclose(pin.Jlog6(M.inverse()) @ kin.frame_jacobian(fid), -derivative, atol=1e-7)
    error = np.linalg.norm(pin.log6(M).vector)
    assert np.abs(J + derivative).max() <= error * np.abs(J).max()


@pytest.mark.parametrize("offset", [0.0, 0.05])
def test_orientation_task_jacobian(robot: RobotModel, offset: float) -> None:
    """``J = Jlog3(R^T R*) J_angular,local``: exact at the target, first order within |error| near it
    (the exact derivative of ``-log3(R^T R*)`` is ``Jlog3(R*^T R) J_angular,local``)."""
    q = _near_reference(robot, 4)
    fid = robot.pelvis_id
    kin = Kinematics(robot.model, robot.model.createData(), q, IK_DT)
    rotation = kin.pose(fid).rotation
    target = rotation @ pin.exp3(offset * np.array([0.3, -1.0, 0.5]))
    J, _ = OrientationTask(fid, target).rows(kin)
    derivative = _error_derivative(robot, lambda qq: pin.log3(_pose(robot, qq, fid).rotation.T @ target), q)
    exact = pin.Jlog3(target.T @ rotation) @ kin.frame_jacobian(fid)[3:6]
    np.testing.assert_allclose(exact, -derivative, atol=1e-7)
    error = np.linalg.norm(pin.log3(rotation.T @ target))
    assert np.abs(J + derivative).max() <= max(error * np.abs(J).max(), 1e-7)


def _random_equality_qp(rng: np.random.Generator, n: int = 12, m: int = 4) -> tuple[np.ndarray, ...]:
    J = rng.normal(size=(2 * n, n))
    return J.T @ J + 1e-3 * np.eye(n), rng.normal(size=n), rng.normal(size=(m, n)), rng.normal(size=m)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_kkt_minimum_meets_the_equalities_and_the_optimality_conditions(seed: int) -> None:
    """``equality_constrained_minimum`` is the minimiser: ``A v = b`` and ``H v + g`` in the row
    space of ``A`` (a multiplier exists), to rounding; and it is proxsuite's solution without bounds."""
    H, g, A, b = _random_equality_qp(np.random.default_rng(seed))
    v = equality_constrained_minimum(H, g, A, b)
    assert v is not None
    np.testing.assert_allclose(A @ v, b, atol=1e-9)
    gradient = H @ v + g
    multiplier = np.linalg.lstsq(A.T, -gradient, rcond=None)[0]
    np.testing.assert_allclose(gradient + A.T @ multiplier, 0.0, atol=1e-8)
    qp = proxsuite.proxqp.dense.QP(H.shape[0], A.shape[0], 0)
    qp.settings.eps_abs = 1e-12
    qp.init(H, g, A, b, None, None, None)
    qp.solve()
    np.testing.assert_allclose(v, qp.results.x, atol=1e-7)


def test_the_kkt_minimum_of_dependent_equalities() -> None:
    """A repeated equality row makes the KKT system singular: consistent, the minimiser is the one of
    the rows without the repeat; inconsistent (the repeat asks for another value), there is none, and
    the IK falls back to proxsuite (which finds the closest feasible point)."""
    H, g, A, b = _random_equality_qp(np.random.default_rng(3))
    once = equality_constrained_minimum(H, g, A, b)
    twice = equality_constrained_minimum(H, g, np.vstack([A, A[:1]]), np.concatenate([b, b[:1]]))
    assert once is not None and twice is not None
    np.testing.assert_allclose(twice, once, atol=1e-9)
    assert equality_constrained_minimum(H, g, np.vstack([A, A[:1]]), np.concatenate([b, b[:1] + 0.1])) is None


def test_the_ik_takes_the_kkt_minimum_only_inside_the_bounds(robot: RobotModel) -> None:
    """Standing, no bound is active: the step is the KKT solution (0 iterations).  With a joint's
    velocity limit cut to almost nothing, the KKT minimum leaves the box and proxsuite solves it, within
    the bound."""
    q = robot.q_ref.copy()
    left, right = robot.frame_pose(q, robot.left_sole_id), robot.frame_pose(q, robot.right_sole_id)
    targets = IKTargets(robot.com(q) + np.array([0.02, 0.03, -0.02]), left, right)
    free = WholeBodyIK(robot, IK_DT)
    _, v_free, info = free.solve(q, targets)
    assert info.status == KKT_STATUS and info.qp_iterations == 0
    moving = int(np.argmax(np.abs(v_free[6:])))
    bounded = WholeBodyIK(robot, IK_DT)
    bounded._neg_vmax[moving] = -0.1 * abs(v_free[6 + moving])
    bounded._vmax[moving] = 0.1 * abs(v_free[6 + moving])
    _, v, info = bounded.solve(q, targets)
    assert info.status != KKT_STATUS
    assert abs(v[6 + moving]) <= 0.1 * abs(v_free[6 + moving]) + 1e-9
