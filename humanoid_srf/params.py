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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_srf.errors import HumanoidSRFError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

GRAVITY = 9.81
#: Tolerance used when comparing a multiple of the sampling time (t_s = P T).
_TIME_TOL = 1e-9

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


class ConfigError(HumanoidSRFError, ValueError):
    """An impossible or malformed parameter; ``field`` names it, the message says why."""

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field = field
        self.reason = reason


@dataclass(frozen=True)
class Polygon:
    """Convex polygon ``{p in R^2 | A p <= b}``; rows are stored as tuples so the object is hashable."""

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
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(b))):
            raise ConfigError(name, "A and b must be finite numbers")
        if np.any(np.linalg.norm(A, axis=1) == 0.0):
            raise ConfigError(name, "a row of A is zero")
        try:
            v = self.vertices()
        except ValueError:
            raise ConfigError(name, "the polygon A p <= b is empty, degenerate or unbounded") from None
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
        name: label used in reports.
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
    """Weights of the Herdt-style MPC cost (see :mod:`humanoid_srf.mpc`)."""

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
#: terminal set is invariant when the horizon shifts -- which (13) alone is not (see the README).
TERMINAL_CONSTRAINTS = ("capture_point", "rest")


@dataclass(frozen=True)
class MPCParameters:
    """MPC settings of Section V (Table I for HRP-2).

    Attributes:
        sampling_time: T of (15) [s].
        horizon: N, number of samples of the prediction.
        steps: m, number of predicted footsteps in U_s (19).
        step_duration: t_s [s], a multiple of T; a step holds P = t_s / T samples.
        constraint_samples: which samples carry (10)-(11), see :data:`CONSTRAINT_SAMPLES`.
        terminal: the terminal constraint at sample N, see :data:`TERMINAL_CONSTRAINTS`.
        weights: cost weights.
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
        if not isinstance(self.steps, int) or isinstance(self.steps, bool) or self.steps < 1:
            raise ConfigError("mpc.steps", f"must be an integer >= 1, got {self.steps!r}")
        ratio = self.step_duration / self.sampling_time
        if abs(ratio - round(ratio)) > _TIME_TOL * max(1.0, ratio) or round(ratio) < 1:
            raise ConfigError(
                "mpc.step_duration",
                f"t_s = {self.step_duration} s is not a positive integer multiple of the sampling "
                f"time T = {self.sampling_time} s",
            )
        if self.constraint_samples not in CONSTRAINT_SAMPLES:
            raise ConfigError(
                "mpc.constraint_samples",
                f"must be one of {CONSTRAINT_SAMPLES}, got {self.constraint_samples!r}",
            )
        if self.terminal not in TERMINAL_CONSTRAINTS:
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
    """Everything the MPC and its certificate depend on."""

    robot: RobotGeometry
    mpc: MPCParameters

    def validate(self) -> WalkingConfig:
        self.robot.validate()
        self.mpc.validate()
        return self

    def replace_mpc(self, **changes: Any) -> WalkingConfig:
        """A validated copy with some MPC fields changed (``horizon``, ``steps``, ...)."""
        return WalkingConfig(self.robot, dataclasses.replace(self.mpc, **changes)).validate()

    def to_dict(self) -> dict[str, Any]:
        return _to_plain(self)

    def parameter_hash(self) -> str:
        """SHA-256 of the canonical JSON of the parameters (key of cached certificates)."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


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


def talos() -> WalkingConfig:
    """Talos of example-robot-data (``talos_reduced.urdf``) at the CoM height the demo walks at.

    Sole :data:`TALOS_SOLE_LENGTH` x :data:`TALOS_SOLE_WIDTH` (0.2208 x 0.1344 m, the collision box
    under ``*_sole_link``); CoM height :data:`TALOS_COM_HEIGHT` (0.85 m), where the IK keeps the stance
    knee at about 1.04 rad and half its torque limit in single support.  Regions follow the HRP-2
    construction with a longer forward reach so that 0.3 m/s is walked with 0.8 s steps.
    """
    length, width, delta = TALOS_SOLE_LENGTH, TALOS_SOLE_WIDTH, 0.2
    robot = RobotGeometry(
        name="talos",
        com_height=TALOS_COM_HEIGHT,
        sole=Polygon.centred_rectangle(length, width),
        com_region=Polygon.centred_rectangle(0.36, 0.24),
        step_region=Polygon.rectangle(-0.2, 0.35, width + 0.02, 2 * delta - width - 0.02),
        feet_separation=delta,
    )
    # CoP weight 10 (not 1e-2) keeps the planned CoP near the sole centre (the full robot's CoP
    # departs from the LIPM's by a few cm, which a plan riding the sole edges cannot absorb); footstep
    # weight 10 makes the steps follow the nominal step of the command (lateral walking).
    mpc = MPCParameters(
        sampling_time=0.1,
        horizon=16,
        steps=2,
        step_duration=0.8,
        terminal="rest",
        weights=CostWeights(cop=10.0, footstep=10.0),
    )
    return WalkingConfig(robot, mpc).validate()


