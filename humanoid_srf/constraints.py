"""The one constraint builder: (10)-(13) in the form (2), ``E x + F U <= d``.

Shared by the MPC (what is solved) and the feasibility verifier (what is certified).

Frame
    Everything is expressed in the frame of the current support foot (the paper's ``s_c = (0, 0)``):
    ``x`` is the CoM state relative to the current foot and the footsteps in ``U`` are relative to it.
    The matrices therefore depend only on the parameters and the :class:`~humanoid_srf.schedule.Phase`.

Layout of ``U`` (21), see :class:`ULayout`
    ``U = (u_x[0..N-1], u_y[0..N-1], s_x[1..m], s_y[1..m])``: the CoM jerks of both axes, then the
    predicted footsteps.  ``kappa = u_(i|i)`` (the applied control of Definition 1) is the first jerk of
    each axis, plus the first predicted footstep at a foot switch: that footstep becomes the new support
    foot, so it is applied to the system exactly then.

Choices the paper leaves open (each explicit: :mod:`humanoid_srf.params`, the docs' formulation page)
    * Samples carrying (10)-(11): ``mpc.constraint_samples``.  ``"0..N"`` (default) constrains the
      current CoP and CoM too.  ``"1..N"`` (the literal reading of (22)-(23)) leaves the direction
      ``(x, u_0) = t (-A^-1 B, 1)`` free in each axis: it changes nothing at sample 1 and later, so W and
      W_kappa are unbounded (a lineality space, hence no vertices); the verifier reports this.
    * (13) is one equation per axis: with (9), ``xi = p`` and ``xi' = omega (xi - p) = 0`` coincide.  It
      is written once per axis, in metres, as ``xi_N - p_N = 0``; the CoP ``p_N`` itself lies in the
      last support foot through (10) at k = N, so the terminal state is 0-step capturable.
    * C and S_j are the polygons of :class:`~humanoid_srf.params.RobotGeometry`, mirrored by the side
      of the foot they are relative to.

Turning (:mod:`humanoid_srf.yaw`)
    The yaw increments ``delta_1..delta_m`` of the predicted steps are decided before the QP, so every
    region keeps its shape and only turns: with ``theta_j`` the yaw of foot j in the support frame
    (``theta_0 = 0``) and ``R_j`` its rotation,

    * (10) of sample k on foot j: ``A_P R_j^T (p_k - s_j) <= b_P``;
    * (11) of sample k, rotated with the support foot of that sample: ``A_C R_j^T (c_k - s_j) <= b_C``;
    * (12), rotated with the previous foot: ``A_S R_{j-1}^T (s_j - s_{j-1}) <= b_S - t(delta_j)``, where
      ``t_r(delta) = max(0, h_{R(delta) P}(a_r) - h_P(a_r))`` (``h`` the support function, ``a_r`` row r
      of ``A_S``) on the no-crossing edges of S (0 on the others) shrinks S by how much farther the
      turned sole reaches towards the stance foot than the straight one: the no-crossing bound of S
      was drawn for parallel feet, so a turned foot (whose corners swing towards the other foot, toe or
      heel) keeps the same clearance.  The reach edges of S bound the foot centre and do not move.
    * at a switch the successor is re-expressed in the new foot's frame (:func:`successor_map`): the
      positions translated by ``-s_1``, then positions, velocities and accelerations rotated by
      ``-delta_1``, so ``M`` couples x and y.

    Zero increments give exactly today's matrices (no rotation is applied for an angle of exactly 0).

Equalities
    (13) is kept as equality rows ``E_eq x + F_eq U = d_eq`` for the QP;
    :meth:`ConstraintSet.as_inequalities` writes each as two inequality rows for the verifier.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from humanoid_srf.constraint_groups import (
    COM,
    CONSTRAINT_GROUPS,
    COP,
    STEP,
    TERMINAL,
    ConstraintGroup,
    constraint_group,
)
from humanoid_srf.lipm import (
    STATE_DIM,
    axis_dynamics,
    capture_point_row,
    cop_row,
    state_prediction,
    two_axis,
)
from humanoid_srf.params import Polygon, WalkingConfig
from humanoid_srf.schedule import (
    Phase,
    Side,
    TransitionKind,
    foot_indices,
    foot_sides,
    inserts_step,
    is_switch,
    next_phase,
    transition_kind,
)
from humanoid_srf.tightening import stage_margins
from humanoid_srf.yaw import advance_increments, relative_yaws, rotation


@dataclass(frozen=True)
class ULayout:
    """Column layout of ``U`` (21) for horizon ``N`` and ``m`` predicted steps."""

    horizon: int
    steps: int

    @property
    def size(self) -> int:
        return 2 * self.horizon + 2 * self.steps

    def jerk(self, axis: int) -> slice:
        """Columns of the CoM jerks ``u_0..u_{N-1}`` of axis 0 (x) or 1 (y)."""
        return slice(axis * self.horizon, (axis + 1) * self.horizon)

    def step(self, axis: int) -> slice:
        """Columns of the footstep coordinates ``s_1..s_m`` of axis 0 (x) or 1 (y)."""
        start = 2 * self.horizon + axis * self.steps
        return slice(start, start + self.steps)

    def step_columns(self, j: int) -> tuple[int, int]:
        """Columns ``(x, y)`` of predicted footstep ``j >= 1``."""
        return (2 * self.horizon + j - 1, 2 * self.horizon + self.steps + j - 1)

    def kappa(self, switch: bool) -> np.ndarray:
        """Columns of U forming kappa = u_(i|i): both first jerks, plus footstep 1 at a switch."""
        jerks = [0, self.horizon]
        return np.array(jerks + list(self.step_columns(1)) if switch else jerks)

    def axis_columns(self, axis: int) -> np.ndarray:
        """All columns of U that belong to one axis (for decoupled, per-axis problems)."""
        return np.r_[np.arange(self.size)[self.jerk(axis)], np.arange(self.size)[self.step(axis)]]


@dataclass(frozen=True)
class ConstraintSet:
    """Constraints (2) at one phase: ``E x + F U <= d`` and ``E_eq x + F_eq U = d_eq``.

    ``groups[r]`` / ``eq_groups[r]`` name the group of each row (the
    :attr:`~humanoid_srf.constraint_groups.ConstraintGroup.name` of a group of
    :data:`~humanoid_srf.constraint_groups.CONSTRAINT_GROUPS`) and ``samples[r]`` the prediction
    sample (or footstep index for :data:`~humanoid_srf.constraint_groups.STEP`) it comes from;
    ``increments`` are the yaw increments of the m predicted steps the rows were built for
    (:mod:`humanoid_srf.yaw`; zeros when walking straight).
    """

    phase: Phase
    layout: ULayout
    E: np.ndarray
    F: np.ndarray
    d: np.ndarray
    E_eq: np.ndarray
    F_eq: np.ndarray
    d_eq: np.ndarray
    groups: tuple[str, ...]
    samples: tuple[int, ...]
    eq_groups: tuple[str, ...]
    increments: tuple[float, ...] = ()

    def as_inequalities(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(E, F, d)`` with every equality written as two inequality rows (``<=`` and ``>=``)."""
        return (
            np.vstack([self.E, self.E_eq, -self.E_eq]),
            np.vstack([self.F, self.F_eq, -self.F_eq]),
            np.concatenate([self.d, self.d_eq, -self.d_eq]),
        )

    def inequality_groups(self) -> tuple[str, ...]:
        """Group names of the rows of :meth:`as_inequalities`."""
        return self.groups + self.eq_groups + self.eq_groups

    def present_groups(self) -> tuple[ConstraintGroup, ...]:
        """The groups that have rows here, in the order of
        :data:`~humanoid_srf.constraint_groups.CONSTRAINT_GROUPS` (raises
        :class:`~humanoid_srf.constraint_groups.UnknownConstraintGroupError` for a row of a group
        that is not registered)."""
        names = set(self.groups) | set(self.eq_groups)
        for name in sorted(names):
            constraint_group(name)
        return tuple(group for group in CONSTRAINT_GROUPS if group.name in names)

    def violation(self, x: np.ndarray, U: np.ndarray) -> dict[str, float]:
        """Largest violation of each group present (by name) by ``(x, U)`` (<= 0 when satisfied),
        in metres."""
        E, F, d = self.as_inequalities()
        residual = E @ x + F @ U - d
        names = np.array(self.inequality_groups())
        return {g.name: float(residual[names == g.name].max()) for g in self.present_groups()}


