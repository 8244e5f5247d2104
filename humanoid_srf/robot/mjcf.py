"""Build (and load) the MuJoCo MJCF of Talos used for walking.

The model is generated from ``talos_data/robots/talos_reduced.urdf`` (example-robot-data):

* free joint on ``base_link``;
* visual meshes kept (group 1, no collision); all URDF collision meshes removed;
* one collision box under each sole (``left_sole_link``/``right_sole_link``), bottom flush with the sole
  frame, colliding with the floor only (Talos's collision meshes overlap between links);
* a position actuator on each of the 32 actuated joints (kp = 100 x effort limit, kv = 2.2 x effort on legs,
  half of both elsewhere), armature 0.1 (the SRDF rotor inertia x gear ratio^2), joint damping;
* ``implicitfast`` integrator, 2 ms timestep, floor plane, light, ``half_sitting`` keyframe (from the SRDF).

The committed XML has a placeholder ``meshdir``; :func:`load_mujoco_model` resolves it to the installed robots
folder. Regenerate with ``python -m humanoid_srf.robot.mjcf``.
"""

from __future__ import annotations

import argparse
import re
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.robot.constants import SOLE_CENTER_X, SOLE_HALF_LENGTH, SOLE_HALF_THICKNESS, SOLE_HALF_WIDTH
from humanoid_srf.robot.paths import RobotDataNotFoundError, robots_dir, talos_srdf, talos_urdf
from humanoid_srf.robot.srdf import read_group_state

MESHDIR_PLACEHOLDER = "EXAMPLE_ROBOT_DATA_ROBOTS"
"""Value of ``<compiler meshdir=...>`` in the committed XML, replaced by the robots folder at load time."""

PACKAGE_PREFIX = "package://example-robot-data/robots/"
REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_MJCF_PATH = REPO_ROOT / "models" / "talos" / "talos_walk.xml"

SOLE_BODIES = ("left_sole_link", "right_sole_link")
SOLE_BOX_GEOMS = ("left_sole_box", "right_sole_box")
FLOOR_GEOM = "floor"


@dataclass(frozen=True)
class ActuatorGains:
    """Position-servo gains as multiples of each joint's URDF effort limit."""

    kp_per_effort_legs: float = 100.0
    kv_per_effort_legs: float = 2.2
    upper_body_scale: float = 0.5
    armature: float = 0.1
    min_damping: float = 1.0


def _urdf_with_mujoco_options(urdf_text: str) -> str:
    """Strip ``package://`` prefixes and add the MuJoCo compiler options the Talos URDF needs."""
    text = urdf_text.replace(PACKAGE_PREFIX, "")
    options = '<mujoco><compiler strippath="false" discardvisual="false" fusestatic="false"/></mujoco>'
    text, n = re.subn(r"(<robot\b[^>]*>)", r"\1" + options, text, count=1)
    if n != 1:
        raise ValueError("no <robot> element in the URDF")
    return text


def _is_collision_geom(geom: mujoco.MjsGeom) -> bool:
    return not (geom.contype == 0 and geom.conaffinity == 0)


def build_spec(gains: ActuatorGains | None = None) -> mujoco.MjSpec:
    """Build the Talos walking model as an (uncompiled) :class:`mujoco.MjSpec` with meshdir set to the
    installed robots folder."""
    gains = gains or ActuatorGains()
    spec = mujoco.MjSpec.from_string(_urdf_with_mujoco_options(talos_urdf().read_text()))
    spec.modelname = "talos_walk"
    spec.meshdir = str(robots_dir())
    spec.option.timestep = 0.002
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST

    # Collision meshes out, visuals stay (group 1, contype = conaffinity = 0).
    for geom in list(spec.geoms):
        if _is_collision_geom(geom):
            spec.delete(geom)
    used = {g.meshname for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)

    spec.body("base_link").add_freejoint(name="root_joint")

    # Sole boxes: collide with the floor only (contype 1 / conaffinity 0 vs floor contype 0 / conaffinity 1).
    for body_name, geom_name in zip(SOLE_BODIES, SOLE_BOX_GEOMS, strict=True):
        box = spec.body(body_name).add_geom()
        box.name = geom_name
        box.type = mujoco.mjtGeom.mjGEOM_BOX
        box.size = [SOLE_HALF_LENGTH, SOLE_HALF_WIDTH, SOLE_HALF_THICKNESS]
        box.pos = [SOLE_CENTER_X, 0.0, SOLE_HALF_THICKNESS]  # bottom face in the sole frame's z = 0 plane
        box.contype = 1
        box.conaffinity = 0
        box.condim = 3
        box.friction = [1.0, 0.005, 0.0001]
        box.density = 0.0
        box.group = 3
        box.rgba = [0.8, 0.3, 0.2, 0.5]

    world = spec.worldbody
    floor = world.add_geom()
    floor.name = FLOOR_GEOM
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [0.0, 0.0, 0.05]
    floor.contype = 0
    floor.conaffinity = 1
    floor.rgba = [0.6, 0.65, 0.7, 1.0]
    light = world.add_light()
    light.name = "sun"
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    light.pos = [0.0, 0.0, 4.0]
    light.dir = [0.3, 0.2, -1.0]
    light.diffuse = [0.8, 0.8, 0.8]

    for joint in spec.joints:
        if joint.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        effort = float(joint.actfrcrange[1])
        scale = 1.0 if joint.name.startswith("leg_") else gains.upper_body_scale
        joint.armature = gains.armature
        joint.damping = np.maximum(np.asarray(joint.damping), [gains.min_damping, 0.0, 0.0])
        act = spec.add_actuator()
        act.name = joint.name.removesuffix("_joint")
        act.target = joint.name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.set_to_position(
            kp=scale * gains.kp_per_effort_legs * effort, kv=scale * gains.kv_per_effort_legs * effort
        )
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = joint.range
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-effort, effort]
    return spec


