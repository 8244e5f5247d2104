"""Parameters of the walking MPC: robot geometry, MPC settings, presets, TOML input/output.

Every region is a convex polygon in H-form ``A p <= b`` (:class:`Polygon`), so that a non-rectangular
region needs no rewrite of the constraint builder.  Regions are written for **support on the right
foot**; for support on the left foot they are mirrored (``y -> -y``), see :meth:`Polygon.mirrored`.

* ``sole`` -- the support polygon P of (10): CoP relative to the centre of the support foot.
* ``com_region`` -- the leg-reach region C of (11): CoM relative to the centre of the support foot.
* ``step_region`` -- the no-crossing region S_j of (12): next footstep relative to the current one,
  for a step of the left foot from right support (mirrored for a right step).

All validation raises :class:`ConfigError`, whose message names the field and the reason.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import sys
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.input_io import InputFileError, decode_text, read_bytes

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

GRAVITY = 9.81
#: Tolerance used when comparing a multiple of the sampling time (t_s = P T).
_TIME_TOL = 1e-9
#: Largest horizon N accepted: the constraint matrices grow as N^2 (N = 800: 6400 x 1600 per matrix)
#: and the verifier's time faster; N = 200 certifies in about 13 s (talos, cycle only).
MAX_HORIZON = 500
#: Largest number of samples per step P = t_s / T: the step cycle the verifier certifies has 2 P
#: transitions.
MAX_SAMPLES_PER_STEP = 500
#: Most edges of a region polygon (its vertices are found among all pairs of edges).
MAX_POLYGON_EDGES = 64
#: Longest robot name (it is printed in every report).
MAX_NAME_LENGTH = 100
#: Largest configuration file read (a configuration is about 1 kB).
MAX_CONFIG_BYTES = 1 << 20

# The Talos numbers, typed once here (this bottom layer must not import :mod:`humanoid_srf.robot`, whose
# package imports Pinocchio); :mod:`humanoid_srf.robot.constants` derives the MJCF sole box from them.
TALOS_SOLE_LENGTH = 0.2208
"""Length [m] of the Talos sole along x: the collision box under ``*_sole_link`` of the generated MJCF,
which spans the footprint of ``ankle_X_collision.stl`` (see the comments of
:mod:`humanoid_srf.robot.constants`)."""
TALOS_SOLE_WIDTH = 0.1344
"""Width [m] of the Talos sole along y (the same collision box, ``y in [-0.0672, 0.0672]``)."""
TALOS_COM_HEIGHT = 0.85
"""Constant LIPM CoM height [m] Talos walks at: the IK keeps the stance knee near 1.04 rad and half
its torque limit in single support (measurements in ``models/README.md``)."""


TALOS_HIP_YAW_INWARD = 0.349065850399
"""Inward limit [rad] of Talos's hip yaw (``leg_left_1_joint`` lower / ``leg_right_1_joint`` upper bound
of ``talos_reduced.urdf``, checked against the model in tests/test_yaw.py): the toe of a leg turning
towards the other leg."""
TALOS_HIP_YAW_OUTWARD = 1.57079632679
"""Outward limit [rad] of Talos's hip yaw (the other bound of the same joints)."""
#: Default set Theta of yaw increments per step [rad]: the quantisation the walk applies to the yaw
#: command, and the set a turning certificate has to cover.
YAW_LEVELS = (-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3)


