"""The command envelope: the steady CoM velocities ``v = (vx, vy)`` [m/s] the walking MPC can sustain.

Steady walking at ``v`` alternates a left step ``d1 = (dx1, dy1)`` from right support, ``d1 in S``
(``robot.step_region``), and a right step ``M d2`` from left support, ``d2 in S``, ``M = diag(1, -1)``
(S mirrored); two steps last ``2 t_s`` (``mpc.step_duration``) and carry the robot by ``2 t_s v``.  The
bounds below are written for that gait, ``C = robot.com_region``, ``delta = robot.feet_separation``,
``T = mpc.sampling_time``; ``(+)`` is the Minkowski sum.

1. **Step region** (exact upper bound)::

       V_S = (S (+) M S) / (2 t_s)

   since ``v = (d1 + M d2) / (2 t_s)``.  For a rectangle ``S = [x_lo, x_hi] x [y_lo, y_hi]``::

       x_lo / t_s <= vx <= x_hi / t_s,    |vy| <= (y_hi - y_lo) / (2 t_s)

   (sideways, the trailing step is at the no-crossing bound ``y_lo`` and the leading one at ``y_hi``).
   ``hrp2`` (Table I): ``|vx| <= 0.15 / 0.8 = 0.1875``, ``|vy| <= 0.12 / 1.6 = 0.075`` m/s.

2. **CoM region, continuous time** (a rough bound, *not* used): at the switch the CoM lies in C of the
   old foot and in C of the new one, so a step is in ``D = C (+) (-M C)`` and ``v`` in
   ``((S & D) (+) M (S & D)) / (2 t_s)``; for ``C = [-cx, cx] x [-cy, cy]``: ``|dx| <= 2 cx``, i.e.
   ``|vx| <= 2 cx / t_s`` (the CoM passes over the support foot, ``|vx| t_s / 2 <= cx``), and
   ``|dy| <= 2 cy``.  The MPC constrains the CoM at the samples only (11): between the last sample on
   the old foot and the first on the new one the CoM moves by ``c(t_sw) - c(t_sw - T)``, so the
   sampled bound is looser by that displacement.  For ``talos`` (``2 cy = 0.24 < y_hi = 0.2456``) the
   continuous bound caps ``vy`` at 0.0535 m/s, and the LIPM closed loop walks 0.057 m/s: the sampled
   bound (3) is the one that holds.

3. **Sampled steady gait** (exact; this is the envelope): ``v`` is sustainable iff a two-step periodic
   solution of the sampled LIPM (15) exists -- ``x_{2P} = x_0`` shifted by ``d1 + M d2``,
   ``P = t_s / T`` -- with the CoP (10) in the sole, the CoM (11) in C at every sample, both steps in
   S (12), and every state of the orbit in X (5) at its phase, i.e. the MPC (with its horizon, its
   steps and its terminal constraint (13)) is feasible all along.  This set is the projection on ``v``
   of a polytope: a convex polygon, computed exactly by linear programs (support points along the
   outward normals of the current polygon until no edge moves).  It is contained in (1), and equal to
   it when C, P and the horizon do not bind (both presets).

4. **Nominal step** (not a bound on what is sustainable; a bound on what is *tracked*): the cost
   pulls each step towards ``n_j = (v_x t_s, +-delta + v_y t_s)``, a pair symmetric about ``delta``,
   feasible for ``v`` in ``((S - (0, delta)) & M (S - (0, delta))) / t_s``; for a rectangle
   ``|vy| <= min(y_hi - delta, delta - y_lo) / t_s``.  When S is symmetric about ``delta`` (both
   presets) this is (1).  When it is not, the LIPM closed loop still *reaches* (1) under a large
   enough command (S ``y in [0.18, 0.26]``, ``delta = 0.2``: 0.05 m/s walked where the nominal pair
   says 0.025), but beyond (4) it walks well below its command (the nominal trailing step leaves S):
   S ``y in [0.1544, 0.4211]`` on ``talos``, footstep weight 1000, 0.15 m/s commanded: 0.103 m/s
   walked with ``delta = 0.2``, 0.150 with ``delta = 0.288`` (the middle of S).  Independently, the
   cost's velocity term penalises the lateral sway and so prefers the narrowest stance: with the
   presets' weights the MPC walks sideways about 0.56 (``talos``) and 0.64 (``hrp2``) of its command;
   a footstep weight of 1000 brings it to 1.  Both are gains of the cost, not bounds of the envelope.

The walk keeps a margin inside the border: it saturates commands to ``walk_fraction`` times the border
(:data:`WALK_FRACTION`), scaling them towards the origin along their own direction.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.optimize import linprog

from humanoid_srf.constraints import build_constraints, com_region, sole_region, step_region
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.lipm import STATE_DIM, cop_row, state_prediction
from humanoid_srf.mpc import nominal_separation
from humanoid_srf.params import ConfigError, Polygon, WalkingConfig
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.tolerances import ROUNDING_TOL, STRICT_LP_TOL

WALK_FRACTION = 0.9
"""Default fraction (dimensionless, of the border's distance from the origin in each direction) the walk
saturates commands to.  At the border the steps sit on the bounds of S and the MPC has no room left to
correct a disturbance (or the servo lag of the full robot); 0.9 keeps 10 % of every directional limit
(0.044 m/s forward for ``talos``) and is walked at >= 90 % of the command by the LIPM closed loop."""

#: The 8 directions of :meth:`CommandEnvelope.limits`: name -> (x, y), normalised.
DIRECTIONS: dict[str, tuple[float, float]] = {
    name: (x / math.hypot(x, y), y / math.hypot(x, y))
    for name, (x, y) in {
        "forward": (1.0, 0.0),
        "forward_left": (1.0, 1.0),
        "left": (0.0, 1.0),
        "backward_left": (-1.0, 1.0),
        "backward": (-1.0, 0.0),
        "backward_right": (-1.0, -1.0),
        "right": (0.0, -1.0),
        "forward_right": (1.0, -1.0),
    }.items()
}

#: Geometric tolerance [m/s] of the polygon computations (LP accuracy is ~1e-9).
_TOL = 1e-7
#: A rate or an edge length below this counts as zero (a direction parallel to an edge, a repeated
#: vertex): far below any velocity [m/s] or length [m] the envelope resolves.
_NONZERO = 1e-15
#: Resolution [m/s] of the bisection of the nominal-step bound (4).
_BISECTION_TOL = 1e-6
#: Relative shrink [-] of the orbit's vertices before the feasibility LPs of the full set, so that they
#: lie strictly inside and the LP's tolerance does not decide.
_INSIDE_SHRINK = 1e-9
#: HiGHS's options for the LPs of the steady gait: its strict feasibility tolerances.
_STRICT_LP_OPTIONS = dict.fromkeys(
    ("primal_feasibility_tolerance", "dual_feasibility_tolerance"), STRICT_LP_TOL
)


class EnvelopeError(HumanoidSRFError, ValueError):
    """The configuration admits no steady walking around standing still (empty or degenerate envelope)."""


@dataclass(frozen=True, eq=False)
class CommandEnvelope:
    """The steady CoM velocity commands the MPC can sustain (see the module docstring).

    Attributes:
        vertices: (k, 2) counter-clockwise polygon in (vx, vy) [m/s], the border; contains the origin
            strictly.
        walk_fraction: the walk saturates commands to this fraction of the border (the margin it keeps
            inside), dimensionless in (0, 1].
    """

    vertices: np.ndarray
    walk_fraction: float = WALK_FRACTION

    def __post_init__(self) -> None:
        vertices = np.array(self.vertices, dtype=float).reshape(-1, 2)
        vertices.setflags(write=False)
        object.__setattr__(self, "vertices", vertices)
        if not (0.0 < self.walk_fraction <= 1.0):
            raise ConfigError("walk_fraction", f"must be in (0, 1], got {self.walk_fraction}")
        b = self._halfplanes[1]
        if len(b) < 3 or np.min(b) <= _TOL:
            raise EnvelopeError("the envelope must be a polygon containing the origin (standing) strictly")

    @functools.cached_property
    def _halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(A, b)`` of the border, ``A v <= b`` with unit rows (computed once)."""
        return _h_form(self.vertices)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CommandEnvelope):
            return NotImplemented
        return self.walk_fraction == other.walk_fraction and np.array_equal(self.vertices, other.vertices)

    def __hash__(self) -> int:
        return hash((self.vertices.tobytes(), self.walk_fraction))

    def radius(self, direction: np.ndarray) -> float:
        """Largest speed [m/s] of the border along ``direction`` (any non-zero vector)."""
        u = np.asarray(direction, dtype=float)
        norm = float(np.linalg.norm(u))
        if not (np.isfinite(norm) and norm > 0.0):
            raise ValueError(f"a direction must be a finite non-zero vector, got {u}")
        u = u / norm
        A, b = self._halfplanes
        rates = A @ u
        positive = rates > _NONZERO
        return float(np.min(b[positive] / rates[positive]))

    def contains(self, v: np.ndarray, fraction: float = 1.0) -> bool:
        """Whether ``v`` lies in the border scaled by ``fraction`` (1: the border itself)."""
        A, b = self._halfplanes
        return bool(np.all(A @ np.asarray(v, dtype=float) <= fraction * b + ROUNDING_TOL))

    def saturate(self, v: np.ndarray, fraction: float | None = None) -> tuple[np.ndarray, bool]:
        """``(v, False)`` when ``v`` lies in the walk polygon (``walk_fraction`` times the border), else
        ``v`` scaled towards the origin onto it, keeping its direction (a diagonal command stays
        diagonal), and ``True``.  ``fraction`` replaces ``walk_fraction`` (1: onto the border itself,
        e.g. to keep a corrected reference inside the envelope)."""
        v = np.asarray(v, dtype=float)
        if not np.all(np.isfinite(v)):
            raise ValueError(f"the command must be finite, got {v}")
        fraction = self.walk_fraction if fraction is None else float(fraction)
        if not (0.0 < fraction <= 1.0):
            raise ValueError(f"fraction must be in (0, 1], got {fraction}")
        if self.contains(v, fraction):
            return v, False
        limit = fraction * self.radius(v)
        return v * (limit / float(np.linalg.norm(v))), True

    def limits(self, fraction: float = 1.0) -> dict[str, float]:
        """Largest speed [m/s] along each of the 8 :data:`DIRECTIONS` of the border (times ``fraction``)."""
        return {name: fraction * self.radius(np.array(u)) for name, u in DIRECTIONS.items()}

    def walk_vertices(self) -> np.ndarray:
        """The walk polygon: the border scaled by ``walk_fraction``."""
        return self.walk_fraction * self.vertices

    def to_json_dict(self) -> dict:
        return {
            "vertices": self.vertices.tolist(),
            "walk_fraction": self.walk_fraction,
            "limits": self.limits(),
            "walk_vertices": self.walk_vertices().tolist(),
            "walk_limits": self.limits(self.walk_fraction),
        }