def _half_sitting_qpos(model: mujoco.MjModel) -> np.ndarray:
    """MuJoCo ``qpos`` of the SRDF ``half_sitting`` state (joints by name, quaternion reordered to wxyz)."""
    ref = read_group_state(talos_srdf(), "half_sitting")
    qpos = model.qpos0.copy()
    qpos[0:3] = ref.base_xyz
    x, y, z, w = ref.base_quat_xyzw
    qpos[3:7] = [w, x, y, z]
    for name, value in ref.joints.items():
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid >= 0:
            qpos[model.jnt_qposadr[jid]] = value
    return qpos


def generate_xml(gains: ActuatorGains | None = None) -> str:
    """Return the MJCF text to commit (meshdir replaced by :data:`MESHDIR_PLACEHOLDER`)."""
    spec = build_spec(gains)
    model = spec.compile()
    qpos = _half_sitting_qpos(model)
    key = spec.add_key()
    key.name = "half_sitting"
    key.qpos = qpos
    key.ctrl = qpos[model.jnt_qposadr[model.actuator_trnid[:, 0]]]
    xml = spec.to_xml()
    xml, n = re.subn(r'meshdir="[^"]*"', f'meshdir="{MESHDIR_PLACEHOLDER}"', xml, count=1)
    if n != 1:
        raise RuntimeError("generated XML has no meshdir attribute")
    return xml


def write_xml(path: Path = DEFAULT_MJCF_PATH, gains: ActuatorGains | None = None) -> Path:
    """Generate the MJCF and write it to ``path`` (atomically)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, generate_xml(gains))
    return path


def load_mujoco_spec(path: Path | str = DEFAULT_MJCF_PATH) -> mujoco.MjSpec:
    """Parse the committed MJCF and point its meshdir at the installed robots folder.

    Raises:
        FileNotFoundError: the MJCF file is missing.
        RobotDataNotFoundError: the example-robot-data robots folder (mesh dir) is missing.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(
            f"MJCF model not found: {path} (regenerate with `python -m humanoid_srf.robot.mjcf`)"
        )
    spec = mujoco.MjSpec.from_file(str(path))
    if spec.meshdir in ("", MESHDIR_PLACEHOLDER) or not Path(spec.meshdir).is_dir():
        meshdir = robots_dir()
        if not (meshdir / "talos_data" / "meshes").is_dir():
            raise RobotDataNotFoundError("Talos mesh folder", [meshdir / "talos_data" / "meshes"])
        spec.meshdir = str(meshdir)
    return spec


def load_mujoco_model(path: Path | str = DEFAULT_MJCF_PATH) -> mujoco.MjModel:
    """Compile the committed Talos MJCF with meshes resolved from the installed robots folder."""
    return load_mujoco_spec(path).compile()


def main(argv: list[str] | None = None) -> None:
    """Command line: regenerate the committed MJCF (or check it with ``--check``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_MJCF_PATH)
    parser.add_argument("--check", action="store_true", help="exit 1 if the file differs from a fresh build")
    args = parser.parse_args(argv)
    if args.check:
        same = args.out.is_file() and args.out.read_text() == generate_xml()
        print(f"{args.out}: {'up to date' if same else 'OUT OF DATE'}")
        raise SystemExit(0 if same else 1)
    print(f"wrote {write_xml(args.out)}")


if __name__ == "__main__":
    main()