class ConfigError(HumanoidSRFError, ValueError):
    """An impossible or malformed parameter; ``field`` names it, the message says why."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field = field
        self.reason = reason


@dataclass(frozen=True)
class Polygon:
    """Convex polygon ``{p in R^2 | A p <= b}``; rows are stored as tuples so the object is hashable.

    Attributes:
        A: the rows ``(a_x, a_y)`` of the edges' outward normals [-], one per edge (3 to 64 edges).
        b: the edges' offsets [m], one per row of ``A``: the polygon is ``a_x p_x + a_y p_y <= b``.
    """

    A: tuple[tuple[float, float], ...]
    b: tuple[float, ...]

    @staticmethod
    def rectangle(x_min: float, x_max: float, y_min: float, y_max: float) -> Polygon:
        """Axis-aligned rectangle ``[x_min, x_max] x [y_min, y_max]``."""
        return Polygon(
            A=((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)),
            b=(float(x_max), float(-x_min), float(y_max), float(-y_min)),
        )

    @staticmethod
    def centred_rectangle(length: float, width: float) -> Polygon:
        """Rectangle of the given size centred on the origin (``length`` along x)."""
        return Polygon.rectangle(-length / 2, length / 2, -width / 2, width / 2)

    @property
    def A_array(self) -> np.ndarray:
        return np.asarray(self.A, dtype=float).reshape(-1, 2)

    @property
    def b_array(self) -> np.ndarray:
        return np.asarray(self.b, dtype=float)

    def mirrored(self) -> Polygon:
        """Mirror image through the x axis (``y -> -y``): the region for the other support side."""
        return Polygon(A=tuple((a0, -a1) for a0, a1 in self.A), b=self.b)

    def contains(self, p: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(self.A_array @ np.asarray(p, dtype=float) <= self.b_array + tol))

    def vertices(self) -> np.ndarray:
        """Vertices in counter-clockwise order (raises ``ValueError`` when empty or unbounded)."""
        A, b = self.A_array, self.b_array
        points = []
        for i in range(len(b)):
            for j in range(i + 1, len(b)):
                M = A[[i, j]]
                if abs(np.linalg.det(M)) < 1e-12:
                    continue
                p = np.linalg.solve(M, b[[i, j]])
                if np.all(A @ p <= b + 1e-9):
                    points.append(p)
        if len(points) < 3:
            raise ValueError("polygon is empty, degenerate or unbounded")
        pts = np.unique(np.round(np.array(points), 12), axis=0)
        centre = pts.mean(axis=0)
        order = np.argsort(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
        return pts[order]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounding box ``(lower, upper)`` of the polygon."""
        v = self.vertices()
        return v.min(axis=0), v.max(axis=0)

    def validate(self, name: str) -> None:
        A, b = self.A_array, self.b_array
        if A.ndim != 2 or A.shape[1] != 2 or A.shape[0] != b.shape[0] or A.shape[0] < 3:
            raise ConfigError(name, "needs A with shape (n, 2), n >= 3, and b with n entries")
        if A.shape[0] > MAX_POLYGON_EDGES:
            raise ConfigError(name, f"has {A.shape[0]} edges, more than {MAX_POLYGON_EDGES}")
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(b))):
            raise ConfigError(name, "A and b must be finite numbers")
        if np.any(np.linalg.norm(A, axis=1) == 0.0):
            raise ConfigError(name, "a row of A is zero")
        try:
            with np.errstate(all="ignore"):  # huge entries overflow: the polygon is then refused
                v = self.vertices()
        except (ValueError, np.linalg.LinAlgError):
            raise ConfigError(name, "the polygon A p <= b is empty, degenerate or unbounded") from None
        if not np.all(np.isfinite(v)):
            raise ConfigError(name, "the polygon's vertices are not finite numbers")
        # Unbounded polygons can still have >= 3 vertices: check that every direction is blocked.
        normals = A / np.linalg.norm(A, axis=1, keepdims=True)
        angles = np.sort(np.arctan2(normals[:, 1], normals[:, 0]))
        gaps = np.diff(np.concatenate([angles, angles[:1] + 2 * np.pi]))
        if np.max(gaps) >= np.pi - 1e-12:
            raise ConfigError(name, "the polygon A p <= b is unbounded")
        area = 0.5 * abs(np.dot(v[:, 0], np.roll(v[:, 1], 1)) - np.dot(v[:, 1], np.roll(v[:, 0], 1)))
        if area <= 1e-12:
            raise ConfigError(name, "the polygon has zero area")

    def contains_polygon(self, other: Polygon, tol: float = 1e-9) -> bool:
        return all(self.contains(v, tol) for v in other.vertices())


@dataclass(frozen=True)
class RobotGeometry:
    """Robot quantities of Section IV (Table I for HRP-2).

    Attributes:
        name: label used in reports: printable text of 1 to 100 characters [-].
        com_height: h, constant height of the CoM above the ground [m]; omega^2 = g / h in (9).
        sole: support polygon P of (10), CoP relative to the support-foot centre [m].
        com_region: leg-reach region C of (11), CoM relative to the support-foot centre [m].
        step_region: no-crossing region S_j of (12): left footstep relative to the right one [m].
        feet_separation: delta, lateral distance between the foot centres when standing [m].
        gravity: g [m/s^2].
    """

    name: str
    com_height: float
    sole: Polygon
    com_region: Polygon
    step_region: Polygon
    feet_separation: float
    gravity: float = GRAVITY

    @property
    def omega(self) -> float:
        """omega = sqrt(g / h), the LIPM natural frequency of (9) [1/s]."""
        return math.sqrt(self.gravity / self.com_height)

    def validate(self) -> None:
        _check_name(self.name)
        _positive("robot.com_height", self.com_height)
        _positive("robot.gravity", self.gravity)
        _positive("robot.feet_separation", self.feet_separation)
        self.sole.validate("robot.sole")
        self.com_region.validate("robot.com_region")
        self.step_region.validate("robot.step_region")
        if not self.sole.contains(np.zeros(2)):
            raise ConfigError("robot.sole", "the foot centre (0, 0) must lie in the support polygon")
        if not self.com_region.contains_polygon(self.sole):
            raise ConfigError(
                "robot.com_region",
                "the foot (robot.sole) does not fit in the CoM region C: a robot standing with its "
                "capture point in the foot could leave C, so the terminal constraint (13) is not capturable",
            )
        lo, hi = self.step_region.bounds()
        if lo[1] <= 0.0:
            raise ConfigError(
                "robot.step_region",
                f"allows a left step at lateral offset {lo[1]:.3f} m <= 0 from the right foot: "
                "the legs would cross (the no-crossing bound must be positive)",
            )
        if not (lo[1] - 1e-12 <= self.feet_separation <= hi[1] + 1e-12):
            raise ConfigError(
                "robot.feet_separation",
                f"{self.feet_separation} m is outside the lateral range [{lo[1]:.3f}, {hi[1]:.3f}] m "
                "of robot.step_region",
            )