def sole_region(config: WalkingConfig, side: Side) -> Polygon:
    """P of (10) for a foot of the given side."""
    return _sided(config.robot.sole, side)


def com_region(config: WalkingConfig, side: Side) -> Polygon:
    """C of (11) relative to a support foot of the given side."""
    return _sided(config.robot.com_region, side)


def step_region(config: WalkingConfig, from_side: Side) -> Polygon:
    """S_j of (12): the next footstep relative to a foot of side ``from_side``."""
    return _sided(config.robot.step_region, from_side)


def _sided(polygon: Polygon, side: Side) -> Polygon:
    """Regions are written for the right foot; mirror them for the left."""
    return polygon if side is Side.RIGHT else polygon.mirrored()


def constraint_samples(config: WalkingConfig) -> range:
    N = config.mpc.horizon
    return range(0, N + 1) if config.mpc.constraint_samples == "0..N" else range(1, N + 1)


def build_constraints(
    config: WalkingConfig, phase: Phase, increments: tuple[float, ...] | None = None
) -> ConstraintSet:
    """Constraints (10)-(13) at ``phase``, in the support frame, as :class:`ConstraintSet`.

    ``increments``: yaw increments of the m predicted steps (:mod:`humanoid_srf.yaw`; None: straight).
    Rows per group (``R_j`` the rotation of foot j, the identity without turning; module docstring):
        cop (10): ``A_P R_j^T (p_k - s_j(k)) <= b_P - mu_k`` per constraint sample k, ``p_k = C_0 x_k`` (9);
        com (11): ``A_C R_j^T (c_k - s_j(k)) <= b_C - mu_k`` likewise (``mu_k``: the tightening of
        :mod:`~humanoid_srf.tightening`, 0 for the nominal D = 0, on the turned normals);
        step (12): ``A_S R_{j-1}^T (s_j - s_{j-1}) <= b_S - t(delta_j)`` for j = 1..m (``s_0 = 0``);
        terminal (13): ``xi_N - p_N = 0`` per axis, or the CoM at rest (:func:`terminal_rows`).

    The straight blocks of a phase (:func:`_phase_blocks`) are computed once and cached; the yaw
    increments only turn their regions, so a new set of increments costs a few small products.
    """
    increments = _checked_increments(config, increments)
    thetas = (0.0, *relative_yaws(increments))
    blocks, (E_eq, F_eq, eq_groups), layout = _phase_blocks(config, phase)
    margins = stage_margins(config, phase)
    # The yaw of the frame each transition's error is measured in: the support foot of its sample.
    frames = np.array([thetas[foot] for foot in foot_indices(phase, config.mpc)])
    rows_E, rows_F, rows_d = [], [], []
    groups: list[str] = []
    samples: list[int] = []
    for block in blocks:
        A, b = block.A, block.b
        if block.step:  # (12): S moved in by the extra reach of the turned sole
            b = turned_step_region(config, block.side, increments[block.step - 1]).b_array
        theta = thetas[block.foot]
        if theta != 0.0:  # the region turns with its foot: A R^T
            A = A @ rotation(theta).T
        if margins is not None and block.group.tightened is not None:  # (10)-(11) tightened for D
            b = b - margins.row_margins(block.group, block.index, A, frames[1 : block.index + 1])
        rows_E.append(A @ block.Ex)
        rows_F.append(A @ block.Fu)
        rows_d.append(b)
        groups.extend([block.group.name] * len(b))
        samples.extend([block.index] * len(b))
    return ConstraintSet(
        phase=phase,
        layout=layout,
        E=np.vstack(rows_E),
        F=np.vstack(rows_F),
        d=np.concatenate(rows_d),
        E_eq=E_eq,
        F_eq=F_eq,
        d_eq=np.zeros(len(eq_groups)),
        groups=tuple(groups),
        samples=tuple(samples),
        eq_groups=eq_groups,
        increments=increments,
    )


