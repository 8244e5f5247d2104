"""The walking MPC: a Herdt-style QP over ``U`` (21) under the shared constraints (10)-(13).

Cost (weights in :class:`~humanoid_srf.params.CostWeights`), per axis, over the predicted samples
``k = 1..N``::

    velocity/2 * sum ||c'_k - v_ref||^2            track the commanded CoM velocity
    + cop/2    * sum ||p_k - s_j(k)||^2            keep the CoP (9) near the centre of its foot
    + jerk/2   * sum ||u_k||^2                     smooth CoM motion
    + footstep/2 * sum_j ||s_j - s_{j-1} - n_j||^2  a weak pull towards the nominal step n_j

with ``n_j = (v_x t_s, +-delta + v_y t_s)``, and, over the last samples of a step (:class:`StepCommitment`),

    + commitment/2 * ||s_1 - f||^2                 pin the landing step to where the foot is landing

(``f`` given at each solve: the swing sole when it touched down, else the last plan's step).  The
constraints are exactly those of :func:`humanoid_srf.constraints.build_constraints`, so the certified
set is the solved set: the cost only chooses a point of it.

Turning (:mod:`humanoid_srf.yaw`): with the yaw increments of the predicted steps given, everything is
in the frame of the (turned) current support foot; the velocity reference ``v_ref`` is a command in
that frame, rotated at each sample with the foot carrying it (``R_j(k) v_ref``), and the nominal step
``n_j`` is rotated by the mean of the rotations of feet j-1 and j (``(R_{j-1} + R_j) / 2 n_j``: the chord
of a turn about the midpoint between the feet).  Zero increments give exactly the straight cost.

The QP is solved by DAQP (:class:`~humanoid_srf.dense_qp.DenseQP`, a dual active-set method), one
workspace per (phase, yaw increments): its Hessian and constraint rows depend only on those, the state
enters the vectors, so each sample updates the vectors and starts from the working set of the last
solve of that phase.  A solve DAQP does not accept is retried with proxsuite, cold, before it is
declared infeasible (and diagnosed).
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field

import numpy as np
import proxsuite
from scipy.optimize import linprog

from humanoid_srf.constraint_groups import constraint_group
from humanoid_srf.constraints import ConstraintSet, ULayout, build_constraints
from humanoid_srf.dense_qp import DenseQP
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.lipm import STATE_DIM, cop_row, state_cop, state_prediction
from humanoid_srf.params import Polygon, WalkingConfig
from humanoid_srf.schedule import Phase, foot_indices, foot_sides
from humanoid_srf.yaw import relative_yaws, rotation

_INF = 1e20
#: How far inside the step region S the trailing nominal step of sideways walking stays [m]
#: (:meth:`WalkingMPC.nominal_separation`): 1 cm, so that the pull of the cost never rests on S's border.
NOMINAL_STEP_MARGIN = 0.01
#: Largest constraint violation [m] accepted in a returned plan.
FEASIBILITY_TOL = 1e-6
_POSITION_ROWS = (0, 3)
_ACCEPTED = (
    proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED,
    # With `primal_infeasibility_solving`, a feasible QP may end with this status; its solution is
    # accepted only after the explicit constraint check of `_solve`.
    proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE,
)


def support_frame_state(x_world: np.ndarray, support_foot: np.ndarray, yaw: float = 0.0) -> np.ndarray:
    """CoM state (16) relative to the support foot at ``support_foot`` (2,) turned by ``yaw`` [rad]:
    positions shifted, then positions, velocities and accelerations rotated by ``-yaw`` (not at all
    for ``yaw == 0``)."""
    x = np.array(x_world, dtype=float)
    x[..., list(_POSITION_ROWS)] -= np.asarray(support_foot, dtype=float)
    return _rotate_states(x, -yaw)


def world_frame_state(x_support: np.ndarray, support_foot: np.ndarray, yaw: float = 0.0) -> np.ndarray:
    """Inverse of :func:`support_frame_state` (for one state (6,) or a stack (..., 6))."""
    x = _rotate_states(np.array(x_support, dtype=float), yaw)
    x[..., list(_POSITION_ROWS)] += np.asarray(support_foot, dtype=float)
    return x


def _rotate_states(x: np.ndarray, theta: float) -> np.ndarray:
    """States (..., 6) with each of position, velocity, acceleration rotated by ``theta``."""
    if theta == 0.0:
        return x
    R = rotation(theta)
    pairs = np.stack([x[..., :3], x[..., 3:]], axis=-1) @ R.T  # (..., 3, 2)
    return np.concatenate([pairs[..., 0], pairs[..., 1]], axis=-1)


def nominal_separation(
    config: WalkingConfig, lateral_velocity: float, lateral_step_gain: float = 1.0
) -> float:
    """Lateral separation [m] of the nominal footsteps ``n_j`` for a lateral velocity command [m/s].

    Walking sideways at ``v``, the nominal steps alternate ``s + k v t_s`` (leading foot) and
    ``s - k v t_s`` (trailing foot), ``k`` the lateral step gain of :class:`WalkingMPC` (1: the nominal
    step of the command itself).  With ``s = delta`` the trailing step is shorter than the step region
    S allows as soon as ``k |v| t_s > delta - y_min(S)``: the MPC then takes the shortest step S
    allows and the longest the cost pulls it to, and walks slower than commanded.  So ``s`` is widened
    to keep the trailing nominal step ``NOMINAL_STEP_MARGIN`` inside S: ``s = max(delta, y_min +
    margin + k |v| t_s)``.  Only the cost changes (the pull towards ``n_j``), never the constraints.
    """
    y_min = _step_region_y_min(config.robot.step_region)
    reach = lateral_step_gain * abs(float(lateral_velocity)) * config.mpc.step_duration
    return max(config.robot.feet_separation, y_min + NOMINAL_STEP_MARGIN + reach)


@functools.lru_cache(maxsize=64)
def _step_region_y_min(region: Polygon) -> float:
    """The smallest lateral offset of the step region S (asked at every MPC sample)."""
    (_, y_min), _ = region.bounds()
    return float(y_min)


@functools.lru_cache(maxsize=2048)
def _constraints(config: WalkingConfig, phase: Phase, increments: tuple[float, ...]) -> ConstraintSet:
    """:func:`~humanoid_srf.constraints.build_constraints`, once per (phase, increments) for both the
    MPC and the projector (their arrays are never modified)."""
    return build_constraints(config, phase, increments)


class InfeasibleMPCError(HumanoidSRFError, RuntimeError):
    """The MPC QP has no solution: carries the state, the phase and the constraint groups that fail.

    ``groups`` lists the groups (by name, :mod:`humanoid_srf.constraint_groups`) that cannot be met
    together with the others: each one needs a positive slack in the least-slack relaxation.
    """

    def __init__(self, x: np.ndarray, support_foot: np.ndarray, phase: Phase, groups: dict[str, float]):
        self.x = np.asarray(x, dtype=float)
        self.support_foot = np.asarray(support_foot, dtype=float)
        self.phase = phase
        self.groups = groups
        failing = (
            ", ".join(f"{constraint_group(g).label()} (slack {s:.3g} m)" for g, s in groups.items())
            or "unknown"
        )
        super().__init__(
            f"MPC infeasible at phase {phase.label()} from CoM state {np.round(self.x, 4).tolist()} "
            f"(support foot at {np.round(self.support_foot, 4).tolist()}): constraint groups {failing}"
        )


def infeasible_groups(constraints: ConstraintSet, x: np.ndarray) -> dict[str, float]:
    """Least total slack, one slack per group, that makes ``F U <= d - E x`` feasible; the groups
    needing a positive slack are those that fail (empty when the constraints are feasible)."""
    E, F, d = constraints.as_inequalities()
    names = np.array(constraints.inequality_groups())
    group_list = [group.name for group in constraints.present_groups()]
    n = F.shape[1]
    slack_columns = np.stack([-(names == g).astype(float) for g in group_list], axis=1)
    A = np.hstack([F, slack_columns])
    cost = np.r_[np.zeros(n), np.ones(len(group_list))]
    bounds = [(None, None)] * n + [(0, None)] * len(group_list)
    result = linprog(cost, A_ub=A, b_ub=d - E @ x, bounds=bounds, method="highs")
    if result.status != 0:
        return dict.fromkeys(group_list, float("inf"))
    slacks = result.x[n:]
    return {g: float(s) for g, s in zip(group_list, slacks, strict=True) if s > FEASIBILITY_TOL}


@dataclass(frozen=True)
class MPCPlan:
    """One MPC solution, in the world frame.

    Attributes:
        phase: phase the plan was made at.
        support_foot: current support foot position (2,).
        jerk: the applied control u_(i|i) (2,).
        U: the full solution (21), support frame.
        states: predicted CoM states at samples 0..N, shape (N+1, 6).
        cop: predicted CoP at samples 0..N, shape (N+1, 2).
        footsteps: the m predicted footsteps, shape (m, 2).
        foot_of_sample: foot index (0 current, j step j) of each sample 0..N.
        solve_seconds: wall time of the constraint update and the solve.
        iterations: the solver's iterations (DAQP's active-set iterations; proxsuite's in a fallback).
        support_yaw: world yaw of the current support foot [rad].
        footstep_yaws: world yaws of the m predicted footsteps [rad].
        increments: the yaw increments (support frame) the plan was made with.
    """

    phase: Phase
    support_foot: np.ndarray
    jerk: np.ndarray
    U: np.ndarray
    states: np.ndarray
    cop: np.ndarray
    footsteps: np.ndarray
    foot_of_sample: np.ndarray
    solve_seconds: float
    iterations: int
    support_yaw: float = 0.0
    footstep_yaws: np.ndarray = field(default_factory=lambda: np.zeros(0))
    increments: tuple[float, ...] = ()


def _new_solver(n: int, n_eq: int, n_in: int, eps_abs: float = 1e-8) -> proxsuite.proxqp.dense.QP:
    solver = proxsuite.proxqp.dense.QP(n, n_eq, n_in)
    solver.settings.eps_abs = eps_abs
    solver.settings.max_iter = 1000
    # proxsuite's infeasibility detection misfires on some feasible instances of this problem (jerks
    # are large numbers next to metre-scale constraints).  Solving for the closest feasible problem
    # instead returns the true optimum when the QP is feasible; feasibility of every returned plan is
    # checked against the constraints, and a genuine infeasibility is diagnosed by an LP.
    solver.settings.primal_infeasibility_solving = True
    solver.settings.eps_rel = 0.0
    solver.settings.verbose = False
    return solver


@dataclass(frozen=True)
class StepCommitment:
    """The cost's pin of the landing step over the last ``samples`` samples of each step.

    A step the MPC moves once the swing foot is landing (its last sample of swing, or on the ground in
    the double support before the switch) is one the foot cannot follow: the foot lands where it lands,
    the next frame is the measured sole (:meth:`~humanoid_srf.walking.planner_step.PlannerStep.land`),
    and the move becomes a landing error in the one-step error ``w``.  The term
    ``weight/2 ||s_1 - f||^2`` keeps ``s_1`` at the given ``f``; a cost term, not a constraint.

    Attributes:
        weight: [1/m^2 in the cost's units, as ``CostWeights.footstep``] (0: no commitment).
        samples: the last samples of a step the pin acts in (0: none).
    """

    weight: float = 0.0
    samples: int = 0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.weight) and self.weight >= 0.0):
            raise ValueError(f"commitment weight must be a finite number >= 0, got {self.weight}")
        if not (isinstance(self.samples, int) and self.samples >= 0):
            raise ValueError(f"commitment samples must be an int >= 0, got {self.samples!r}")

    def applies(self, phase: Phase, samples_per_step: int) -> bool:
        """Whether the pin acts at ``phase`` (a step to land, in the last ``samples`` of the step)."""
        return self.weight > 0.0 and phase.steps >= 1 and phase.sample >= samples_per_step - self.samples


@dataclass
class _PhaseQP:
    """QP data of one phase: ``min 1/2 U'HU + g'U`` with ``g = G_x x + G_v v + g_0``, where ``g_0`` is
    ``G_s delta`` for the configured feet separation ``delta`` (another nominal separation ``s`` gives
    ``G_s s``)."""

    constraints: ConstraintSet
    H: np.ndarray
    G_x: np.ndarray
    G_v: np.ndarray
    g_0: np.ndarray
    G_s: np.ndarray
    qp: DenseQP
    #: Foot index of each sample 0..N (:func:`~humanoid_srf.schedule.foot_indices`).
    feet: np.ndarray
    #: Yaws of the m predicted steps in the support frame (:func:`~humanoid_srf.yaw.relative_yaws`).
    thetas: tuple[float, ...]
    #: ``g`` gets ``G_c f`` for the committed step ``f`` (support frame); None: no commitment here.
    G_c: np.ndarray | None = None


#: Default weights of the state projection on (c, c', c'') per axis: a metre of position error costs as
#: much as 3 m/s of velocity error and 30 m/s^2 of acceleration error.
PROJECTION_WEIGHTS = (1.0, 0.1, 1e-3)
#: Weight of ``||U||^2`` in the projection (a regularisation that makes its QP strictly convex; small
#: against the state weights, it still moves states inside X a little: tests/test_projector.py).
PROJECTION_U_WEIGHT = 1e-6


@dataclass(frozen=True)
class _ProjectionQP:
    """The projection QP of one (phase, increments): the builder's rows, the DAQP workspace, the
    tightened right-hand side ``d - margin``, the zero gradient of the U columns and the bounds; and
    the membership QP over U alone (the state fixed), which says whether a state is in X already."""

    constraints: ConstraintSet
    qp: DenseQP
    upper: np.ndarray
    zeros: np.ndarray
    #: ``(d_eq, d)``, the rows' untightened bounds (:meth:`meets`).
    bounds: np.ndarray
    membership: DenseQP

    def contains(self, x: np.ndarray) -> bool:
        """Whether some U meets the tightened rows ``E x + F U <= d - margin`` and the equalities from
        the state ``x`` (support frame), to :data:`FEASIBILITY_TOL`: ``x`` is in X at least ``margin``
        (less the tolerance) inside its boundary."""
        cs = self.constraints
        equalities = cs.d_eq - cs.E_eq @ x
        upper = self.upper - cs.E @ x
        solution = self.membership.solve(self.zeros, equalities, upper)
        return solution.solved and solution.violation <= FEASIBILITY_TOL

    def meets(self, z: np.ndarray) -> bool:
        """Whether ``z = (x, U)`` is finite and meets the constraints (untightened) to
        :data:`FEASIBILITY_TOL`."""
        if not np.all(np.isfinite(z)):
            return False
        return self.qp.violation(z, self.bounds) <= FEASIBILITY_TOL


@dataclass(frozen=True)
class StateProjection:
    """The closest state of X (5) to a measured one (see :meth:`FeasibleStateProjector.project`).

    Attributes:
        state: the projected state (world frame, 6,); equal to the measured one when it is in X.
        distance: weighted distance between them (0 when the measured state is feasible).
        position_shift: Euclidean shift of the CoM position [m].
        velocity_shift: Euclidean shift of the CoM velocity [m/s].
    """

    state: np.ndarray
    distance: float
    position_shift: float
    velocity_shift: float


class FeasibleStateProjector:
    """Closest point of X(phase) (5), the states from which the MPC of ``config`` is feasible.

    ``min ||W (x - x_measured)||^2 + eps ||U||^2  s.t.  E x + F U <= d, E_eq x + F_eq U = d_eq``, one
    QP (:class:`~humanoid_srf.dense_qp.DenseQP`) per phase (and per set of yaw increments when turning)
    over ``(x, U)``, on the very matrices of the MPC.  A robot tracking the plan imperfectly may
    measure a state just outside X (model mismatch); planning from its projection keeps every plan
    inside the certified set, and the distance says how far reality was from it.

    The inequality rows are tightened by ``margin`` [m] in the projection, so that a projected state is
    strictly inside X: on the boundary the MPC's feasible set is thin and its QP converges slowly.
    """

    def __init__(
        self,
        config: WalkingConfig,
        weights: tuple[float, float, float] = PROJECTION_WEIGHTS,
        margin: float = 1e-4,
    ) -> None:
        if len(weights) != 3 or min(weights) <= 0.0:
            raise ValueError(f"weights must be three numbers > 0, got {weights!r}")
        if margin < 0.0:
            raise ValueError(f"margin must be >= 0, got {margin}")
        self.margin = margin
        self.config = config
        self._w = np.tile(np.asarray(weights, dtype=float), 2)
        self._qps: dict[tuple[Phase, tuple[float, ...]], _ProjectionQP] = {}

    def _qp(self, phase: Phase, increments: tuple[float, ...] | None = None) -> _ProjectionQP:
        """The projection QP of ``phase`` and the yaw ``increments``, one DAQP workspace each (its
        matrices: the builder's rows next to the state columns)."""
        key = (phase, _increments(self.config, increments))
        if key not in self._qps:
            cs = _constraints(self.config, phase, key[1])
            n_u = cs.layout.size
            H = np.diag(np.r_[self._w, np.full(n_u, PROJECTION_U_WEIGHT)])
            qp = DenseQP(H, np.hstack([cs.E_eq, cs.F_eq]), np.hstack([cs.E, cs.F]))
            membership = DenseQP(np.eye(n_u) * PROJECTION_U_WEIGHT, cs.F_eq, cs.F)
            bounds = np.r_[cs.d_eq, cs.d]
            self._qps[key] = _ProjectionQP(cs, qp, cs.d - self.margin, np.zeros(n_u), bounds, membership)
        return self._qps[key]

    def project(
        self,
        x_world: np.ndarray,
        support_foot: np.ndarray,
        phase: Phase,
        yaw: float = 0.0,
        increments: tuple[float, ...] | None = None,
    ) -> StateProjection:
        """The state of X(phase) closest to ``x_world`` (world frame, support foot at ``support_foot``
        turned by ``yaw``, the predicted steps by the yaw ``increments``; None: straight).

        A state already ``margin`` inside X is returned unchanged, distance 0 (one QP over U alone
        decides it): the projection QP's small ``||U||^2`` regulariser would otherwise move it too.  A
        solve whose result does not meet the constraints is retried once in a fresh workspace (cold)
        and never returned.

        Raises:
            InfeasibleMPCError: when X(phase) is empty (no state at all admits a plan).
        """
        support_foot = np.asarray(support_foot, dtype=float)
        x_meas = support_frame_state(x_world, support_foot, yaw)
        entry = self._qp(phase, increments)
        if entry.contains(x_meas):
            return StateProjection(np.array(x_world, dtype=float), 0.0, 0.0, 0.0)
        cs = entry.constraints
        z = self._solve(cs, entry, x_meas)
        if not entry.meets(z):
            # A failed solve must not seed the next ones (they start from its working set): start afresh.
            del self._qps[(phase, cs.increments)]
            entry = self._qp(phase, increments)
            z = self._solve(cs, entry, x_meas)
        if not entry.meets(z):
            raise InfeasibleMPCError(x_world, support_foot, phase, infeasible_groups(cs, x_meas))
        x = z[:STATE_DIM]
        delta = x - x_meas
        return StateProjection(
            state=world_frame_state(x, support_foot, yaw),
            distance=float(np.sqrt(self._w @ delta**2)),
            position_shift=float(np.hypot(delta[0], delta[3])),
            velocity_shift=float(np.hypot(delta[1], delta[4])),
        )

    def _solve(self, cs: ConstraintSet, entry: _ProjectionQP, x_meas: np.ndarray) -> np.ndarray:
        """One solve of the projection QP ``entry`` towards ``x_meas`` (support frame): ``z = (x, U)``."""
        return entry.qp.solve(np.concatenate((-self._w * x_meas, entry.zeros)), cs.d_eq, entry.upper).x


def _read_only(array: np.ndarray) -> np.ndarray:
    """``array``, no longer writeable (it is shared by every plan of its phase)."""
    array.setflags(write=False)
    return array


def _increments(config: WalkingConfig, increments: tuple[float, ...] | None) -> tuple[float, ...]:
    """The yaw increments as a hashable tuple of m floats (zeros for None)."""
    if increments is None:
        return (0.0,) * config.mpc.steps
    return tuple(float(v) for v in increments)


@dataclass(frozen=True)
class _PhaseCost:
    """The cost (module docstring) at one phase, as the yaw increments enter it: ``H`` and ``G_x`` do
    not depend on them, and ``G_v`` and ``G_s`` are sums of fixed blocks turned by the feet's rotations.

    Attributes:
        H: the Hessian (n_U, n_U).
        G_x: the gradient's state part (n_U, 6).
        velocity: (m + 1, n_U, 2), column a of block j: the weighted residual rows ``w q`` of the
            velocity terms of axis a on foot j, summed (``c'_k - R_j v_ref``: ``G_v`` gets
            ``-velocity_j R_j``).
        steps: (m, n_U, 2), column a of block j: the weighted residual row of the pull of step j
            towards ``n_j`` along axis a (``s_j - s_{j-1} - Rbar_j n_j``, ``Rbar_j`` the mean rotation of
            feet j-1 and j).
        signs: (m,) the lateral side (+-1) of step j (``n_j = (v_x t_s, +-s + v_y t_s)``).
        commitment: (n_U, 2), the gradient of the committed step ``f`` (``-weight`` on the columns of
            ``s_1``): ``g`` gets ``commitment @ f`` (None: the phase has no commitment).
    """

    H: np.ndarray
    G_x: np.ndarray
    velocity: np.ndarray
    steps: np.ndarray
    signs: np.ndarray
    commitment: np.ndarray | None = None

    def gradients(
        self, thetas: tuple[float, ...], step_duration: float, lateral_step_gain: float = 1.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(G_v, G_s)`` of the gradient ``g = G_x x + G_v v + G_s s`` for the yaws ``thetas`` of the m
        predicted steps (support frame; zeros: exactly the unturned matrices, ``R = I``); the nominal
        step's lateral displacement is ``lateral_step_gain`` times ``v_y t_s``."""
        R = [rotation(t) for t in (0.0, *thetas)]
        G_v = -sum((block @ R[j] for j, block in enumerate(self.velocity)), np.zeros(self.velocity.shape[1:]))
        G_s = np.zeros(self.H.shape[0])
        reach = step_duration * np.diag([1.0, lateral_step_gain])
        for j, (block, sign) in enumerate(zip(self.steps, self.signs, strict=True), start=1):
            mean = (R[j - 1] + R[j]) / 2
            G_v = G_v - block @ mean @ reach
            G_s = G_s - sign * block @ mean[:, 1]
        return G_v, G_s


class WalkingMPC:
    """Receding-horizon walking MPC.  ``plan`` is called every sampling period T.

    Args:
        config: validated walking configuration.
        warm_start: start each solve of a phase from the working set of its previous solve (a hot
            start); False: every solve starts cold, in a fresh workspace.
        lateral_step_gain: ``k`` [-] of the nominal steps ``n_j = (v_x t_s, +-s + k v_y t_s)`` the cost
            pulls the steps towards (1, the default: the paper's nominal step of the command).  The
            CoP term of the cost pulls a sideways step in (a wide step asks for a larger CoM sway), so
            with k = 1 the MPC walks sideways well below its command;
            :func:`humanoid_srf.simulation.lateral_step_gain` computes the k with which the LIPM closed
            loop walks its lateral command (the walk's default).  Only the cost changes, never the
            constraints: the certificate does not depend on k.
        commitment: the cost's pin of the landing step over the last samples of a step
            (:class:`StepCommitment`; None: none).  A cost term: the certificate does not depend on it.
    """

    def __init__(
        self,
        config: WalkingConfig,
        warm_start: bool = True,
        lateral_step_gain: float = 1.0,
        commitment: StepCommitment | None = None,
    ) -> None:
        if not (math.isfinite(lateral_step_gain) and lateral_step_gain > 0.0):
            raise ValueError(f"lateral_step_gain must be a finite number > 0, got {lateral_step_gain}")
        self.config = config
        #: The pin of the landing step (:class:`StepCommitment`; none by default).
        self.commitment = commitment or StepCommitment()
        self.warm_start = warm_start
        self.lateral_step_gain = float(lateral_step_gain)
        self._phases: dict[tuple[Phase, tuple[float, ...]], _PhaseQP] = {}
        #: The part of each phase's cost the yaw increments do not change.
        self._costs: dict[Phase, _PhaseCost] = {}
        #: Number of solves DAQP did not accept, retried with proxsuite (diagnostics).
        self.fallbacks = 0
        N = config.mpc.horizon
        self._Phi, self._Gamma = state_prediction(config.mpc.sampling_time, N)
        layout = ULayout(N, config.mpc.steps)
        #: The predicted states (samples 0..N, support frame, flattened) are ``P_x x + P_U U``.
        P_x, P_U = np.zeros((N + 1, 6, 6)), np.zeros((N + 1, 6, layout.size))
        for axis in range(2):
            rows = slice(3 * axis, 3 * axis + 3)
            P_x[:, rows, rows] = self._Phi
            P_U[:, rows, layout.jerk(axis)] = self._Gamma
        self._P_x, self._P_U = P_x.reshape(-1, 6), P_U.reshape(-1, layout.size)
        #: Columns of U: the applied jerks, and the footsteps as (m, 2) (x, y).
        self._kappa = layout.kappa(switch=False)
        self._step_columns = np.stack([np.arange(layout.size)[layout.step(a)] for a in range(2)], axis=1)

    # ------------------------------------------------------------------------------------ QP data
    def _phase_qp(self, phase: Phase, increments: tuple[float, ...] | None = None) -> _PhaseQP:
        key = (phase, _increments(self.config, increments))
        if key not in self._phases:
            self._phases[key] = self._build_phase_qp(phase, key[1])
        return self._phases[key]

    def _build_phase_qp(self, phase: Phase, increments: tuple[float, ...]) -> _PhaseQP:
        cfg = self.config
        constraints = _constraints(cfg, phase, increments)
        if phase not in self._costs:
            self._costs[phase] = self._phase_cost(phase)
        cost = self._costs[phase]
        thetas = relative_yaws(increments)
        G_v, G_s = cost.gradients(thetas, cfg.mpc.step_duration, self.lateral_step_gain)
        return _PhaseQP(
            constraints=constraints,
            H=cost.H,
            G_x=cost.G_x,
            G_v=G_v,
            g_0=G_s * cfg.robot.feet_separation,
            G_s=G_s,
            qp=DenseQP(cost.H, constraints.F_eq, constraints.F),
            feet=_read_only(foot_indices(phase, cfg.mpc)),
            thetas=thetas,
            G_c=cost.commitment,
        )

    def _phase_cost(self, phase: Phase) -> _PhaseCost:
        """The residual rows ``r = Q U + R x (+ the reference)`` of the cost at ``phase``, weighted and
        summed into :class:`_PhaseCost`: velocity, CoP (relative to its foot) and jerk per axis and
        sample, then the pull of each step towards its nominal step."""
        cfg = self.config
        N, m, w = cfg.mpc.horizon, cfg.mpc.steps, cfg.mpc.weights
        layout = ULayout(N, m)
        feet = foot_indices(phase, cfg.mpc)[1:]  # the foot of each sample k = 1..N
        cop = cop_row(cfg.robot.omega)[0]  # the CoP (9) as a row on the axis state
        Q, R, W = [], [], []
        velocity, steps = np.zeros((m + 1, layout.size, 2)), np.zeros((m, layout.size, 2))
        for axis in range(2):
            cols, xs = layout.jerk(axis), slice(3 * axis, 3 * axis + 3)
            q_vel, q_cop, q_jerk = (np.zeros((N, layout.size)) for _ in range(3))
            r_vel, r_cop = np.zeros((N, 6)), np.zeros((N, 6))
            q_vel[:, cols], r_vel[:, xs] = self._Gamma[1:, 1, :], self._Phi[1:, 1, :]
            q_cop[:, cols], r_cop[:, xs] = cop @ self._Gamma[1:], cop @ self._Phi[1:]
            on_step = np.nonzero(feet >= 1)[0]
            q_cop[on_step, [layout.step_columns(int(feet[k]))[axis] for k in on_step]] -= 1.0
            q_jerk[:, cols] = np.eye(N)
            Q += [q_vel, q_cop, q_jerk]
            R += [r_vel, r_cop, np.zeros((N, 6))]
            W += [np.full(N, w.velocity), np.full(N, w.cop), np.full(N, w.jerk)]
            for j in range(m + 1):
                velocity[j, :, axis] = w.velocity * q_vel[feet == j].sum(axis=0)
            for j in range(1, m + 1):
                q = np.zeros((1, layout.size))
                q[0, layout.step_columns(j)[axis]] = 1.0
                if j >= 2:
                    q[0, layout.step_columns(j - 1)[axis]] = -1.0
                Q.append(q)
                R.append(np.zeros((1, 6)))
                W.append(np.array([w.footstep]))
                steps[j - 1, :, axis] = w.footstep * q[0]
        commitment = None
        if self.commitment.applies(phase, cfg.mpc.samples_per_step):
            commitment = np.zeros((layout.size, 2))
            for axis in range(2):
                q = np.zeros((1, layout.size))
                q[0, layout.step_columns(1)[axis]] = 1.0
                Q.append(q)
                R.append(np.zeros((1, 6)))
                W.append(np.array([self.commitment.weight]))
                commitment[:, axis] = -self.commitment.weight * q[0]
        Qm, Rm, Wv = np.vstack(Q), np.vstack(R), np.concatenate(W)
        signs = np.array([side.sign for side in foot_sides(phase, m + 1)[1:]], dtype=float)
        H = Qm.T @ (Wv[:, None] * Qm)
        G_x = Qm.T @ (Wv[:, None] * Rm)
        return _PhaseCost(H=H, G_x=G_x, velocity=velocity, steps=steps, signs=signs, commitment=commitment)

    # ------------------------------------------------------------------------------------- solve
    def reset(self) -> None:
        """Forget the working sets of the previous solves (the next solve of each phase starts cold)."""
        for data in self._phases.values():
            data.qp.reset()

    def nominal_separation(self, lateral_velocity: float) -> float:
        """:func:`nominal_separation` of this MPC's configuration and lateral step gain."""
        return nominal_separation(self.config, lateral_velocity, self.lateral_step_gain)

    def plan(
        self,
        x_world: np.ndarray,
        support_foot: np.ndarray,
        phase: Phase,
        velocity: np.ndarray,
        separation: float | None = None,
        support_yaw: float = 0.0,
        increments: tuple[float, ...] | None = None,
        probe: bool = False,
        committed_step: np.ndarray | None = None,
    ) -> MPCPlan:
        """Solve the MPC at ``phase`` from the CoM state ``x_world`` (6,) with the support foot at
        ``support_foot`` (2,), tracking the CoM velocity command ``velocity`` (2,), the nominal steps
        ``separation`` [m] apart laterally (None: ``robot.feet_separation``; see
        :meth:`nominal_separation`).  Turning: the support foot has the world yaw ``support_yaw``
        [rad], ``velocity`` is in its frame, and the predicted steps turn by the yaw ``increments``
        (:mod:`humanoid_srf.yaw`; None: straight).

        One DAQP solve (:class:`~humanoid_srf.dense_qp.DenseQP`), which detects an infeasible QP
        exactly.  ``probe=True`` is the walking loop's normal path: no fallback and no diagnosis when
        that solve is not accepted (the error's ``groups`` are then empty; the caller takes its fault
        path).  Otherwise a solve not accepted is retried with proxsuite, cold, to the acceptance
        tolerance, and an infeasible QP is diagnosed by an LP (:func:`infeasible_groups`).
        ``committed_step`` (2,) is the world point the landing step is pinned to at a phase of the
        :class:`StepCommitment` (ignored at the others).

        Raises:
            InfeasibleMPCError: when no U satisfies (10)-(13) from this state.
            ValueError: a phase with a commitment without ``committed_step``.
        """
        start = time.perf_counter()
        if not (np.all(np.isfinite(x_world)) and np.all(np.isfinite(velocity))):
            raise ValueError(f"the MPC needs a finite state and command, got {x_world} and {velocity}")
        support_foot = np.asarray(support_foot, dtype=float)
        x = support_frame_state(x_world, support_foot, support_yaw)
        data = self._phase_qp(phase, increments)
        cs = data.constraints
        offset = data.g_0 if separation is None else data.G_s * separation
        g = data.G_x @ x + data.G_v @ np.asarray(velocity, dtype=float) + offset
        if data.G_c is not None:
            if committed_step is None:
                raise ValueError(f"phase {phase.label()} pins the landing step: give committed_step")
            g = g + data.G_c @ (rotation(support_yaw).T @ (np.asarray(committed_step) - support_foot))
        upper = cs.d - cs.E @ x
        b_eq = cs.d_eq - cs.E_eq @ x
        solution = data.qp.solve(g, b_eq, upper, warm=self.warm_start)
        U, iterations = solution.x, solution.iterations
        solved = solution.solved and solution.violation <= FEASIBILITY_TOL
        if not solved and probe:
            raise InfeasibleMPCError(x_world, support_foot, phase, {})
        if not solved:
            # A numerical failure of the active set (or a thin feasible set on the boundary of X): solve
            # afresh with proxsuite, to the acceptance tolerance, before declaring infeasibility.
            self.fallbacks += 1
            fallback = _new_solver(data.H.shape[0], len(b_eq), len(upper), eps_abs=FEASIBILITY_TOL / 10)
            fallback.init(data.H, g, cs.F_eq, b_eq, cs.F, np.full_like(upper, -_INF), upper)
            U, solved, iterations = self._solve(fallback, data.qp, upper, b_eq)
        if not solved:
            raise InfeasibleMPCError(x_world, support_foot, phase, infeasible_groups(cs, x))
        elapsed = time.perf_counter() - start
        return self._make_plan(data, support_foot, support_yaw, x, U, elapsed, iterations)

    @staticmethod
    def _solve(
        solver: proxsuite.proxqp.dense.QP, qp: DenseQP, upper: np.ndarray, b_eq: np.ndarray
    ) -> tuple[np.ndarray, bool, int]:
        """One cold proxsuite solve: ``(U, solved, iterations)``; ``solved`` requires U to meet the
        constraints (the rows of the phase's ``qp``, at these bounds)."""
        solver.settings.initial_guess = proxsuite.proxqp.InitialGuess.NO_INITIAL_GUESS
        solver.solve()
        result = solver.results
        U = np.array(result.x)
        violation = qp.violation(U, np.concatenate([b_eq, upper]))
        solved = result.info.status in _ACCEPTED and violation <= FEASIBILITY_TOL
        return U, solved, int(result.info.iter)

    def _make_plan(
        self,
        data: _PhaseQP,
        support_foot: np.ndarray,
        support_yaw: float,
        x: np.ndarray,
        U: np.ndarray,
        seconds: float,
        iters: int,
    ) -> MPCPlan:
        cs = data.constraints
        states = (self._P_x @ x + self._P_U @ U).reshape(-1, 6)
        cop = state_cop(states, self.config.robot.omega)
        steps = U[self._step_columns]
        jerk = U[self._kappa]
        if support_yaw != 0.0:
            R = rotation(support_yaw)
            cop, steps, jerk = cop @ R.T, steps @ R.T, R @ jerk
        return MPCPlan(
            phase=cs.phase,
            support_foot=support_foot,
            jerk=jerk,
            U=U,
            states=world_frame_state(states, support_foot, support_yaw),
            cop=cop + support_foot,
            footsteps=steps + support_foot,
            foot_of_sample=data.feet,
            solve_seconds=seconds,
            iterations=iters,
            support_yaw=support_yaw,
            footstep_yaws=support_yaw + np.array(data.thetas),
            increments=cs.increments,
        )
