"""The parameter types of the walking MPC: regions, robot geometry, MPC settings, the configuration.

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
import unicodedata
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.tolerances import GEOMETRY_TOL, RATIO_TOL, ROUNDING_TOL

GRAVITY = 9.81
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
#: Longest ``robot.model`` (a robot name or the path of its spec file).
MAX_PATH_LENGTH = 4096

#: Default inward limit [rad per step] of a yaw increment (:attr:`YawParameters.inward_limit`): the
#: tightest hip-yaw inward joint limit of the robots in ``models/`` (Talos's ``leg_left_1_joint`` lower
#: bound, 20 degrees; G1's is 2.76 rad), checked against each spec in ``tests/test_yaw.py``: with the
#: pelvis at the mean heading of the feet each hip carries about half of an increment, a factor 2.
YAW_INWARD_LIMIT = 0.349065850399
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

    def contains(self, p: np.ndarray, tol: float = GEOMETRY_TOL) -> bool:
        return bool(np.all(self.A_array @ np.asarray(p, dtype=float) <= self.b_array + tol))

    def vertices(self) -> np.ndarray:
        """Vertices in counter-clockwise order (raises ``ValueError`` when empty or unbounded)."""
        A, b = self.A_array, self.b_array
        points = []
        for i in range(len(b)):
            for j in range(i + 1, len(b)):
                M = A[[i, j]]
                if abs(np.linalg.det(M)) < ROUNDING_TOL:
                    continue
                p = np.linalg.solve(M, b[[i, j]])
                if np.all(A @ p <= b + GEOMETRY_TOL):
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
        if np.max(gaps) >= np.pi - ROUNDING_TOL:
            raise ConfigError(name, "the polygon A p <= b is unbounded")
        area = 0.5 * abs(np.dot(v[:, 0], np.roll(v[:, 1], 1)) - np.dot(v[:, 1], np.roll(v[:, 0], 1)))
        if area <= ROUNDING_TOL:
            raise ConfigError(name, "the polygon has zero area")

    def contains_polygon(self, other: Polygon, tol: float = GEOMETRY_TOL) -> bool:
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
        model: the robot spec of the humanoid that walks this configuration [-]: the name of a folder
            of ``models/`` (``"talos"``, ``"g1"``), or the path of a spec file (``robot.toml``);
            ``walk`` refuses a configuration whose geometry is not that robot's.  Empty, or a robot
            without a spec (``"hrp2"``): the MPC alone (``verify``, ``simulate``, ``sweep``).  Not
            part of the certificate's hash: the certificate is of the MPC, whichever robot runs it.
    """

    name: str
    com_height: float
    sole: Polygon
    com_region: Polygon
    step_region: Polygon
    feet_separation: float
    gravity: float = GRAVITY
    model: str = ""

    @property
    def omega(self) -> float:
        """omega = sqrt(g / h), the LIPM natural frequency of (9) [1/s]."""
        return math.sqrt(self.gravity / self.com_height)

    def validate(self) -> None:
        _check_name(self.name)
        if not isinstance(self.model, str) or len(self.model) > MAX_PATH_LENGTH:
            raise ConfigError(
                "robot.model", f"must be a robot name or a spec path of at most {MAX_PATH_LENGTH} characters"
            )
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
        if not (lo[1] - ROUNDING_TOL <= self.feet_separation <= hi[1] + ROUNDING_TOL):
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
        if abs(ratio - round(ratio)) > RATIO_TOL * max(1.0, ratio) or round(ratio) < 1:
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
class YawParameters:
    """Turning: the yaw schedule decided before the position QP (:mod:`humanoid_srf.yaw`).

    The ``[yaw]`` table of a configuration (:attr:`WalkingConfig.yaw`, optional: these defaults
    without it).  Not part of :meth:`WalkingConfig.certificate_hash`, which keys the certificates of the
    zero-yaw cycle: the certificate of turning is keyed by the configuration's hash and these
    parameters together (:func:`humanoid_srf.walking.gate.turning_digest`).

    Attributes:
        levels: Theta, the finite set of yaw increments per step [rad] the command is quantised to;
            sorted, distinct, containing 0 (default :data:`YAW_LEVELS`).
        inward_limit: largest yaw increment [rad per step] of a new foot turning its toe towards the
            stance foot.  Default :data:`YAW_INWARD_LIMIT`: with the pelvis at the mean heading of the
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
    inward_limit: float = YAW_INWARD_LIMIT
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
                    and abs(a) <= self.outward_limit + ROUNDING_TOL
                    and abs(b) <= self.inward_limit + ROUNDING_TOL
                ),
                default=0.0,
            )

        return min(best(1.0), best(-1.0)) / step_duration


@dataclass(frozen=True)
class WalkingConfig:
    """Everything the MPC and its certificate depend on.

    ``disturbance`` is the box ``D`` of one-step errors the MPC is designed for: its constraints are
    tightened for it (:mod:`humanoid_srf.tightening`) and the certificate proves robust SRF against it;
    ``D = 0`` (the default, and a TOML file without a ``[disturbance]`` table) is the paper's nominal
    formulation.  ``yaw`` is the set Theta of yaw increments a walk turns by, whose certificate of
    turning the walk gate requires before a turned step (:func:`humanoid_srf.walking.gate.
    certified_turning`); it does not change the zero-yaw cycle, so :meth:`certificate_hash` leaves it out.

    Attributes:
        robot: the robot's geometry (:class:`RobotGeometry`, TOML table ``[robot]``).
        mpc: the MPC's settings (:class:`MPCParameters`, TOML table ``[mpc]``).
        disturbance: the box D (:class:`~humanoid_srf.disturbance.DisturbanceBox`, TOML table
            ``[disturbance]``, optional).
        yaw: Theta and the limits of the yaw schedule (:class:`YawParameters`, TOML table ``[yaw]``,
            optional: without it Theta = 0, +-0.1, +-0.2, +-0.3 rad per step and the default limits).
    """

    robot: RobotGeometry
    mpc: MPCParameters
    disturbance: DisturbanceBox = field(default_factory=DisturbanceBox)
    yaw: YawParameters = field(default_factory=YawParameters)

    def validate(self) -> WalkingConfig:
        self.robot.validate()
        self.mpc.validate()
        if not isinstance(self.disturbance, DisturbanceBox):
            raise ConfigError("disturbance", f"must be a DisturbanceBox, got {self.disturbance!r:.60}")
        by_sample = self.disturbance.by_sample
        if by_sample is not None and len(by_sample) != self.mpc.samples_per_step:
            raise ConfigError(
                "disturbance.by_sample",
                f"needs one row per sample of the step ({self.mpc.samples_per_step}: step_duration / "
                f"sampling_time), got {len(by_sample)}",
            )
        if not isinstance(self.yaw, YawParameters):
            raise ConfigError("yaw", f"must be YawParameters, got {self.yaw!r:.60}")
        self.yaw.validate()
        return self

    def replace_mpc(self, **changes: Any) -> WalkingConfig:
        """A validated copy with some MPC fields changed (``horizon``, ``steps``, ...)."""
        return dataclasses.replace(self, mpc=dataclasses.replace(self.mpc, **changes)).validate()

    def with_disturbance(self, disturbance: DisturbanceBox) -> WalkingConfig:
        """A validated copy designed for the disturbance box ``disturbance``."""
        return dataclasses.replace(self, disturbance=disturbance).validate()

    def with_yaw(self, yaw: YawParameters) -> WalkingConfig:
        """A validated copy whose walks turn by ``yaw`` (its Theta and limits)."""
        return dataclasses.replace(self, yaw=yaw).validate()

    @property
    def default_yaw(self) -> bool:
        """This configuration's :attr:`yaw` is ``YawParameters()`` (then it is neither written to its
        dictionary nor hashed: a configuration without ``[yaw]`` hashes as if the table did not exist)."""
        return self.yaw == YawParameters()

    def to_dict(self) -> dict[str, Any]:
        """Every field as plain data; the disturbance box's ``switch`` and ``by_sample`` only when there
        are some, its ``design`` and the configuration's ``yaw`` only when not the defaults (so a
        configuration without them reads and hashes as if those fields did not exist)."""
        return _to_plain(self)

    def parameter_hash(self) -> str:
        """SHA-256 of the canonical JSON of all the parameters (what a walk or a campaign ran with)."""
        return _canonical_hash(self.to_dict())

    def certificate_hash(self) -> str:
        """SHA-256 of the canonical JSON of the parameters that decide the certificate: all of them but
        the cost weights, the name of the simulated robot and ``yaw`` (the key of cached certificates).

        Strong recursive feasibility (Definition 1) is a property of the constraints (10)-(13) and of
        the terminal constraint alone: the cost only picks one point of the feasible set, so retuning
        ``mpc.weights`` keeps every certificate, the hour-long certificate of turning included.
        """
        fields = self.to_dict()
        fields.pop("yaw", None)  # Theta: the certificate of turning has its own key (gate.turning_digest)
        fields["mpc"] = {k: v for k, v in fields["mpc"].items() if k != "weights"}
        fields["robot"] = {k: v for k, v in fields["robot"].items() if k != "model"}
        return _canonical_hash(fields)


def _canonical_hash(fields: dict[str, Any]) -> str:
    text = json.dumps(fields, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _positive(name: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(name, f"must be a number, got {value!r}")
    if not (math.isfinite(value) and value > 0.0):
        raise ConfigError(name, f"must be a finite number > 0, got {value}")


def _to_plain(obj: Any) -> Any:
    if isinstance(obj, Polygon):
        return {"A": [list(r) for r in obj.A], "b": list(obj.b)}
    if isinstance(obj, DisturbanceBox):  # the switch box and the design only when not the defaults
        plain: dict[str, Any] = {"x": list(obj.x), "y": list(obj.y)}
        if obj.switch is not None:
            plain["switch"] = _to_plain(obj.switch)
        if obj.by_sample is not None:
            plain["by_sample"] = {
                "x": [list(r) for r in obj.by_sample.x],
                "y": [list(r) for r in obj.by_sample.y],
            }
        if not obj.default_design:
            plain["design"] = list(obj.design)
        return plain
    if isinstance(obj, WalkingConfig) and obj.default_yaw:  # Theta only when not the default
        return {f.name: _to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj) if f.name != "yaw"}
    if dataclasses.is_dataclass(obj):
        return {f.name: _to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple):
        return [_to_plain(v) for v in obj]
    return obj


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