@dataclass(frozen=True)
class _Block:
    """Rows ``A (Ex x + Fu U) <= b`` of one region at one sample (or step), before turning.

    ``group``: the constraint group of the rows; ``foot``: the foot whose yaw turns the region;
    ``step``: the footstep index j of a (12) block (0 for the others); ``side``: the side of the foot
    (12) is relative to."""

    group: ConstraintGroup
    index: int
    foot: int
    step: int
    side: Side
    A: np.ndarray
    b: np.ndarray
    Ex: np.ndarray
    Fu: np.ndarray


@functools.lru_cache(maxsize=512)
def _phase_blocks(
    config: WalkingConfig, phase: Phase
) -> tuple[tuple[_Block, ...], tuple[np.ndarray, np.ndarray, tuple[str, ...]], ULayout]:
    """The straight blocks of (10)-(12) at ``phase``, the terminal rows (13) and the layout (cached:
    the arrays are shared, never modified)."""
    mpc, robot = config.mpc, config.robot
    N, m = mpc.horizon, mpc.steps
    layout = ULayout(N, m)
    Phi, Gamma = state_prediction(mpc.sampling_time, N)
    feet = foot_indices(phase, mpc)
    sides = foot_sides(phase, m + 1)

    def point(row: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(2 x 6 on x, 2 x nU on U) of the 2-D point ``row @ state_k`` (both axes)."""
        Ex = np.zeros((2, STATE_DIM))
        Fu = np.zeros((2, layout.size))
        for axis in range(2):
            Ex[axis, 3 * axis : 3 * axis + 3] = row @ Phi[k]
            Fu[axis, layout.jerk(axis)] = row @ Gamma[k]
        return Ex, Fu

    def footstep(j: int) -> np.ndarray:
        """2 x nU map from U to footstep j (zero for the current foot j = 0)."""
        S = np.zeros((2, layout.size))
        if j >= 1:
            S[[0, 1], list(layout.step_columns(j))] = 1.0
        return S

    blocks: list[_Block] = []
    cop, pos = cop_row(robot.omega)[0], np.array([1.0, 0.0, 0.0])
    for group, row, region_of in ((COP, cop, sole_region), (COM, pos, com_region)):
        for k in constraint_samples(config):
            j = int(feet[k])
            Ex, Fu = point(row, k)
            region = region_of(config, sides[j])
            blocks.append(
                _Block(group, k, j, 0, sides[j], region.A_array, region.b_array, Ex, Fu - footstep(j))
            )
    for j in range(1, m + 1):
        region = step_region(config, sides[j - 1])
        Fu = footstep(j) - footstep(j - 1)
        zero = np.zeros((2, STATE_DIM))
        blocks.append(_Block(STEP, j, j - 1, j, sides[j - 1], region.A_array, region.b_array, zero, Fu))
    return tuple(blocks), terminal_rows(config, point), layout


def _checked_increments(config: WalkingConfig, increments: tuple[float, ...] | None) -> tuple[float, ...]:
    """``increments`` as a tuple of m finite floats (zeros for None)."""
    m = config.mpc.steps
    if increments is None:
        return (0.0,) * m
    values = tuple(float(v) for v in increments)
    if len(values) != m or not all(np.isfinite(values)):
        raise ValueError(f"increments must be m = {m} finite yaw increments [rad], got {increments!r}")
    return values


@functools.lru_cache(maxsize=1024)
def turned_step_region(config: WalkingConfig, from_side: Side, increment: float) -> Polygon:
    """S_j of (12) for a step turned by ``increment`` [rad] relative to the foot of side ``from_side``:
    each no-crossing edge ``a_r p <= b_r`` (:func:`no_crossing_edges`) moved in by
    ``max(0, h_{R P}(a_r) - h_P(a_r))`` (``P`` the sole of the new foot, ``h`` its support function),
    the extra reach of the turned sole towards the stance foot along that normal.  The other edges
    bound the reach of the leg, i.e. where the foot *centre* may go, which turning the sole about that
    centre does not change: they stay (moving them in as well breaks (6) at the new-step transitions
    of an outward first step, ``benchmarks/outward_yaw.py``).  ``increment == 0`` is
    :func:`step_region` itself."""
    region = step_region(config, from_side)
    if increment == 0.0:
        return region
    sole = sole_region(config, from_side.other).vertices()
    A = region.A_array
    straight = (A @ sole.T).max(axis=1)
    turned = (A @ (sole @ rotation(increment).T).T).max(axis=1)
    shrink = np.where(no_crossing_edges(region), np.maximum(0.0, turned - straight), 0.0)
    return Polygon(A=region.A, b=tuple(float(v) for v in region.b_array - shrink))


def no_crossing_edges(region: Polygon) -> np.ndarray:
    """Which edges of a step region S (relative to the stance foot) are no-crossing bounds: those the
    stance foot's own centre violates (``b_r < 0``), i.e. the edges between the new foot and the stance
    foot (for the rectangles of the presets, the inner lateral edge ``y >= width + gap``)."""
    return region.b_array < 0.0


def terminal_rows(
    config: WalkingConfig, point: Callable[[np.ndarray, int], tuple[np.ndarray, np.ndarray]]
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Equality rows ``E_eq x + F_eq U = 0`` of the terminal constraint at sample N.

    ``"capture_point"`` (13): ``xi_N - p_N = 0`` per axis.  ``"rest"``: ``c'_N = 0`` and ``c''_N = 0``
    per axis, which implies (13) and is invariant under (15) with zero jerk.
    """
    N, omega = config.mpc.horizon, config.robot.omega
    if config.mpc.terminal == "capture_point":
        rows = [capture_point_row(omega)[0] - cop_row(omega)[0]]
    else:
        rows = [np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])]
    blocks = [point(row, N) for row in rows]
    return (
        np.vstack([Ex for Ex, _ in blocks]),
        np.vstack([Fu for _, Fu in blocks]),
        (TERMINAL.name,) * (2 * len(rows)),
    )