PRESETS = {"hrp2": hrp2, "talos": talos}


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
    if dataclasses.is_dataclass(obj):
        return {f.name: _to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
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


def to_toml(config: WalkingConfig) -> str:
    """The configuration as a TOML document that :func:`load_config` reads back unchanged."""
    lines = [
        "# humanoid_srf walking configuration (regions in H-form A p <= b, for support on the right foot)"
    ]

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
    return "\n".join(lines) + "\n"


def _take(data: dict[str, Any], path: str, kinds: dict[str, str]) -> dict[str, Any]:
    """Check that ``data`` (the table at ``path``) has exactly the ``kinds`` keys (``required`` or
    ``optional``); unknown keys are an error."""
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a table, got {type(data).__name__}")
    unknown = sorted(set(data) - set(kinds))
    if unknown:
        raise ConfigError(f"{path}.{unknown[0]}", f"unknown key (known keys: {', '.join(sorted(kinds))})")
    missing = [k for k, kind in kinds.items() if kind == "required" and k not in data]
    if missing:
        raise ConfigError(f"{path}.{missing[0]}", "missing")
    return data


def _polygon(data: Any, path: str) -> Polygon:
    data = _take(data, path, {"A": "required", "b": "required"})
    try:
        A = tuple((float(r[0]), float(r[1])) for r in data["A"] if len(r) == 2)
        if len(A) != len(data["A"]):
            raise TypeError
    except (TypeError, ValueError):
        raise ConfigError(f"{path}.A", "must be a list of [a_x, a_y] number pairs") from None
    try:
        b = tuple(float(v) for v in data["b"])
    except (TypeError, ValueError):
        raise ConfigError(f"{path}.b", "must be a list of numbers") from None
    polygon = Polygon(A=A, b=b)
    polygon.validate(path)
    return polygon


def _number(data: dict[str, Any], key: str, path: str, integer: bool = False) -> Any:
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{path}.{key}", f"must be a number, got {value!r}")
    if integer:
        if not isinstance(value, int):
            raise ConfigError(f"{path}.{key}", f"must be an integer, got {value!r}")
        return value
    return float(value)


def config_from_dict(data: dict[str, Any]) -> WalkingConfig:
    """Build and validate a configuration from the plain dictionary form (as written by :func:`to_toml`)."""
    _take(data, "config", {"robot": "required", "mpc": "required"})
    r = _take(
        data["robot"],
        "robot",
        {
            "name": "optional",
            "com_height": "required",
            "sole": "required",
            "com_region": "required",
            "step_region": "required",
            "feet_separation": "required",
            "gravity": "optional",
        },
    )
    robot = RobotGeometry(
        name=str(r.get("name", "custom")),
        com_height=_number(r, "com_height", "robot"),
        sole=_polygon(r["sole"], "robot.sole"),
        com_region=_polygon(r["com_region"], "robot.com_region"),
        step_region=_polygon(r["step_region"], "robot.step_region"),
        feet_separation=_number(r, "feet_separation", "robot"),
        gravity=_number(r, "gravity", "robot") if "gravity" in r else GRAVITY,
    )
    m = _take(
        data["mpc"],
        "mpc",
        {
            "sampling_time": "required",
            "horizon": "required",
            "steps": "required",
            "step_duration": "required",
            "constraint_samples": "optional",
            "terminal": "optional",
            "weights": "optional",
        },
    )
    weight_fields = {f.name: "optional" for f in dataclasses.fields(CostWeights)}
    w = _take(m.get("weights", {}), "mpc.weights", weight_fields)
    weights = CostWeights(**{k: _number(w, k, "mpc.weights") for k in w})
    mpc = MPCParameters(
        sampling_time=_number(m, "sampling_time", "mpc"),
        horizon=_number(m, "horizon", "mpc", integer=True),
        steps=_number(m, "steps", "mpc", integer=True),
        step_duration=_number(m, "step_duration", "mpc"),
        constraint_samples=str(m.get("constraint_samples", "0..N")),
        terminal=str(m.get("terminal", "capture_point")),
        weights=weights,
    )
    return WalkingConfig(robot, mpc).validate()


def load_config(path: str | Path) -> WalkingConfig:
    """Read a TOML configuration file (see ``humanoid-srf config --preset NAME`` for the format)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError("config", f"file {str(path)!r} does not exist")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("config", f"{path} is not valid TOML: {exc}") from None
    return config_from_dict(data)


def save_config(config: WalkingConfig, path: str | Path) -> None:
    Path(path).write_text(to_toml(config))
