"""Whole-body differential IK: one QP over the generalised velocity v (6 + one per joint) per step.

    min_v   sum_k w_k ||J_k v - e_k||^2 + damping ||v||^2
    s.t.    J_stance v = e_stance                      (stance sole(s) fixed, 6 rows each)
            q_lo <= q + v dt <= q_hi,  |v| <= v_max    (actuated joints, as box bounds)

solved in two ways.  Walking, the bounds are almost never active (a 6 s walk at 0.3 m/s touches one
in about 0.5 % of its steps): the minimum of the cost under the equalities alone comes from one linear
solve of its KKT system (:func:`equality_constrained_minimum`), and when it keeps every bound it is the
QP's solution, exactly (to rounding, where an iterative solver stops at its tolerance).  Otherwise
the QP is solved with proxsuite dense, warm started from its previous solution.  The configuration is
then integrated on the manifold: ``q_next = integrate(q, v dt)``.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import proxsuite
from scipy.linalg import lapack

from humanoid_srf.params.gains import IKWeights
from humanoid_srf.robot.model import RobotModel
from humanoid_srf.robot.tasks import (
    ComTask,
    FramePoseTask,
    Kinematics,
    OrientationTask,
    PostureTask,
    Task,
    actuated_rows,
)

_BIG = 1e10
#: :attr:`IKInfo.status` of a step solved by :func:`equality_constrained_minimum` (no bound active).
KKT_STATUS = "solved by the KKT system (no bound active)"
#: Largest residual of the KKT system, relative to its right-hand side, at which its LU solution is
#: taken (:func:`equality_constrained_minimum`): a well-posed IK step meets it to ~1e-15, inconsistent
#: equalities miss it by their inconsistency.
KKT_RESIDUAL_TOL = 1e-9


def equality_constrained_minimum(
    H: np.ndarray, g: np.ndarray, A: np.ndarray, b: np.ndarray, buffers: dict[int, np.ndarray] | None = None
) -> np.ndarray | None:
    """``argmin_v 1/2 v^T H v + g^T v`` subject to ``A v = b`` (``H`` positive definite, ``A`` of full
    row rank), from its KKT system ``[[H, A^T], [A, 0]] [v; lambda] = [-g; b]`` (LAPACK ``dgesv``: LU with
    partial pivoting, called directly since its wrappers cost more than the solve).  The solution is
    kept only when it meets the KKT system to :data:`KKT_RESIDUAL_TOL` (relative), so that it is the
    minimiser whatever the conditioning: None for inconsistent equalities, a singular system or a
    solution that is not finite.
    ``buffers``: KKT matrices kept per size between calls (every entry is rewritten)."""
    n, m = H.shape[0], A.shape[0]
    size = n + m
    K = None if buffers is None else buffers.get(size)
    if K is None:
        K = np.zeros((size, size))
        if buffers is not None:
            buffers[size] = K
    K[:n, :n] = H
    K[:n, n:] = A.T
    K[n:, :n] = A
    K[n:, n:] = 0.0
    rhs = np.concatenate((-g, b))
    _, _, solution, info = lapack.dgesv(K, rhs)
    if info != 0 or not np.isfinite(solution).all():  # info > 0: a zero pivot
        return None
    residual = K @ solution - rhs
    if np.abs(residual).max() > KKT_RESIDUAL_TOL * (1.0 + np.abs(rhs).max()):
        return None
    return solution[:n]


@dataclass
class IKTargets:
    """Targets for one IK step.

    Attributes:
        com: world CoM target (3,).
        left_foot, right_foot: world sole poses (SE3). A stance foot is held there exactly; a swing foot
            tracks it as a weighted cost.
        left_contact, right_contact: which feet are in stance (at least one must be).
        com_velocity: optional feed-forward CoM velocity (3,).
        left_foot_velocity, right_foot_velocity: optional swing feed-forward (6,) world (linear, angular).
        pelvis_rotation, torso_rotation: orientation targets; ``None`` = upright with the mean foot yaw.
        posture: reference configuration for the posture regulariser; ``None`` = the robot's ``q_ref``.
    """

    com: np.ndarray
    left_foot: pin.SE3
    right_foot: pin.SE3
    left_contact: bool = True
    right_contact: bool = True
    com_velocity: np.ndarray | None = None
    left_foot_velocity: np.ndarray | None = None
    right_foot_velocity: np.ndarray | None = None
    pelvis_rotation: np.ndarray | None = None
    torso_rotation: np.ndarray | None = None
    posture: np.ndarray | None = None


@dataclass
class IKInfo:
    """Diagnostics of one IK step.

    ``com_error`` and ``stance_error`` need the kinematics at ``q_next``: they are computed when first
    read (the walking loop never reads them, and they cost a forward kinematics per step).
    """

    solve_time: float
    """Wall time of the step [s] (kinematics, assembly, QP and integration)."""
    qp_iterations: int
    status: str
    residuals: Callable[[], tuple[float, float]] = field(repr=False, compare=False)
    """Computes ``(com_error, stance_error)`` at ``q_next``."""

    @functools.cached_property
    def _residuals(self) -> tuple[float, float]:
        return self.residuals()

    @property
    def com_error(self) -> float:
        """||CoM target - CoM(q_next)|| [m] (0 without a CoM task)."""
        return self._residuals[0]

    @property
    def stance_error(self) -> float:
        """Largest stance-sole position error at q_next [m] (0 without a stance foot)."""
        return self._residuals[1]


@dataclass
class WholeBodyIK:
    """Differential whole-body IK (one QP over v per call). Holds its own Pinocchio data and QP cache.

    Args:
        robot: the Pinocchio robot model.
        dt: IK step [s]; ``solve`` returns ``q_next = q (+) v dt``.
        weights: task weights and gains (default: the robot spec's).
        velocity_scale: fraction of the URDF velocity limits allowed.
        data: the Pinocchio data to compute in (see the attribute).
    """

    robot: RobotModel
    dt: float
    weights: IKWeights | None = None
    """Task weights and gains (None: the robot spec's ``[ik]``)."""
    velocity_scale: float = 1.0
    eps_abs: float = 1e-7
    data: pin.Data | None = field(default=None, repr=False)
    """The Pinocchio data to compute in (a new one when None).  Every step computes the kinematics it
    reads from scratch, so it may be shared with other users that do the same (the walking loop shares
    the estimator's: one copy of the kinematics in the cache instead of two)."""
    _data: pin.Data = field(init=False, repr=False)
    _qps: dict[int, proxsuite.proxqp.dense.QP] = field(init=False, repr=False, default_factory=dict)
    _lo: np.ndarray = field(init=False, repr=False)
    _hi: np.ndarray = field(init=False, repr=False)
    _vmax: np.ndarray = field(init=False, repr=False)
    _neg_vmax: np.ndarray = field(init=False, repr=False)
    _l_box: np.ndarray = field(init=False, repr=False)
    _u_box: np.ndarray = field(init=False, repr=False)
    _cost_rows: dict[int, tuple[np.ndarray, np.ndarray]] = field(init=False, repr=False, default_factory=dict)
    _kkt: dict[int, np.ndarray] = field(init=False, repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        if self.weights is None:
            self.weights = self.robot.spec.ik
        model = self.robot.model
        self._data = model.createData() if self.data is None else self.data
        self._lo = np.asarray(model.lowerPositionLimit[7:], dtype=float).copy()
        self._hi = np.asarray(model.upperPositionLimit[7:], dtype=float).copy()
        self._vmax = self.velocity_scale * np.asarray(model.velocityLimit[6:], dtype=float)
        self._neg_vmax = -self._vmax
        self._l_box = np.full(model.nv, -_BIG)
        self._u_box = np.full(model.nv, _BIG)

    @property
    def task_weights(self) -> IKWeights:
        """The weights in use: :attr:`weights`, or the robot spec's when None."""
        return self.robot.spec.ik if self.weights is None else self.weights

    def walking_tasks(self, targets: IKTargets) -> list[Task]:
        """The task list for a walking step: CoM, feet (stance = equality, swing = cost), pelvis, torso,
        posture."""
        if not (targets.left_contact or targets.right_contact):
            raise ValueError("at least one foot must be in contact")
        w, r = self.task_weights, self.robot
        tasks: list[Task] = [ComTask(targets.com, w.com, w.com_gain, targets.com_velocity)]
        feet = (
            (r.left_sole_id, targets.left_foot, targets.left_contact, targets.left_foot_velocity),
            (r.right_sole_id, targets.right_foot, targets.right_contact, targets.right_foot_velocity),
        )
        for fid, pose, contact, vel in feet:
            if contact:
                tasks.append(FramePoseTask(fid, pose, gain=w.stance_gain, equality=True))
            else:
                tasks.append(FramePoseTask(fid, pose, w.swing, w.swing_gain, vel))
        upright = _mean_yaw_rotation(targets.left_foot.rotation, targets.right_foot.rotation)
        pelvis_rot = upright if targets.pelvis_rotation is None else targets.pelvis_rotation
        torso_rot = upright if targets.torso_rotation is None else targets.torso_rotation
        tasks.append(OrientationTask(r.pelvis_id, pelvis_rot, w.pelvis, w.orientation_gain))
        tasks.append(OrientationTask(r.torso_id, torso_rot, w.torso, w.orientation_gain))
        posture = r.q_ref if targets.posture is None else targets.posture
        tasks.append(PostureTask(posture, w.posture, w.posture_gain))
        return tasks

    def solve(self, q: np.ndarray, targets: IKTargets) -> tuple[np.ndarray, np.ndarray, IKInfo]:
        """One IK step toward ``targets`` from ``q``. Returns ``(q_next, v, info)``."""
        return self.solve_tasks(q, self.walking_tasks(targets))

    def solve_tasks(self, q: np.ndarray, tasks: list[Task]) -> tuple[np.ndarray, np.ndarray, IKInfo]:
        """One IK step for an arbitrary task list. Returns ``(q_next, v, info)``."""
        t0 = time.perf_counter()
        kin = Kinematics(self.robot.model, self._data, q, self.dt)
        H, g, A, b = self._assemble(kin, tasks)
        l_box, u_box = self._velocity_box(q)
        v, iterations, status = self._solve(H, g, A, b, l_box, u_box)
        # Box bounds hold to solver tolerance; clip so that q_next is always within the joint limits.
        v[6:].clip(l_box[6:], u_box[6:], out=v[6:])
        q_next = pin.integrate(self.robot.model, q, v * self.dt)
        info = IKInfo(
            solve_time=time.perf_counter() - t0,
            qp_iterations=iterations,
            status=status,
            residuals=functools.partial(self._residuals, q_next, tasks),
        )
        return q_next, v, info

    def _solve(
        self, H: np.ndarray, g: np.ndarray, A: np.ndarray, b: np.ndarray, l_box: np.ndarray, u_box: np.ndarray
    ) -> tuple[np.ndarray, int, str]:
        """``(v, iterations, status)`` of the QP: the minimum under the equalities alone when it keeps
        every bound (0 iterations, status :data:`KKT_STATUS`), else proxsuite's (module docstring)."""
        v = equality_constrained_minimum(H, g, A, b, self._kkt)
        if v is not None and bool((v >= l_box).all() and (v <= u_box).all()):
            return v, 0, KKT_STATUS
        qp = self._solve_qp(A.shape[0], H, g, A, b, l_box, u_box)
        return np.array(qp.results.x), int(qp.results.info.iter), str(qp.results.info.status)

    def _assemble(
        self, kin: Kinematics, tasks: list[Task]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The QP's ``(H, g, A, b)``: the cost ``sum_k w_k ||J_k v - e_k||^2 + damping ||v||^2`` as
        ``H = Jc^T Jc + damping I + sum_p w_p S^T S``, ``g = -Jc^T ec - sum_p w_p S^T e_p`` (``Jc``,
        ``ec``: the rows of the cost tasks scaled by ``sqrt(w_k)``, written into a buffer kept per row
        count; ``S``: the rows that select the actuated joints, :func:`actuated_rows`, whose tasks add
        their weight to the joints' diagonal instead of 32 rows to the product), the equality tasks as
        ``A v = b``."""
        nv = self.robot.nv
        selection = actuated_rows(nv)
        cost, eq_J, eq_e, selected = [], [], [], []
        for task in tasks:
            J, e = task.rows(kin)
            if task.equality:
                eq_J.append(J)
                eq_e.append(e)
            elif J is selection:
                selected.append((task.weight, e))
            else:
                cost.append((math.sqrt(task.weight), J, e))
        n_rows = sum(J.shape[0] for _, J, _ in cost)
        buffers = self._cost_rows.get(n_rows)
        if buffers is None:
            buffers = self._cost_rows[n_rows] = (np.empty((n_rows, nv)), np.empty(n_rows))
        Jc, ec = buffers
        start = 0
        for s, J, e in cost:
            stop = start + J.shape[0]
            np.multiply(s, J, out=Jc[start:stop])
            np.multiply(s, e, out=ec[start:stop])
            start = stop
        H = Jc.T @ Jc
        diagonal = H.ravel()[:: nv + 1]  # a view
        diagonal += self.task_weights.damping
        g = -(Jc.T @ ec)
        for weight, e in selected:
            diagonal[6:] += weight
            g[6:] -= weight * e
        A = np.concatenate(eq_J) if eq_J else np.zeros((0, nv))
        b = np.concatenate(eq_e) if eq_e else np.zeros(0)
        return H, g, A, b

    def _velocity_box(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounds (nv,) on ``v``: none on the base, the joint limits reached in one step and the
        velocity limits on the joints (buffers of the IK, rewritten at every step)."""
        l_box, u_box = self._l_box, self._u_box
        np.maximum((self._lo - q[7:]) / self.dt, self._neg_vmax, out=l_box[6:])
        np.minimum((self._hi - q[7:]) / self.dt, self._vmax, out=u_box[6:])
        # Infeasible boxes (q outside limits) are relaxed toward the limit.
        np.minimum(l_box, 0.0, out=l_box, where=l_box > u_box)
        return l_box, u_box

    def _solve_qp(
        self,
        n_eq: int,
        H: np.ndarray,
        g: np.ndarray,
        A: np.ndarray,
        b: np.ndarray,
        l_box: np.ndarray,
        u_box: np.ndarray,
    ) -> proxsuite.proxqp.dense.QP:
        """Solve the QP with the cached (warm-started) solver for this number of equality rows."""
        nv = self.robot.nv
        qp = self._qps.get(n_eq)
        if qp is None:
            qp = proxsuite.proxqp.dense.QP(nv, n_eq, 0, True)
            qp.settings.eps_abs = self.eps_abs
            qp.settings.eps_rel = 0.0
            qp.settings.verbose = False
            qp.settings.primal_infeasibility_solving = True  # closest feasible point if limits conflict
            qp.init(H, g, A, b, None, None, None, l_box, u_box)
            qp.solve()  # cold start; later calls warm start from this result
            qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self._qps[n_eq] = qp
            return qp
        qp.update(H, g, A, b, None, None, None, l_box, u_box, update_preconditioner=False)
        qp.solve()
        return qp

    def _residuals(self, q_next: np.ndarray, tasks: list[Task]) -> tuple[float, float]:
        """``(com_error, stance_error)`` of ``tasks`` at ``q_next`` (see :class:`IKInfo`), in the IK's
        data (every step recomputes its kinematics from scratch)."""
        com_err, stance_err = 0.0, 0.0
        kin_model, data = self.robot.model, self._data
        need_fk = any(isinstance(t, (ComTask, FramePoseTask)) for t in tasks)
        if need_fk:
            pin.forwardKinematics(kin_model, data, q_next)
            for task in tasks:
                if isinstance(task, ComTask):
                    com = pin.centerOfMass(kin_model, data, q_next, False)
                    com_err = float(np.linalg.norm(np.asarray(task.target) - com))
                elif isinstance(task, FramePoseTask) and task.equality:
                    pose = pin.updateFramePlacement(kin_model, data, task.frame_id)
                    stance_err = max(
                        stance_err, float(np.linalg.norm(pose.translation - task.target.translation))
                    )
        return com_err, stance_err


def _mean_yaw_rotation(rot_a: np.ndarray, rot_b: np.ndarray) -> np.ndarray:
    """Upright rotation whose yaw is the circular mean of the two rotations' yaws (on Python floats:
    a few scalars, where numpy's per-call cost would be most of the time)."""
    yaw_a, yaw_b = math.atan2(rot_a[1, 0], rot_a[0, 0]), math.atan2(rot_b[1, 0], rot_b[0, 0])
    yaw = math.atan2(math.sin(yaw_a) + math.sin(yaw_b), math.cos(yaw_a) + math.cos(yaw_b))
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