@functools.lru_cache(maxsize=256)
def variable_bounds(config: WalkingConfig, phase: Phase) -> np.ndarray | None:
    """``zmax``: a bound ``|z_j| <= zmax_j`` on every coordinate of ``z = (x, U)`` valid on the whole
    feasible set W (3) of ``phase``, whatever the yaw increments and the tightening, derived from the
    regions alone (None when some sample carries no CoP or CoM row, ``"1..N"``).

    With ``r_P, r_C, r_S`` the largest distance of a vertex of P, C, S from the origin (a turned region
    has the same, a tightened one a smaller), footstep j lies within ``j r_S`` of the support foot,
    ``c_k`` within ``r_C`` and ``p_k`` within ``r_P`` of the foot carrying sample k (rows (10)-(11) at
    every k = 0..N), so ``|c''_k| = omega^2 |c_k - p_k| <= omega^2 (r_C + r_P)`` (9), the jerk
    ``|u_k| = |c''_(k+1) - c''_k| / T`` and, from (15), ``|c'_k| <= (|c_(k+1)| + |c_k| + T^2/2 |c''_k| +
    T^3/6 |u_k|) / T``.  The verifier's rigorous LP bounds (:mod:`~humanoid_srf.feasibility.lifted`)
    multiply it by the dual residuals (~1e-16), so a loose box costs nothing, and no LP is spent on it.
    Cached (read-only)."""
    if config.mpc.constraint_samples != "0..N":
        return None
    mpc, omega = config.mpc, config.robot.omega
    N, m, T = mpc.horizon, mpc.steps, mpc.sampling_time
    radius = {
        name: float(np.max(np.linalg.norm(polygon.vertices(), axis=1)))
        for name, polygon in (
            ("P", config.robot.sole),
            ("C", config.robot.com_region),
            ("S", config.robot.step_region),
        )
    }
    feet = foot_indices(phase, mpc)
    position = feet * radius["S"] + radius["C"]  # |c_k|, k = 0..N
    acceleration = omega**2 * (radius["C"] + radius["P"])
    jerk = 2.0 * acceleration / T
    velocity = (position[1] + position[0] + T**2 / 2 * acceleration + T**3 / 6 * jerk) / T
    layout = ULayout(N, m)
    zmax = np.zeros(STATE_DIM + layout.size)
    for axis in range(2):
        zmax[3 * axis : 3 * axis + 3] = (position[0], velocity, acceleration)
        zmax[STATE_DIM + np.arange(layout.size)[layout.jerk(axis)]] = jerk
        zmax[STATE_DIM + np.arange(layout.size)[layout.step(axis)]] = radius["S"] * np.arange(1, m + 1)
    zmax.setflags(write=False)
    return zmax


