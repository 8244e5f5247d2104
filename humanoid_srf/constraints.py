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

Choices the paper leaves open (each explicit, see :mod:`humanoid_srf.params` and the README)
    * Samples carrying (10)-(11): ``mpc.constraint_samples``.  ``"0..N"`` (default) constrains the
      current CoP and CoM too.  ``"1..N"`` (the literal reading of (22)-(23)) leaves the direction
      ``(x, u_0) = t (-A^-1 B, 1)`` free in each axis: it changes nothing at sample 1 and later, so W and
      W_kappa are unbounded (a lineality space, hence no vertices); the verifier reports this.
    * (13) is one equation per axis: with (9), ``xi = p`` and ``xi' = omega (xi - p) = 0`` coincide.  It
      is written once per axis, in metres, as ``xi_N - p_N = 0``; the CoP ``p_N`` itself lies in the
      last support foot through (10) at k = N, so the terminal state is 0-step capturable.
    * C and S_j are the polygons of :class:`~humanoid_srf.params.RobotGeometry`, mirrored by the side
      of the foot they are relative to.

Equalities
    (13) is kept as equality rows ``E_eq x + F_eq U = d_eq`` for the QP;
    :meth:`ConstraintSet.as_inequalities` writes each as two inequality rows for the verifier.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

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

#: Constraint groups, in the order their rows appear; the equation of the paper each one implements.
GROUPS = {"cop": "(10)", "com": "(11)", "step": "(12)", "terminal": "(13)"}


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

    ``groups[r]`` / ``eq_groups[r]`` name the group of each row (a key of :data:`GROUPS`) and
    ``samples[r]`` the prediction sample (or footstep index for ``"step"``) it comes from.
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

    def violation(self, x: np.ndarray, U: np.ndarray) -> dict[str, float]:
        """Largest violation of each group by ``(x, U)`` (<= 0 when satisfied), in metres."""
        E, F, d = self.as_inequalities()
        residual = E @ x + F @ U - d
        names = np.array(self.inequality_groups())
        return {g: float(residual[names == g].max()) for g in GROUPS if np.any(names == g)}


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


def build_constraints(config: WalkingConfig, phase: Phase) -> ConstraintSet:
    """Constraints (10)-(13) at ``phase``, in the support frame, as :class:`ConstraintSet`.

    Rows per group:
        cop (10): ``A_P (p_k - s_j(k)) <= b_P - mu_k`` per constraint sample k, ``p_k = C_0 x_k`` (9);
        com (11): ``A_C (c_k - s_j(k)) <= b_C - mu_k`` likewise (``mu_k``: :mod:`~humanoid_srf.tightening`);
        step (12): ``A_S (s_j - s_{j-1}) <= b_S`` for j = 1..m (``s_0 = 0``, the current foot);
        terminal (13): ``xi_N - p_N = 0`` per axis, or the CoM at rest (equality rows, see
        :func:`terminal_rows`).
    """
    mpc, robot = config.mpc, config.robot
    N, m = mpc.horizon, mpc.steps
    layout = ULayout(N, m)
    omega = robot.omega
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

    rows_E: list[np.ndarray] = []
    rows_F: list[np.ndarray] = []
    rows_d: list[np.ndarray] = []
    groups: list[str] = []
    samples: list[int] = []

    margins = stage_margins(config)

    def add(name: str, index: int, region: Polygon, Ex: np.ndarray, Fu: np.ndarray) -> None:
        A, b = region.A_array, region.b_array
        rows_E.append(A @ Ex)
        rows_F.append(A @ Fu)
        rows_d.append(b if margins is None or name == "step" else b - margins.row_margins(name, index, A))
        groups.extend([name] * len(b))
        samples.extend([index] * len(b))

    cop, pos = cop_row(omega)[0], np.array([1.0, 0.0, 0.0])
    for name, row, region_of in (("cop", cop, sole_region), ("com", pos, com_region)):
        for k in constraint_samples(config):
            j = int(feet[k])
            Ex, Fu = point(row, k)
            add(name, k, region_of(config, sides[j]), Ex, Fu - footstep(j))
    for j in range(1, m + 1):
        add(
            "step",
            j,
            step_region(config, sides[j - 1]),
            np.zeros((2, STATE_DIM)),
            footstep(j) - footstep(j - 1),
        )

    E_eq, F_eq, eq_groups = terminal_rows(config, point)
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
    )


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
        ("terminal",) * (2 * len(rows)),
    )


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


def successor_map(config: WalkingConfig, switch: bool) -> tuple[np.ndarray, np.ndarray]:
    """``(M, c)`` of ``x_next = M @ concat(x, kappa) + c`` (1) with kappa of :meth:`ULayout.kappa`."""
    A0, B0 = axis_dynamics(config.mpc.sampling_time)
    A, B = two_axis(A0), two_axis(B0)
    blocks = [A, B]
    if switch:
        shift = np.zeros((STATE_DIM, 2))
        shift[0, 0] = shift[3, 1] = -1.0
        blocks.append(shift)
    return np.hstack(blocks), np.zeros(STATE_DIM)


def build_transition(config: WalkingConfig, phase: Phase, walking: bool = True) -> Transition:
    """The transition from ``phase`` to the next phase (walking: new steps keep entering the horizon)."""
    following_phase = next_phase(phase, config.mpc, walking)
    switch = is_switch(phase, following_phase)
    current = build_constraints(config, phase)
    M, c = successor_map(config, switch)
    return Transition(
        current=current,
        following=build_constraints(config, following_phase),
        kind=transition_kind(phase, config.mpc, walking),
        new_step=inserts_step(phase, config.mpc, walking),
        kappa_idx=current.layout.kappa(switch),
        M=M,
        c=c,
    )