# ------------------------------------------------------------------------------------- polygon helpers


def convex_hull(points: np.ndarray, tol: float = ROUNDING_TOL) -> np.ndarray:
    """Counter-clockwise convex hull of 2-D points (Andrew's monotone chain), collinear points dropped."""
    pts = sorted({(float(x), float(y)) for x, y in np.asarray(points, dtype=float).reshape(-1, 2)})
    if len(pts) < 3:
        return np.array(pts).reshape(-1, 2)

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def chain(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and cross(out[-2], out[-1], p) <= tol:
                out.pop()
            out.append(p)
        return out

    lower, upper = chain(pts), chain(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def minkowski_sum(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Vertices (ccw) of the Minkowski sum of two convex polygons given by their vertices."""
    P, Q = np.asarray(P, dtype=float), np.asarray(Q, dtype=float)
    return convex_hull((P[:, None, :] + Q[None, :, :]).reshape(-1, 2))


def _h_form(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(A, b)`` with unit rows, ``A v <= b``, of a ccw convex polygon."""
    v = np.asarray(vertices, dtype=float).reshape(-1, 2)
    edges = np.roll(v, -1, axis=0) - v
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
    lengths = np.linalg.norm(normals, axis=1)
    keep = lengths > _NONZERO
    A = normals[keep] / lengths[keep, None]
    return A, np.einsum("ij,ij->i", A, v[keep])


def mirror(vertices: np.ndarray) -> np.ndarray:
    """``M P`` (``y -> -y``), still counter-clockwise."""
    return convex_hull(np.asarray(vertices, dtype=float) * np.array([1.0, -1.0]))


def step_region_bound(config: WalkingConfig) -> np.ndarray:
    """Bound (1): vertices of ``(S (+) M S) / (2 t_s)``."""
    S = config.robot.step_region.vertices()
    return minkowski_sum(S, mirror(S)) / (2.0 * config.mpc.step_duration)


def com_region_bound(config: WalkingConfig) -> np.ndarray:
    """Bound (2), the continuous-time CoM region bound (rough, conservative for the sampled MPC):
    vertices of ``((S & D) (+) M (S & D)) / (2 t_s)`` with ``D = C (+) (-M C)``."""
    C = config.robot.com_region.vertices()
    D = minkowski_sum(C, -mirror(C))
    A_D, b_D = _h_form(D)
    S = config.robot.step_region
    S_and_D = Polygon(
        A=tuple(map(tuple, np.vstack([S.A_array, A_D]))), b=tuple(np.r_[S.b_array, b_D])
    ).vertices()
    return minkowski_sum(S_and_D, mirror(S_and_D)) / (2.0 * config.mpc.step_duration)


def nominal_step_bound(config: WalkingConfig, directions: int = 64) -> np.ndarray:
    """Bound (4), where the cost's nominal steps lie in S: the commands ``v`` whose nominal pair
    ``(v_x t_s, s +- v_y t_s)``, with the MPC's nominal separation ``s(v_y)``
    (:func:`humanoid_srf.mpc.nominal_separation`), lies in S.  ``s`` grows with ``|v_y|``, so the set is
    found numerically: the largest radius along each of ``directions`` directions (bisection to 1e-6
    m/s), then their convex hull (vertices, counter-clockwise)."""
    S, t_s = config.robot.step_region, config.mpc.step_duration

    def inside(v: np.ndarray) -> bool:
        s = nominal_separation(config, v[1])
        x = v[0] * t_s
        return S.contains(np.array([x, s + v[1] * t_s])) and S.contains(np.array([x, s - v[1] * t_s]))

    points = []
    for angle in np.linspace(0.0, 2 * np.pi, directions, endpoint=False):
        u = np.array([np.cos(angle), np.sin(angle)])
        low, high = 0.0, 10.0
        while high - low > _BISECTION_TOL:
            mid = 0.5 * (low + high)
            low, high = (mid, high) if inside(mid * u) else (low, mid)
        points.append(low * u)
    return convex_hull(np.array(points))


# ------------------------------------------------------------------------------ the steady gait (3)


class _SteadyGait:
    """The LP of bound (3): variables ``z = (x_0, u, d1, d2, U_0, ..., U_{2P-1})``.

    ``x_0`` the CoM state (16) at the first sample of a right support (right foot at the origin),
    ``u`` the jerks of both axes over the ``2P`` samples of the period, ``d1`` the left step, ``d2`` the
    right step (world frame, ``d2 in M S``), ``U_k`` the MPC's variables (21) at orbit sample ``k`` (with
    ``mpc_feasible``).  ``v = (d1 + d2) / (2 t_s)``.
    """

    def __init__(self, config: WalkingConfig, mpc_feasible: bool = True) -> None:
        mpc = config.mpc
        self.P = P = mpc.samples_per_step
        self.t_s = mpc.step_duration
        Phi, Gamma = state_prediction(mpc.sampling_time, 2 * P)
        phases = [Phase(k % P, Side.RIGHT if k < P else Side.LEFT, mpc.steps) for k in range(2 * P)]
        sets = [build_constraints(config, phase) for phase in phases] if mpc_feasible else []
        n_u = sets[0].layout.size if sets else 0
        self.d1, self.d2 = 6 + 4 * P, 8 + 4 * P
        n = 10 + 4 * P + n_u * len(sets)

        def state(k: int) -> np.ndarray:
            """6 x n map from z to the orbit state at sample k (world frame)."""
            X = np.zeros((STATE_DIM, n))
            for axis in range(2):
                rows = slice(3 * axis, 3 * axis + 3)
                X[rows, rows] = Phi[k]
                X[rows, 6 + 2 * P * axis : 6 + 2 * P * (axis + 1)] = Gamma[k]
            return X

        def foot(k: int) -> np.ndarray:
            """2 x n map from z to the support foot of sample k (right foot at the origin, then d1)."""
            S = np.zeros((2, n))
            if k >= P:
                S[[0, 1], [self.d1, self.d1 + 1]] = 1.0
            return S

        def positions(k: int) -> np.ndarray:
            """6 x n map from z to the foot position written on the position rows of the state."""
            F = np.zeros((STATE_DIM, n))
            F[[0, 3]] = foot(k)
            return F

        ub_A, ub_b, eq_A, eq_b = [], [], [], []

        def region(poly: Polygon, M: np.ndarray) -> None:
            ub_A.append(poly.A_array @ M)
            ub_b.append(poly.b_array)

        cop = np.zeros((2, STATE_DIM))
        cop[0, :3], cop[1, 3:] = cop_row(config.robot.omega)[0], cop_row(config.robot.omega)[0]
        com = np.zeros((2, STATE_DIM))
        com[0, 0] = com[1, 3] = 1.0
        for k, phase in enumerate(phases):
            X, s = state(k), foot(k)
            region(sole_region(config, phase.support), cop @ X - s)
            region(com_region(config, phase.support), com @ X - s)
            if sets:
                cs, cols = sets[k], slice(10 + 4 * P + n_u * k, 10 + 4 * P + n_u * (k + 1))
                rel = X - positions(k)
                ub_A.append(cs.E @ rel + _embed(cs.F, cols, n))
                ub_b.append(cs.d)
                eq_A.append(cs.E_eq @ rel + _embed(cs.F_eq, cols, n))
                eq_b.append(cs.d_eq)
        steps = np.zeros((2, n))
        steps[[0, 1], [self.d1, self.d1 + 1]] = 1.0
        region(step_region(config, Side.RIGHT), steps)
        steps = np.zeros((2, n))
        steps[[0, 1], [self.d2, self.d2 + 1]] = 1.0
        region(step_region(config, Side.LEFT), steps)
        shift = np.zeros((STATE_DIM, n))
        shift[[0, 3], [self.d1, self.d1 + 1]] = shift[[0, 3], [self.d2, self.d2 + 1]] = 1.0
        eq_A.append(state(2 * P) - state(0) - shift)  # x_2P = x_0 shifted by d1 + d2
        eq_b.append(np.zeros(STATE_DIM))
        self.n = n
        self.A_ub, self.b_ub = sparse.csr_matrix(np.vstack(ub_A)), np.concatenate(ub_b)
        self.A_eq, self.b_eq = sparse.csr_matrix(np.vstack(eq_A)), np.concatenate(eq_b)

    def _velocity_map(self) -> np.ndarray:
        """2 x n map from z to ``v = (d1 + d2) / (2 t_s)``."""
        V = np.zeros((2, self.n))
        for start in (self.d1, self.d2):
            V[[0, 1], [start, start + 1]] = 1.0 / (2.0 * self.t_s)
        return V

    def _solve(self, c: np.ndarray, A_eq: sparse.csr_matrix, b_eq: np.ndarray):
        return linprog(
            c,
            A_ub=self.A_ub,
            b_ub=self.b_ub,
            A_eq=A_eq,
            b_eq=b_eq,
            bounds=(None, None),
            method="highs",
            options=dict(_STRICT_LP_OPTIONS),
        )

    def support_point(self, direction: np.ndarray) -> np.ndarray:
        """The steady velocity ``v`` maximising ``direction . v``."""
        V = self._velocity_map()
        result = self._solve(-np.asarray(direction, dtype=float) @ V, self.A_eq, self.b_eq)
        if result.status != 0:
            raise EnvelopeError(
                f"no steady walking gait exists (LP status {result.status}: {result.message})"
            )
        return V @ result.x

    def admits(self, v: np.ndarray) -> bool:
        """Whether a steady gait at velocity ``v`` exists."""
        V = self._velocity_map()
        A_eq = sparse.vstack([self.A_eq, sparse.csr_matrix(V)]).tocsr()
        result = self._solve(np.zeros(self.n), A_eq, np.r_[self.b_eq, np.asarray(v, dtype=float)])
        return result.status == 0


def _embed(M: np.ndarray, cols: slice, n: int) -> np.ndarray:
    out = np.zeros((M.shape[0], n))
    out[:, cols] = M
    return out


def project(
    support_point: Callable[[np.ndarray], np.ndarray], tol: float = _TOL, max_lps: int = 200
) -> np.ndarray:
    """Exact projection of a polytope on the plane, from its support points: start from 8 directions,
    then query the outward normal of every edge until none moves by more than ``tol``.  Returns the
    ccw vertices."""
    hull = convex_hull(np.round([support_point(np.array(u)) for u in DIRECTIONS.values()], 10))
    final: set[tuple[float, ...]] = set()
    for _ in range(max_lps):
        A, b = _h_form(hull)
        ends = np.roll(hull, -1, axis=0)
        for a, bound, p, q in zip(A, b, hull, ends, strict=True):
            key = tuple(float(c) for c in np.round(np.concatenate((p, q)), 9))
            if key in final:
                continue
            point = support_point(a)
            if a @ point > bound + tol:
                hull = convex_hull(np.vstack([hull, np.round(point, 10)]))
                break
            final.add(key)
        else:
            return hull
    raise EnvelopeError(f"the envelope projection did not converge in {max_lps} LPs")


def steady_gait_polygon(config: WalkingConfig, mpc_feasible: bool = True) -> np.ndarray:
    """Bound (3): vertices (ccw) of the steady velocities of a sampled periodic gait meeting (10)-(12)
    at every sample, every state of which is in X (with ``mpc_feasible``)."""
    orbit = project(_SteadyGait(config, mpc_feasible=False).support_point)
    if not mpc_feasible or np.min(_h_form(orbit)[1]) <= _TOL:
        return orbit  # (without the origin inside, CommandEnvelope refuses it)
    # The set with X is convex and inside the orbit-only one: when it holds every vertex of the latter,
    # the two are equal (one feasibility LP per vertex instead of a whole projection on the larger LP).
    full = _SteadyGait(config, mpc_feasible=True)
    shrunk = [v * (1.0 - _INSIDE_SHRINK) for v in orbit]
    if all(full.admits(v) for v in shrunk):
        return orbit
    return project(full.support_point)


def command_envelope(config: WalkingConfig, walk_fraction: float = WALK_FRACTION) -> CommandEnvelope:
    """The command envelope of ``config``: bound (3) (contained in (1)), see the module docstring.

    About 0.5 s of LPs; cached per (hashable) configuration, so the walk, the CLI and the tests
    asking again get the same (read-only) envelope at once."""
    try:
        hash(config)
    except TypeError:
        return CommandEnvelope(vertices=steady_gait_polygon(config), walk_fraction=walk_fraction)
    return _cached_envelope(config, walk_fraction)


@functools.lru_cache(maxsize=32)
def _cached_envelope(config: WalkingConfig, walk_fraction: float) -> CommandEnvelope:
    return CommandEnvelope(vertices=steady_gait_polygon(config), walk_fraction=walk_fraction)