@dataclass(frozen=True)
class Transition:
    """One transition ``t -> t+1`` of Definition 1.

    ``x_next = M @ concat(x, kappa) + c`` with ``kappa = U[kappa_idx]``; at a switch the successor is
    re-expressed in the frame of the new support foot (``c_next = A x + B u - s_1`` on positions).
    """

    current: ConstraintSet
    following: ConstraintSet
    kind: TransitionKind
    new_step: bool
    kappa_idx: np.ndarray
    M: np.ndarray
    c: np.ndarray

    @property
    def phase(self) -> Phase:
        return self.current.phase

    def successor(self, x: np.ndarray, kappa: np.ndarray) -> np.ndarray:
        return self.M @ np.concatenate([x, kappa]) + self.c


def successor_map(config: WalkingConfig, switch: bool, yaw: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """``(M, c)`` of ``x_next = M @ concat(x, kappa) + c`` (1) with kappa of :meth:`ULayout.kappa`.

    At a switch onto a foot turned by ``yaw`` [rad] (its increment ``delta_1``), the successor is
    translated by ``-s_1`` and then rotated by ``-yaw`` (positions, velocities and accelerations of
    both axes): ``M`` couples x and y unless ``yaw == 0``."""
    A0, B0 = axis_dynamics(config.mpc.sampling_time)
    A, B = two_axis(A0), two_axis(B0)
    blocks = [A, B]
    if switch:
        shift = np.zeros((STATE_DIM, 2))
        shift[0, 0] = shift[3, 1] = -1.0
        blocks.append(shift)
    M = np.hstack(blocks)
    if switch and yaw != 0.0:
        M = state_rotation(-yaw) @ M
    return M, np.zeros(STATE_DIM)


def state_rotation(theta: float) -> np.ndarray:
    """6 x 6 rotation by ``theta`` of a state in the layout (16): position, velocity and acceleration
    each rotate as 2-D vectors."""
    return np.kron(rotation(theta), np.eye(3))


def build_transition(
    config: WalkingConfig,
    phase: Phase,
    walking: bool = True,
    increments: tuple[float, ...] | None = None,
    entering: float | None = None,
) -> Transition:
    """The transition from ``phase`` to the next phase (walking: new steps keep entering the horizon).

    ``increments``: the yaw increments of the m predicted steps at ``phase`` (None: straight).  Those
    at the next phase follow by :func:`humanoid_srf.yaw.advance_increments`: shifted at a switch, and
    ``entering`` (None: unchanged) for the step entering the horizon.  So
    ``increments = constant_increments(mpc, d)`` gives the time-invariant turning cycle of increment d,
    and ``entering = d'`` at a new-step transition the change to the level d' of Theta.
    """
    mpc = config.mpc
    increments = _checked_increments(config, increments)
    following_phase = next_phase(phase, mpc, walking)
    switch = is_switch(phase, following_phase)
    current = build_constraints(config, phase, increments)
    following_increments = advance_increments(increments, phase, mpc, walking, entering)
    M, c = successor_map(config, switch, increments[0] if switch else 0.0)
    return Transition(
        current=current,
        following=build_constraints(config, following_phase, following_increments),
        kind=transition_kind(phase, mpc, walking),
        new_step=inserts_step(phase, mpc, walking),
        kappa_idx=current.layout.kappa(switch),
        M=M,
        c=c,
    )