@dataclass(frozen=True)
class CostWeights:
    """Weights of the Herdt-style MPC cost (see :mod:`humanoid_srf.mpc`).

    The cost only picks one point of the feasible set: the certificate does not depend on these.

    Attributes:
        velocity: weight of the CoM velocity's distance to the reference, per sample [-].
        cop: weight of the CoP's distance to the support-foot centre, per sample [-].
        jerk: weight of the squared CoM jerk [-]; > 0 so that the QP is strictly convex.
        footstep: weight of each predicted step's distance to its nominal step ``n_j`` [-].
    """

    velocity: float = 1.0
    cop: float = 1e-2
    jerk: float = 1e-5
    footstep: float = 1e-3

    def validate(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError(f"mpc.weights.{f.name}", f"must be a finite number >= 0, got {value}")
        if self.jerk <= 0.0:
            raise ConfigError(
                "mpc.weights.jerk", "must be > 0 so that the QP is strictly convex in the jerks"
            )


#: Which prediction samples k carry the CoP (10) and CoM (11) constraints.
#: ``"0..N"``: k = 0, ..., N (default).  ``"1..N"``: the literal reading of the Appendix (22)-(23),
#: which leaves the kernel of (x, u_0) -> A x + B u_0 free, so W and W_kappa are unbounded.
CONSTRAINT_SAMPLES = ("0..N", "1..N")

#: The terminal constraint at sample N.
#: ``"capture_point"``: the paper's (13), ``xi_N = p_N`` (0-step capturable), one equation per axis.
#: ``"rest"``: the CoM at rest at N, ``c'_N = c''_N = 0`` (two equations per axis).  It implies (13)
#: (``xi_N = z_N = c_N``) and is a fixed point of the sampled dynamics (15) under zero jerk, so the
#: terminal set is invariant when the horizon shifts -- which (13) alone is not (``docs/formulation.md``).
TERMINAL_CONSTRAINTS = ("capture_point", "rest")


@dataclass(frozen=True)
class MPCParameters:
    """MPC settings of Section V (Table I for HRP-2).

    Attributes:
        sampling_time: T of (15) [s].
        horizon: N, number of samples of the prediction [samples], 2 to 500.
        steps: m, number of predicted footsteps in U_s (19) [steps].
        step_duration: t_s [s], a multiple of T; a step holds P = t_s / T samples.
        constraint_samples: which samples carry (10)-(11) [-]: ``"0..N"`` (k = 0..N) or ``"1..N"``
            (the Appendix's literal reading, which leaves W and W_kappa unbounded), see
            :data:`CONSTRAINT_SAMPLES`.
        terminal: the terminal constraint at sample N [-]: ``"capture_point"`` (the paper's (13)) or
            ``"rest"`` (the CoM at rest, which is invariant), see :data:`TERMINAL_CONSTRAINTS`.
        weights: cost weights (:class:`CostWeights`).
    """

    sampling_time: float
    horizon: int
    steps: int
    step_duration: float
    constraint_samples: str = "0..N"
    terminal: str = "capture_point"
    weights: CostWeights = field(default_factory=CostWeights)

    @property
    def samples_per_step(self) -> int:
        """P = t_s / T."""
        return round(self.step_duration / self.sampling_time)

    @property
    def max_steps_in_horizon(self) -> int:
        """Largest number of predicted steps that ever carry a sample of the horizon (at the last sample
        of a step, samples 1..N-1 are spread over ceil((N - 1) / P) new steps)."""
        return math.ceil((self.horizon - 1) / self.samples_per_step) if self.horizon > 1 else 0

    def validate(self) -> None:
        _positive("mpc.sampling_time", self.sampling_time)
        _positive("mpc.step_duration", self.step_duration)
        if not isinstance(self.horizon, int) or isinstance(self.horizon, bool) or self.horizon < 2:
            raise ConfigError("mpc.horizon", f"must be an integer >= 2, got {self.horizon!r}")
        if self.horizon > MAX_HORIZON:
            raise ConfigError(
                "mpc.horizon",
                f"N = {self.horizon} samples is more than the {MAX_HORIZON} the MPC and its verifier "
                "handle (their matrices grow as N^2)",
            )
        if not isinstance(self.steps, int) or isinstance(self.steps, bool) or self.steps < 1:
            raise ConfigError("mpc.steps", f"must be an integer >= 1, got {self.steps!r}")
        ratio = self.step_duration / self.sampling_time
        if not math.isfinite(ratio) or round(ratio) > MAX_SAMPLES_PER_STEP:
            raise ConfigError(
                "mpc.step_duration",
                f"t_s / T = {ratio:.6g} samples per step is more than {MAX_SAMPLES_PER_STEP} (the step "
                "cycle the verifier certifies has 2 t_s / T transitions)",
            )
        if abs(ratio - round(ratio)) > _TIME_TOL * max(1.0, ratio) or round(ratio) < 1:
            raise ConfigError(
                "mpc.step_duration",
                f"t_s = {self.step_duration} s is not a positive integer multiple of the sampling "
                f"time T = {self.sampling_time} s",
            )
        if not isinstance(self.constraint_samples, str) or self.constraint_samples not in CONSTRAINT_SAMPLES:
            raise ConfigError(
                "mpc.constraint_samples",
                f"must be one of {CONSTRAINT_SAMPLES}, got {self.constraint_samples!r}",
            )
        if not isinstance(self.terminal, str) or self.terminal not in TERMINAL_CONSTRAINTS:
            raise ConfigError("mpc.terminal", f"must be one of {TERMINAL_CONSTRAINTS}, got {self.terminal!r}")
        if self.steps > self.max_steps_in_horizon:
            raise ConfigError(
                "mpc.horizon",
                f"N = {self.horizon} samples hold at most {self.max_steps_in_horizon} predicted step(s) of "
                f"{self.samples_per_step} samples, fewer than m = {self.steps}: the extra steps would never "
                "enter the horizon",
            )
        self.weights.validate()


@dataclass(frozen=True)
class WalkingConfig:
    """Everything the MPC and its certificate depend on.

    ``disturbance`` is the box ``D`` of one-step errors the MPC is designed for: its constraints are
    tightened for it (:mod:`humanoid_srf.tightening`) and the certificate proves robust SRF against it;
    ``D = 0`` (the default, and a TOML file without a ``[disturbance]`` table) is the paper's nominal
    formulation.

    Attributes:
        robot: the robot's geometry (:class:`RobotGeometry`, TOML table ``[robot]``).
        mpc: the MPC's settings (:class:`MPCParameters`, TOML table ``[mpc]``).
        disturbance: the box D (:class:`~humanoid_srf.disturbance.DisturbanceBox`, TOML table
            ``[disturbance]``, optional).
    """

    robot: RobotGeometry
    mpc: MPCParameters
    disturbance: DisturbanceBox = field(default_factory=DisturbanceBox)

    def validate(self) -> WalkingConfig:
        self.robot.validate()
        self.mpc.validate()
        if not isinstance(self.disturbance, DisturbanceBox):
            raise ConfigError("disturbance", f"must be a DisturbanceBox, got {self.disturbance!r:.60}")
        return self

    def replace_mpc(self, **changes: Any) -> WalkingConfig:
        """A validated copy with some MPC fields changed (``horizon``, ``steps``, ...)."""
        return WalkingConfig(
            self.robot, dataclasses.replace(self.mpc, **changes), self.disturbance
        ).validate()

    def with_disturbance(self, disturbance: DisturbanceBox) -> WalkingConfig:
        """A validated copy designed for the disturbance box ``disturbance``."""
        return WalkingConfig(self.robot, self.mpc, disturbance).validate()

    def to_dict(self) -> dict[str, Any]:
        """Every field as plain data; the disturbance box's ``switch`` only when there is one (so a
        box without it reads and hashes as before it existed)."""
        return _to_plain(self)

    def parameter_hash(self) -> str:
        """SHA-256 of the canonical JSON of all the parameters (what a walk or a campaign ran with)."""
        return _canonical_hash(self.to_dict())

    def certificate_hash(self) -> str:
        """SHA-256 of the canonical JSON of the parameters that decide the certificate: all of them but
        the cost weights (the key of cached certificates).

        Strong recursive feasibility (Definition 1) is a property of the constraints (10)-(13) and of
        the terminal constraint alone: the cost only picks one point of the feasible set, so retuning
        ``mpc.weights`` keeps every certificate, the hour-long certificate of turning included.
        """
        fields = self.to_dict()
        fields["mpc"] = {k: v for k, v in fields["mpc"].items() if k != "weights"}
        return _canonical_hash(fields)


def _canonical_hash(fields: dict[str, Any]) -> str:
    text = json.dumps(fields, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class YawParameters:
    """Turning: the yaw schedule decided before the position QP (:mod:`humanoid_srf.yaw`).

    Not part of :class:`WalkingConfig` (whose hash keys the certificates of the zero-yaw cycle): the
    walk carries it in its settings.

    Attributes:
        levels: Theta, the finite set of yaw increments per step [rad] the command is quantised to;
            sorted, distinct, containing 0 (default :data:`YAW_LEVELS`).
        inward_limit: largest yaw increment [rad per step] of a new foot turning its toe towards the
            stance foot.  Default :data:`TALOS_HIP_YAW_INWARD`: with the pelvis at the mean heading of the
            feet each hip carries about half of the feet's relative yaw, so this keeps a factor 2 on
            the hip yaw joint limit (for the pelvis lagging the feet and the swing).
        outward_limit: the same for the toe turning away [rad per step].  Default 0.2 rad, set by the
            certificate, not the joint (the outward hip range is four times the inward one): with
            0.3 rad outward the exact verifier finds strong recursive feasibility failing at the
            ``new_step`` transitions (``right:0/2`` with the left foot turning +0.3, ``left:0/2``
            mirrored) by 0.49-0.58 mm, real counterexamples: step 2's region turns with step 1 and
            its back-inner corner swings forward.  Sensitivity: 0.2 holds there; 0.3 fails by 0.49 mm.
        dither: carry the quantisation error of each step over to the next (a sigma-delta quantiser):
            the mean yaw rate then follows the command between two levels of Theta; False keeps one
            constant level for a constant command (the time-invariant cycle).
    """

    levels: tuple[float, ...] = YAW_LEVELS
    inward_limit: float = TALOS_HIP_YAW_INWARD
    outward_limit: float = 0.2
    dither: bool = True

    def validate(self) -> YawParameters:
        levels = self.levels
        if not isinstance(levels, tuple) or not all(_is_number(v) for v in levels) or not levels:
            raise ConfigError("yaw.levels", f"must be a non-empty tuple of numbers, got {levels!r:.60}")
        if not all(math.isfinite(v) and abs(v) < math.pi / 2 for v in levels):
            raise ConfigError("yaw.levels", f"each level must be finite and within +-pi/2 rad, got {levels}")
        if np.any(np.diff(levels) <= 0.0):
            raise ConfigError("yaw.levels", f"must be sorted and distinct, got {levels}")
        if 0.0 not in levels:
            raise ConfigError("yaw.levels", f"must contain 0 (walking straight), got {levels}")
        for name in ("inward_limit", "outward_limit"):
            value = getattr(self, name)
            if not (_is_number(value) and math.isfinite(value) and value >= 0.0):
                raise ConfigError(f"yaw.{name}", f"must be a finite number of radians >= 0, got {value!r}")
        if not isinstance(self.dither, bool):
            raise ConfigError("yaw.dither", f"must be true or false, got {self.dither!r}")
        return self

    def max_rate(self, step_duration: float) -> float:
        """The largest sustained yaw rate [rad/s] both ways: the feet alternate, so every other step
        turns outward and the others inward; the best pair of levels (outward ``a``, inward ``b``, of
        one sign, at most one level apart) turns ``(a + b) / 2`` per step of ``step_duration`` [s].
        Default talos: 0.2 outward and 0.3 inward, 0.25 rad per 0.8 s step, 0.3125 rad/s."""
        levels = self.levels

        def best(sign: float) -> float:
            return max(
                (
                    abs(a + b) / 2.0
                    for i, a in enumerate(levels)
                    for j, b in enumerate(levels)
                    if abs(i - j) <= 1
                    and a * sign >= 0.0
                    and b * sign >= 0.0
                    and abs(a) <= self.outward_limit + 1e-12
                    and abs(b) <= self.inward_limit + 1e-12
                ),
                default=0.0,
            )

        return min(best(1.0), best(-1.0)) / step_duration


# ---------------------------------------------------------------------------------------------- presets


def hrp2() -> WalkingConfig:
    """Table I of the paper (HRP-2).  Regions derived from L = 0.3 m and delta = 0.2 m:

    * C: the square of side L centred on the support foot (contains the 0.24 x 0.14 m foot);
    * S: forward/backward reach +-L/2, lateral offset from the sole width f_w (no-crossing bound: the
      soles never overlap) to 2 delta - f_w (symmetric about delta).
    """
    length, width, reach, delta = 0.24, 0.14, 0.3, 0.2
    robot = RobotGeometry(
        name="hrp2",
        com_height=0.8,
        sole=Polygon.centred_rectangle(length, width),
        com_region=Polygon.centred_rectangle(reach, reach),
        step_region=Polygon.rectangle(-reach / 2, reach / 2, width, 2 * delta - width),
        feet_separation=delta,
    )
    mpc = MPCParameters(sampling_time=0.1, horizon=16, steps=2, step_duration=0.8)
    return WalkingConfig(robot, mpc).validate()


#: Lateral reach of the talos step region S [m] (offset of the new sole from the support sole): the
#: command envelope's sideways border is ``(0.45 - 0.1544) / (2 t_s) = 0.185`` m/s, so that 0.15 m/s
#: sideways lies inside its walk fraction (0.166 m/s).  ``docs/walking.md``, Regions that fit Talos.
TALOS_STEP_LATERAL = 0.45
#: Lateral half-width of the talos CoM region C [m]: with S's reach, C caps the sideways border of the
#: envelope at 0.136 m/s with 0.15 (below 0.15 m/s), 0.180 with 0.18 (0.162 at the walk fraction), and
#: S caps it (0.185) with 0.2: 0.18 is the narrower C that walks 0.15 m/s sideways inside the envelope.
TALOS_COM_LATERAL = 0.18


def talos() -> WalkingConfig:
    """Talos of example-robot-data (``talos_reduced.urdf``) at the CoM height the demo walks at.

    Sole :data:`TALOS_SOLE_LENGTH` x :data:`TALOS_SOLE_WIDTH` (0.2208 x 0.1344 m, the collision box
    under ``*_sole_link``); CoM height :data:`TALOS_COM_HEIGHT` (0.85 m), where the IK keeps the stance
    knee at about 1.04 rad and half its torque limit in single support.

    Regions (``docs/walking.md``, Regions that fit Talos): S reaches 0.35 m forward and 0.2 m back (the HRP-2
    construction with a longer forward reach, so that 0.3 m/s is walked with 0.8 s steps), and laterally
    from the no-crossing bound (sole width + 2 cm) to :data:`TALOS_STEP_LATERAL` (0.45 m); C is +-0.18 m
    both ways (:data:`TALOS_COM_LATERAL`).  The envelope then reaches 0.18 m/s sideways (C caps it), and
    walking 0.15 m/s sideways the IK's hip roll reaches 0.35 rad of its 0.52 rad limit (the knees stay in
    0.86-1.32 rad).  Forward and backward wider regions certify too but the robot does not yet track the
    plans they allow (it fell at 0.45 m/s with S reaching 0.45 m forward).
    """
    length, width, delta = TALOS_SOLE_LENGTH, TALOS_SOLE_WIDTH, 0.2
    robot = RobotGeometry(
        name="talos",
        com_height=TALOS_COM_HEIGHT,
        sole=Polygon.centred_rectangle(length, width),
        com_region=Polygon.centred_rectangle(0.36, 2 * TALOS_COM_LATERAL),
        step_region=Polygon.rectangle(-0.2, 0.35, width + 0.02, TALOS_STEP_LATERAL),
        feet_separation=delta,
    )
    # CoP weight 10 (not 1e-2) keeps the planned CoP near the sole centre (the full robot's CoP
    # departs from the LIPM's by a few cm, which a plan riding the sole edges cannot absorb); footstep
    # weight 10 makes the steps follow the nominal step of the command (lateral walking); 30 or 100
    # follow it better sideways but take step adjustment away from balance (falls after a stop).
    mpc = MPCParameters(
        sampling_time=0.1,
        horizon=16,
        steps=2,
        step_duration=0.8,
        terminal="rest",
        weights=CostWeights(cop=10.0, footstep=10.0),
    )
    return WalkingConfig(robot, mpc).validate()


#: The disturbance box of :func:`talos_robust` [m, m/s, m/s^2 per axis: c, c', c''], with a box of
#: its own for the transitions at a foot switch (whose error holds the landing error of the new
#: foot).  Sized from the one-step errors of 20 s walks at 0.3 m/s and at 0.45 m/s (saturated to
#: 0.394), per transition kind (``humanoid-srf walk --preset talos_robust --duration 20 [--speed
#: 0.45] --summary s.json``: ``switch_disturbance_max`` and ``disturbance_max``).  Largest |w| after a
#: switch: x 8.2 / 10.9 mm, 25 / 32 mm/s; y 2.3 / 4.6 mm, 17 / 14 mm/s; at the other samples: x 2.8 /
#: 3.5 mm, 44 / 58 mm/s; y 1.8 / 1.6 mm, 24 / 19 mm/s (c'' 0: the loop plans from the plan's own
#: acceleration).  Each half-width is above both, as far as the tightened MPC still certifies robust
#: SRF; the lateral axis binds (with y's velocity at 27 mm/s, or the switch box's y position at 5.5
#: mm, the certified radius drops below 1).  ``docs/robust.md``, Sizing D.
TALOS_DISTURBANCE = DisturbanceBox(
    x=(0.004, 0.06, 0.0),
    y=(0.002, 0.026, 0.0),
    switch=DisturbanceBox(x=(0.012, 0.04, 0.0), y=(0.005, 0.018, 0.0)),
)


def talos_robust() -> WalkingConfig:
    """:func:`talos` with its MPC tightened for, and certified against, :data:`TALOS_DISTURBANCE`, and
    the paper's terminal constraint (13) (``"capture_point"``) instead of ``"rest"``: with the CoM at
    rest at N, the phase whose last step carries one sample before N has no lateral room left for the
    tightening (a lateral box of (1 mm, 12 mm/s) empties W there), while (13) asks only for the capture
    point on the last foot.  (13) alone is not invariant (the nominal ``talos`` with it fails (6) by
    3e-7 m); the tightening's margins absorb that, and the certificate proves it at every transition."""
    base = talos()
    robot = dataclasses.replace(base.robot, name="talos_robust")
    mpc = dataclasses.replace(base.mpc, terminal="capture_point")
    return WalkingConfig(robot, mpc, TALOS_DISTURBANCE).validate()


#: Chamfer [m] of the two toe corners of :func:`talos_hexagonal` (along each edge).
TALOS_TOE_CHAMFER = 0.03


def talos_hexagonal() -> WalkingConfig:
    """:func:`talos` with a hexagonal sole: the two toe corners chamfered by :data:`TALOS_TOE_CHAMFER`
    (rows ``x +- y <= L/2 + W/2 - chamfer``), so that the CoP constraint (10) couples x and y and the
    verifier cannot split W_kappa by axis (its coupled, exact method certifies it).  Everything else is
    the talos preset."""
    base = talos()
    half_l, half_w = TALOS_SOLE_LENGTH / 2, TALOS_SOLE_WIDTH / 2
    toe = half_l + half_w - TALOS_TOE_CHAMFER
    sole = Polygon(
        A=((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (1.0, 1.0), (1.0, -1.0)),
        b=(half_l, half_l, half_w, half_w, toe, toe),
    )
    robot = dataclasses.replace(base.robot, name="talos_hexagonal", sole=sole)
    return WalkingConfig(robot, base.mpc).validate()


PRESETS = {
    "hrp2": hrp2,
    "talos": talos,
    "talos_robust": talos_robust,
    "talos_hexagonal": talos_hexagonal,
}


def preset(name: str) -> WalkingConfig:
    try:
        return PRESETS[name]()
    except KeyError:
        raise ConfigError("preset", f"unknown preset {name!r}; known: {', '.join(sorted(PRESETS))}") from None


# ------------------------------------------------------------------------------------------------ TOML


def _positive(name: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(name, f"must be a number, got {value!r}")
    if not (math.isfinite(value) and value > 0.0):
        raise ConfigError(name, f"must be a finite number > 0, got {value}")


def _to_plain(obj: Any) -> Any:
    if isinstance(obj, Polygon):
        return {"A": [list(r) for r in obj.A], "b": list(obj.b)}
    if isinstance(obj, DisturbanceBox):  # the switch box only when there is one
        plain = {"x": list(obj.x), "y": list(obj.y)}
        return plain if obj.switch is None else {**plain, "switch": _to_plain(obj.switch)}
    if dataclasses.is_dataclass(obj):
        return {f.name: _to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple):
        return [_to_plain(v) for v in obj]
    return obj


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} to TOML")


def to_toml(config: WalkingConfig, base: str | None = None) -> str:
    """The configuration as a TOML document that :func:`load_config` reads back unchanged.

    Every field is written; ``base`` (a preset name) is written too, as ``base = "..."``, so that the
    file says which preset it started from (and a field deleted from it is filled from that preset).
    """
    lines = [
        "# humanoid_srf walking configuration (regions in H-form A p <= b, for support on the right foot)"
    ]
    if base is not None:
        if base not in PRESETS:
            raise ConfigError("base", f"unknown preset {base!r}; known: {', '.join(sorted(PRESETS))}")
        lines.append("# a key missing from this file is taken from the preset named by base")
        lines.append(f"base = {_toml_value(base)}")

    def emit(table: str, data: dict[str, Any]) -> None:
        scalars = {k: v for k, v in data.items() if not isinstance(v, dict)}
        lines.extend(["", f"[{table}]"])
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in scalars.items())
        for k, v in data.items():
            if isinstance(v, dict):
                emit(f"{table}.{k}", v)

    plain = config.to_dict()
    emit("robot", plain["robot"])
    emit("mpc", plain["mpc"])
    emit("disturbance", plain["disturbance"])
    return "\n".join(lines) + "\n"


def _check_name(name: Any) -> None:
    """``robot.name``: printable text (it is printed in every report), 1 to :data:`MAX_NAME_LENGTH`
    characters."""
    if not isinstance(name, str):
        raise ConfigError("robot.name", f"must be a string, got {name!r}")
    if not name.strip():
        raise ConfigError("robot.name", "must not be empty")
    if len(name) > MAX_NAME_LENGTH:
        raise ConfigError("robot.name", f"has {len(name)} characters, more than {MAX_NAME_LENGTH}")
    for char in name:
        if unicodedata.category(char) in ("Cc", "Cf", "Cs", "Zl", "Zp"):
            raise ConfigError(
                "robot.name", f"must be printable text, got the control character U+{ord(char):04X}"
            )


#: The keys of a configuration file, table by table (``None``: a leaf value), as :func:`to_toml`
#: writes them.  Without ``base``, every one must be given.
_POLYGON_KEYS: dict[str, Any] = {"A": None, "b": None}
_SCHEMA: dict[str, Any] = {
    "robot": {
        "name": None,
        "com_height": None,
        "sole": _POLYGON_KEYS,
        "com_region": _POLYGON_KEYS,
        "step_region": _POLYGON_KEYS,
        "feet_separation": None,
        "gravity": None,
    },
    "mpc": {
        "sampling_time": None,
        "horizon": None,
        "steps": None,
        "step_duration": None,
        "constraint_samples": None,
        "terminal": None,
        "weights": {f.name: None for f in dataclasses.fields(CostWeights)},
    },
    "disturbance": {"x": None, "y": None, "switch": {"x": None, "y": None}},
}
#: Tables a file may leave out without naming a base (their absence has a documented meaning).
_OPTIONAL_TABLES = {"disturbance": "the nominal formulation, D = 0"}
#: Sub-tables a table may leave out (their absence has a documented meaning).
_OPTIONAL_SUBTABLES = {"disturbance.switch": "the box of [disturbance] at every transition"}


def _check_table(data: Any, path: str, schema: dict[str, Any], base: str | None) -> dict[str, Any]:
    """``data`` (the table at ``path``) has exactly the keys of ``schema``, recursively: an unknown key
    or a missing one is a :class:`ConfigError` naming it."""
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a table, got {type(data).__name__} {data!r:.60}")
    unknown = sorted(set(data) - set(schema))
    if unknown:
        raise ConfigError(_join(path, unknown[0]), f"unknown key (known keys: {', '.join(sorted(schema))})")
    for key, sub in schema.items():
        if key not in data and _join(path, key) in _OPTIONAL_SUBTABLES:
            continue
        if key not in data:
            hint = (
                '; name a base preset (base = "talos" or "hrp2") to take the missing keys from it'
                if base is None
                else ""
            )
            what = "missing table" if isinstance(sub, dict) else "missing"
            raise ConfigError(_join(path, key), f"{what} (a configuration gives every field{hint})")
        if isinstance(sub, dict):
            _check_table(data[key], _join(path, key), sub, base)
    return data


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _fill(data: dict[str, Any], base: dict[str, Any], path: str, filled: list[str]) -> dict[str, Any]:
    """``data`` with every key it lacks taken from ``base`` (recursively into tables given in both);
    the dotted paths of the values taken are appended to ``filled``."""
    out = dict(data)
    for key, value in base.items():
        where = _join(path, key)
        if key not in data:
            out[key] = value
            filled.extend(_leaves(value, where))
        elif isinstance(value, dict) and isinstance(data[key], dict):
            out[key] = _fill(data[key], value, where, filled)
    return out


def _leaves(value: Any, path: str) -> list[str]:
    if isinstance(value, dict):
        return [leaf for k, v in value.items() for leaf in _leaves(v, _join(path, k))]
    return [path]


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _float(value: Any, field: str, what: str = "a number") -> float:
    """``value`` as a float; booleans, strings and integers too large for a float are refused."""
    if not _is_number(value):
        raise ConfigError(field, f"must be {what}, got {value!r:.60}")
    try:
        return float(value)
    except OverflowError:
        raise ConfigError(field, f"must be {what}, got an integer too large for a float") from None


def _polygon(data: dict[str, Any], path: str) -> Polygon:
    rows, b = data["A"], data["b"]
    if not isinstance(rows, list) or not all(
        isinstance(r, list) and len(r) == 2 and all(map(_is_number, r)) for r in rows
    ):
        raise ConfigError(f"{path}.A", "must be a list of [a_x, a_y] number pairs")
    if not isinstance(b, list) or not all(map(_is_number, b)):
        raise ConfigError(f"{path}.b", "must be a list of numbers")
    A = tuple((_float(r[0], f"{path}.A"), _float(r[1], f"{path}.A")) for r in rows)
    polygon = Polygon(A=A, b=tuple(_float(v, f"{path}.b") for v in b))
    polygon.validate(path)
    return polygon


def _number(data: dict[str, Any], key: str, path: str, integer: bool = False) -> Any:
    value = data[key]
    if integer:
        if not _is_number(value):
            raise ConfigError(f"{path}.{key}", f"must be a number, got {value!r:.60}")
        if not isinstance(value, int):
            raise ConfigError(f"{path}.{key}", f"must be an integer, got {value!r}")
        return value
    return _float(value, f"{path}.{key}")


def _string(data: dict[str, Any], key: str, path: str) -> str:
    value = data[key]
    if not isinstance(value, str):
        raise ConfigError(f"{path}.{key}", f"must be a string, got {value!r:.60}")
    return value


@dataclass(frozen=True)
class LoadedConfig:
    """A configuration read from a file (or its dictionary), with where its values came from.

    Attributes:
        config: the validated configuration.
        base: the preset the file names with ``base = "..."`` (``None`` when it gives every field).
        from_base: dotted paths (``mpc.weights.cop``, ``robot.sole.A``) of the values taken from ``base``.
    """

    config: WalkingConfig
    base: str | None = None
    from_base: tuple[str, ...] = ()


def read_config_dict(data: dict[str, Any]) -> LoadedConfig:
    """Build and validate a configuration from its dictionary form (as written by :func:`to_toml`).

    A dictionary naming a base preset (``base = "talos"``) takes every key it lacks from that preset;
    without ``base`` every key of :func:`to_toml` must be given (a missing one is a
    :class:`ConfigError` naming it: no library default is ever chosen for the user).
    """
    if not isinstance(data, dict):
        raise ConfigError("config", f"must be a table, got {type(data).__name__}")
    base = data.get("base")
    filled: list[str] = []
    if base is not None:
        if not isinstance(base, str) or base not in PRESETS:
            raise ConfigError("base", f"must name a preset ({', '.join(sorted(PRESETS))}), got {base!r:.60}")
        body = {k: v for k, v in data.items() if k != "base"}
        data = _fill(body, preset(base).to_dict(), "", filled)
    else:
        data = {k: v for k, v in data.items() if k != "base"} if "base" in data else data
    data = {**{k: _ZERO_TABLES[k] for k in _OPTIONAL_TABLES if k not in data}, **data}
    _check_table(data, "", _SCHEMA, base)
    r, m = data["robot"], data["mpc"]
    robot = RobotGeometry(
        name=_string(r, "name", "robot"),
        com_height=_number(r, "com_height", "robot"),
        sole=_polygon(r["sole"], "robot.sole"),
        com_region=_polygon(r["com_region"], "robot.com_region"),
        step_region=_polygon(r["step_region"], "robot.step_region"),
        feet_separation=_number(r, "feet_separation", "robot"),
        gravity=_number(r, "gravity", "robot"),
    )
    w = m["weights"]
    weights = CostWeights(**{k: _number(w, k, "mpc.weights") for k in w})
    mpc = MPCParameters(
        sampling_time=_number(m, "sampling_time", "mpc"),
        horizon=_number(m, "horizon", "mpc", integer=True),
        steps=_number(m, "steps", "mpc", integer=True),
        step_duration=_number(m, "step_duration", "mpc"),
        constraint_samples=_string(m, "constraint_samples", "mpc"),
        terminal=_string(m, "terminal", "mpc"),
        weights=weights,
    )
    disturbance = _disturbance(data["disturbance"])
    return LoadedConfig(WalkingConfig(robot, mpc, disturbance).validate(), base, tuple(filled))


#: The value of each optional table when a file leaves it out.
_ZERO_TABLES: dict[str, Any] = {"disturbance": {"x": [0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0]}}


def _disturbance(data: dict[str, Any], path: str = "disturbance") -> DisturbanceBox:
    """``[disturbance]``: ``x`` and ``y``, three half-widths ``[c, v, a]`` each (m, m/s, m/s^2), and the
    optional ``[disturbance.switch]`` of the same form (the box at a foot switch)."""
    switch = _disturbance(data["switch"], f"{path}.switch") if "switch" in data else None
    widths = []
    for axis in ("x", "y"):
        value = data[axis]
        field_name = f"{path}.{axis}"
        if not isinstance(value, list | tuple) or len(value) != 3:
            raise ConfigError(field_name, f"must be a list of 3 half-widths [c, v, a], got {value!r:.60}")
        numbers = tuple(_float(v, field_name, "a number") for v in value)
        if not all(math.isfinite(v) and v >= 0.0 for v in numbers):
            raise ConfigError(field_name, f"half-widths must be finite numbers >= 0, got {list(numbers)}")
        widths.append(numbers)
    return DisturbanceBox(widths[0], widths[1], switch)


def config_from_dict(data: dict[str, Any]) -> WalkingConfig:
    """The configuration of :func:`read_config_dict` (without where its values came from)."""
    return read_config_dict(data).config


def _read_text(path: Path) -> str:
    """The text of the configuration file ``path`` (:mod:`humanoid_srf.input_io`, at most
    :data:`MAX_CONFIG_BYTES`); every way it cannot be read is a one-line :class:`ConfigError` naming
    the file (missing, a directory, a device, unreadable, too large, empty, not UTF-8)."""
    try:
        raw = read_bytes(path, MAX_CONFIG_BYTES)  # a pipe (--config <(...)) or a device is read like a file
        if not raw.strip():
            kind = "file" if path.is_file() else "special file"
            raise ConfigError("config", f"{str(path)!r} is an empty {kind}, not a configuration")
        return decode_text(raw, path)
    except InputFileError as error:
        raise ConfigError("config", error.reason) from None


def read_config(path: str | Path) -> LoadedConfig:
    """Read a TOML configuration file, with where its values came from (see :func:`read_config_dict`)."""
    path = Path(path)
    text = _read_text(path)
    try:
        data = tomllib.loads(text)
    except ValueError as exc:  # TOMLDecodeError, or an integer of more digits than Python converts
        raise ConfigError("config", f"{path} is not valid TOML: {exc}") from None
    except RecursionError:
        raise ConfigError("config", f"{path} is not valid TOML: nested too deeply") from None
    return read_config_dict(data)


def load_config(path: str | Path) -> WalkingConfig:
    """Read a TOML configuration file (see ``humanoid-srf config --preset NAME`` for the format)."""
    return read_config(path).config


def save_config(config: WalkingConfig, path: str | Path, base: str | None = None) -> None:
    """Write :func:`to_toml` to ``path`` (atomically: a temporary file renamed over it)."""
    atomic_write_text(path, to_toml(config, base))
