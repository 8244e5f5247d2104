"""The robot spec: one humanoid as one object, read from ``models/<robot>/robot.toml``.

A spec holds everything the walking stack needs of a robot and nothing of a walk: its model files
(URDF and SRDF of ``example-robot-data``, the generated MJCF beside the spec), its frames, the sole box
MuJoCo simulates, its joint groups and reference posture, its mass, the servo gains of the generated
MJCF, the IK's task weights, the stabilizer's gains, its fall limits, and the MPC geometry its presets
start from (CoM height and regions).  Code takes a spec, never a robot's name: ``robot.model`` of a
configuration names one (:func:`resolve_spec`), and :func:`check_walkable` refuses a configuration
whose geometry is not that robot's.

The tables ``[actuators]``, ``[ik]``, ``[walk.stabilizer]`` and ``[fall]`` may leave keys out: those
take the defaults of :mod:`humanoid_srf.params.gains` (measured on Talos).  Every other key is
required.  ``docs/robots.md`` lists them.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_srf.params.gains import (
    ActuatorGains,
    FallLimits,
    IKWeights,
    StabilizerGains,
    check_bound,
    check_count,
    check_fraction,
    check_non_negative,
    check_positive,
    check_share,
)
from humanoid_srf.params.tables import check_table, read_dataclass, read_toml, schema
from humanoid_srf.params.types import GRAVITY, ConfigError, Polygon, RobotGeometry, WalkingConfig

#: The folder of the robot models of the repository (one folder per robot, ``<name>/robot.toml``).
MODELS_DIR = Path(__file__).resolve().parents[2] / "models"
#: The spec file of a robot folder.
SPEC_FILE = "robot.toml"
#: A robot's name: lower-case letters, digits and underscores (it names its folder).
NAME_PATTERN = re.compile(r"[a-z][a-z0-9_]{0,62}")
#: Largest difference [m] between a configuration's CoM height and its robot's walking CoM height
#: that ``walk`` accepts: Talos's IK walks 0.82-0.87 m (``models/README.md``: the stance knee between
#: 1.24 and 0.90 rad, its torque 0.57-0.43 of the limit), 2 cm either side of its 0.85 m.
COM_HEIGHT_TOLERANCE = 0.02
#: Tolerance [m] on the sole polygon's extent against the simulated sole box.
SOLE_TOLERANCE = 1e-6
#: Tables of a spec that may leave keys out (each missing key takes its dataclass's default).
PARTIAL_TABLES = ("actuators", "ik", "walk", "fall")


@dataclass(frozen=True)
class ModelFiles:
    """The robot's model files.

    Attributes:
        urdf: the URDF, relative to the ``example-robot-data`` robots folder [-].
        srdf: its SRDF (rotor inertias and the reference posture), relative to the same folder [-];
            empty when the robot has none (the posture is then ``[posture]``'s).
        meshes: the folder of its meshes, relative to the robots folder [-] (checked when loading).
        mjcf: the generated MuJoCo model, relative to the spec file [-].
        modelname: the ``<mujoco model=...>`` name of the generated MJCF [-].
    """

    urdf: str
    srdf: str
    meshes: str
    mjcf: str
    modelname: str


@dataclass(frozen=True)
class Frames:
    """The frames (URDF links) the walking stack uses.

    Attributes:
        left_foot: the link of the left foot [-]: the sole box's MuJoCo body.
        right_foot: the link of the right foot [-].
        sole_height: height [m] of the sole plane in the foot links' frames (0: the link is the sole
            frame; below 0: a sole frame ``left_sole`` / ``right_sole`` is added that far below).
        pelvis: the root link [-]: the free joint's body, the pelvis orientation task's frame.
        torso: the link of the torso orientation task [-] (and a payload's body).
        pushed: the body a push acts on [-].
    """

    left_foot: str
    right_foot: str
    sole_height: float
    pelvis: str
    torso: str
    pushed: str


@dataclass(frozen=True)
class SoleBox:
    """The collision box under each foot, the only geom that touches the floor.

    Attributes:
        length: its length along the sole's x axis [m]: the support polygon P of the MPC.
        width: its width along y [m].
        center_x: its centre along the sole frame's x axis [m] (the foot reaches further one way).
        thickness: its thickness [m]; its bottom face lies in the sole plane.
        friction: the sliding friction coefficient of the box [-].
    """

    length: float
    width: float
    center_x: float
    thickness: float
    friction: float

    @property
    def half_size(self) -> tuple[float, float]:
        """(half length, half width) [m]."""
        return (self.length / 2, self.width / 2)


@dataclass(frozen=True)
class JointGroups:
    """Which joints are which.

    Attributes:
        legs: prefixes of the names of the leg joints [-] (the servos of :class:`ActuatorGains`
            ``*_legs``; the other joints get ``upper_body_scale`` of them).
        hip_yaw: the (left, right) hip yaw joints [-], whose limits bound the yaw increments.
    """

    legs: tuple[str, ...]
    hip_yaw: tuple[str, ...]


@dataclass(frozen=True)
class Posture:
    """The reference posture: the keyframe of the MJCF, the IK's posture task, the start of a walk.

    Attributes:
        srdf_state: the SRDF ``group_state`` to use [-] (empty: ``joints`` and ``angles``).
        joints: names of the joints set away from 0 [-] (without an SRDF state).
        angles: their angles [rad], one per name of ``joints``.
    """

    srdf_state: str = ""
    joints: tuple[str, ...] = ()
    angles: tuple[float, ...] = ()


@dataclass(frozen=True)
class WalkingGeometry:
    """The MPC geometry the robot's presets start from (its reasons are in the spec's comments).

    Attributes:
        com_height: the constant LIPM CoM height the robot walks at [m].
        feet_separation: delta, the lateral distance between the foot centres standing [m].
        com_region_half_length: half length along x of the CoM region C [m].
        com_region_half_width: half width along y of C [m].
        step_back: backward reach of the step region S [m].
        step_forward: forward reach of S [m].
        step_gap: the lateral gap between the soles at S's no-crossing bound [m] (S starts at the sole
            width plus this).
        step_lateral: lateral reach of S [m] (offset of the new sole from the support sole).
    """

    com_height: float
    feet_separation: float
    com_region_half_length: float
    com_region_half_width: float
    step_back: float
    step_forward: float
    step_gap: float
    step_lateral: float


@dataclass(frozen=True)
class WalkTuning:
    """The robot's tuning of the walking loop.

    Attributes:
        speed: the forward velocity command [m/s] of ``walk`` without ``--speed`` (Talos 0.3).
        landing_commitment: weight of the MPC's pin of the landing step [-] (the units of
            ``CostWeights.footstep``): the default of ``WalkSettings.landing_commitment``, where its
            meaning and Talos's sensitivity are.  Default 1e4 (Talos).
        double_support: the time at both ends of a step during which the swing foot stays on the
            ground [s], the default of ``WalkSettings.double_support``.  Default 0.1 (G1); Talos 0.05
            (its ``robot.toml`` gives the sensitivity).
        velocity_observer_gain: share [-] of the velocity innovation the MPC's initial state takes,
            in (0, 1]: the default of ``WalkSettings.velocity_observer_gain``, where its meaning is.
            Default 1 (the measured velocity, G1); Talos 0.05 (its ``robot.toml`` gives the reason).
        command_acceleration: the fastest [m/s^2] the velocity command is followed: the default of
            ``WalkSettings.command_acceleration``, where its meaning is.  Default ``inf`` (as
            commanded, G1); Talos 0.1 (its ``robot.toml`` gives the reason).
        com_offset_window: the window [steps] of the CoM offset observer, >= 0 (0: none): the default
            of ``WalkSettings.com_offset_window``, where its meaning is.  Default 0 (G1); Talos 4 (its
            ``robot.toml`` gives the reason).
        gravity_compensation: the share [-] of the static joint torques sent through the position
            servos, in [0, 1] (0: none): the default of ``WalkSettings.gravity_compensation``, where its
            meaning is.  Default 0 (G1); Talos 0.25 (its ``robot.toml`` gives the reason).
        stabilizer: the stabilizer's gains (:class:`~humanoid_srf.params.gains.StabilizerGains`).
    """

    speed: float = 0.3
    landing_commitment: float = 1e4
    double_support: float = 0.1
    velocity_observer_gain: float = 1.0
    command_acceleration: float = math.inf
    com_offset_window: int = 0
    gravity_compensation: float = 0.0
    stabilizer: StabilizerGains = field(default_factory=StabilizerGains)


@dataclass(frozen=True)
class RobotSpec:
    """One humanoid (module docstring).

    Attributes:
        name: the robot's name [-] (lower case; its folder in ``models/``).
        mass: the total mass of its URDF [kg] (checked when the model loads).
        model: its model files (:class:`ModelFiles`).
        frames: its frames (:class:`Frames`).
        sole: its sole box (:class:`SoleBox`).
        joints: its joint groups (:class:`JointGroups`).
        posture: its reference posture (:class:`Posture`).
        walking: the MPC geometry its presets start from (:class:`WalkingGeometry`).
        actuators: the servos of its generated MJCF (:class:`~humanoid_srf.params.gains.ActuatorGains`).
        ik: the IK's task weights (:class:`~humanoid_srf.params.gains.IKWeights`).
        walk: the walking loop's tuning (:class:`WalkTuning`).
        fall: when it has fallen (:class:`~humanoid_srf.params.gains.FallLimits`).
        source: the spec file it was read from (not a key of the file).
    """

    name: str
    mass: float
    model: ModelFiles
    frames: Frames
    sole: SoleBox
    joints: JointGroups
    posture: Posture
    walking: WalkingGeometry
    actuators: ActuatorGains = field(default_factory=ActuatorGains)
    ik: IKWeights = field(default_factory=IKWeights)
    walk: WalkTuning = field(default_factory=WalkTuning)
    fall: FallLimits = field(default_factory=FallLimits)
    source: Path = field(default=Path(), metadata={"toml": False})

    @property
    def folder(self) -> Path:
        """The folder of the spec file (its MJCF is there)."""
        return self.source.parent

    @property
    def mjcf_path(self) -> Path:
        """The generated MJCF beside the spec."""
        return self.folder / self.model.mjcf

    def sole_polygon(self) -> Polygon:
        """The sole box as the support polygon P (centred on the box's centre)."""
        return Polygon.centred_rectangle(self.sole.length, self.sole.width)

    def geometry(self, name: str | None = None, model: str | None = None) -> RobotGeometry:
        """The :class:`~humanoid_srf.params.types.RobotGeometry` of the robot's presets: its sole box,
        CoM height and regions (:class:`WalkingGeometry`), named ``name`` (default the robot's) and
        walked by ``model`` (default the robot's name)."""
        w = self.walking
        return RobotGeometry(
            name=self.name if name is None else name,
            com_height=w.com_height,
            sole=self.sole_polygon(),
            com_region=Polygon.centred_rectangle(2 * w.com_region_half_length, 2 * w.com_region_half_width),
            step_region=Polygon.rectangle(
                -w.step_back, w.step_forward, self.sole.width + w.step_gap, w.step_lateral
            ),
            feet_separation=w.feet_separation,
            model=self.name if model is None else model,
        )

    def validate(self) -> RobotSpec:
        """Raise :class:`ConfigError` naming the first bad field of the spec."""
        if not isinstance(self.name, str) or not NAME_PATTERN.fullmatch(self.name):
            raise ConfigError(
                "name", f"must be lower-case letters, digits and _ (a folder name), got {self.name!r}"
            )
        check_positive(self.mass, "mass")
        for f in dataclasses.fields(ModelFiles):
            if f.name != "srdf" and not getattr(self.model, f.name):
                raise ConfigError(f"model.{f.name}", "must not be empty")
        for name in ("left_foot", "right_foot", "pelvis", "torso", "pushed"):
            if not getattr(self.frames, name):
                raise ConfigError(f"frames.{name}", "must name a link of the URDF")
        if not (math.isfinite(self.frames.sole_height) and self.frames.sole_height <= 0.0):
            raise ConfigError(
                "frames.sole_height", f"must be a finite height <= 0 m, got {self.frames.sole_height}"
            )
        for name in ("length", "width", "thickness", "friction"):
            check_positive(getattr(self.sole, name), f"sole.{name}")
        if not (math.isfinite(self.sole.center_x) and abs(self.sole.center_x) < self.sole.length):
            raise ConfigError("sole.center_x", f"must be within the sole's length, got {self.sole.center_x}")
        if not self.joints.legs:
            raise ConfigError("joints.legs", "must give at least one prefix of the leg joints' names")
        if len(self.joints.hip_yaw) != 2:
            raise ConfigError(
                "joints.hip_yaw", f"must name the (left, right) hip yaw joints, got {self.joints.hip_yaw}"
            )
        self._validate_posture()
        for f in dataclasses.fields(WalkingGeometry):
            check = check_non_negative if f.name == "step_gap" else check_positive
            check(getattr(self.walking, f.name), f"walking.{f.name}")
        self.actuators.validate()
        self.ik.validate()
        check_non_negative(self.walk.speed, "walk.speed")
        check_non_negative(self.walk.landing_commitment, "walk.landing_commitment")
        check_non_negative(self.walk.double_support, "walk.double_support")
        check_share(self.walk.velocity_observer_gain, "walk.velocity_observer_gain")
        check_bound(self.walk.command_acceleration, "walk.command_acceleration")
        check_count(self.walk.com_offset_window, "walk.com_offset_window")
        check_fraction(self.walk.gravity_compensation, "walk.gravity_compensation")
        self.walk.stabilizer.validate()
        self.fall.validate()
        self.geometry().validate()
        return self

    def _validate_posture(self) -> None:
        posture = self.posture
        if bool(posture.srdf_state) == bool(posture.joints):
            raise ConfigError("posture", "give either srdf_state or joints and angles")
        if posture.srdf_state and not self.model.srdf:
            raise ConfigError("posture.srdf_state", "needs model.srdf")
        if len(posture.joints) != len(posture.angles):
            raise ConfigError(
                "posture.angles", f"has {len(posture.angles)} angles for {len(posture.joints)} joints"
            )
        for angle in posture.angles:
            if not (math.isfinite(angle) and abs(angle) <= 2 * math.pi):
                raise ConfigError("posture.angles", f"must be finite angles within +-2 pi rad, got {angle}")


def read_spec_dict(data: dict[str, Any], source: Path) -> RobotSpec:
    """The validated spec of the TOML document ``data`` read from ``source``."""
    keys = schema(RobotSpec)
    if not isinstance(data, dict):
        raise ConfigError("spec", "must be a table")
    unknown = sorted(set(data) - set(keys))
    if unknown:
        raise ConfigError(unknown[0], f"unknown key (known keys: {', '.join(sorted(keys))})")
    required = [k for k in keys if k not in PARTIAL_TABLES]
    for key in required:
        if key not in data:
            raise ConfigError(key, f"missing (a robot spec gives {', '.join(required)})")
    for key, sub in keys.items():
        if key in data and isinstance(sub, dict):
            check_table(data[key], key, sub, partial=key in (*PARTIAL_TABLES, "posture"))
    spec: RobotSpec = read_dataclass(RobotSpec, data, "", partial=True)
    return dataclasses.replace(spec, source=source).validate()


@functools.lru_cache(maxsize=32)
def load_spec(path: str | Path) -> RobotSpec:
    """Read and validate the spec file ``path`` (errors name the field, prefixed by the file)."""
    path = Path(path).resolve()
    data = read_toml(path, "robot.model")
    try:
        return read_spec_dict(data, path)
    except ConfigError as error:
        raise ConfigError(f"{path.name}: {error.field}", error.reason) from None


def spec_names(models: Path = MODELS_DIR) -> tuple[str, ...]:
    """The robots of ``models/`` that have a spec, sorted."""
    return tuple(sorted(p.parent.name for p in models.glob(f"*/{SPEC_FILE}")))


def builtin_spec(name: str) -> RobotSpec:
    """The spec of the robot ``name`` of ``models/``."""
    return resolve_spec(name)


def resolve_spec(model: str) -> RobotSpec:
    """The spec ``robot.model`` names: a robot of ``models/`` by name, or a spec file by path; a
    :class:`ConfigError` naming ``robot.model`` when it names none."""
    known = ", ".join(spec_names())
    if not model:
        raise ConfigError(
            "robot.model", f"names no simulated robot (a robot of models/: {known}, or a spec file)"
        )
    if NAME_PATTERN.fullmatch(model):
        path = MODELS_DIR / model / SPEC_FILE
        if not path.is_file():
            raise ConfigError(
                "robot.model", f"{model!r} has no simulated robot (robots with a spec: {known})"
            )
        return load_spec(path)
    return load_spec(Path(model).expanduser())


def check_walkable(config: WalkingConfig) -> RobotSpec:
    """The spec of the robot that walks ``config``, after checking that the configuration's geometry is
    that robot's: its sole polygon spans the simulated sole box (it may cut the corners, not leave the
    box), its CoM height is within :data:`COM_HEIGHT_TOLERANCE` of the robot's walking height, and its
    gravity is the simulator's.  Otherwise a :class:`ConfigError` naming the field (exit 2)."""
    spec = resolve_spec(config.robot.model)
    robot, half = config.robot, spec.sole.half_size
    lower, upper = robot.sole.bounds()
    box = spec.sole_polygon()
    spans = all(abs(v - h) <= SOLE_TOLERANCE for v, h in zip((*-lower, *upper), (*half, *half), strict=True))
    if not (spans and box.contains_polygon(robot.sole, SOLE_TOLERANCE)):
        size = upper - lower
        raise ConfigError(
            "robot.sole",
            f"spans {size[0]:.4f} x {size[1]:.4f} m about the foot centre, not the {spec.name} sole box "
            f"{spec.sole.length:.4f} x {spec.sole.width:.4f} m that the robot walks on",
        )
    height = spec.walking.com_height
    if abs(robot.com_height - height) > COM_HEIGHT_TOLERANCE:
        raise ConfigError(
            "robot.com_height",
            f"{robot.com_height} m is not within {COM_HEIGHT_TOLERANCE} m of the {height} m that {spec.name} "
            "walks at",
        )
    if robot.gravity != GRAVITY:
        raise ConfigError("robot.gravity", f"{robot.gravity} m/s^2 is not the simulator's {GRAVITY} m/s^2")
    return spec


__all__ = [
    "COM_HEIGHT_TOLERANCE",
    "MODELS_DIR",
    "Frames",
    "JointGroups",
    "ModelFiles",
    "Posture",
    "RobotSpec",
    "SoleBox",
    "WalkTuning",
    "WalkingGeometry",
    "builtin_spec",
    "check_walkable",
    "load_spec",
    "read_spec_dict",
    "resolve_spec",
    "spec_names",
]
