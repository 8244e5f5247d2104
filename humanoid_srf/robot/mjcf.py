"""Build (and load) the MuJoCo MJCF a robot spec walks in, generated from its URDF.

For a spec (:class:`~humanoid_srf.params.spec.RobotSpec`) the generator makes:

* a free joint on the pelvis link;
* visual meshes kept (group 1, no collision); all URDF collision geoms removed;
* one collision box under each foot (:data:`SOLE_BOX_GEOMS`, the spec's ``[sole]``), bottom in the sole
  plane, colliding with the floor only (Talos's collision meshes overlap between links; G1's are four
  spheres per foot);
* a position actuator on each hinge joint (``[actuators]``: kp and kv per N m of effort limit on the
  legs, a fraction of both elsewhere), armature, joint damping;
* ``implicitfast`` integrator, 2 ms timestep, elliptic friction cones, floor plane, light, the
  reference posture as keyframe.

The cones are elliptic because MuJoCo's default pyramidal cone lets a loaded sole creep well inside
its friction cone: on Talos at a floor friction of 0.47, whose walk asks for a tangential force of
about 0.1 of the normal one, the support sole slid up to 17.6 mm in one step with a pyramidal cone
and 3.9 mm with an elliptic one, as it does at a friction of 1 (2.0 mm across the step's direction).
The friction coefficient then decides what it should, whether a sole slides once the contact force
leaves the cone, and not how far it creeps.

The committed XML has a placeholder ``meshdir``; :func:`load_mujoco_model` resolves it to the installed
robots folder.  Regenerate with ``python -m humanoid_srf.robot.mjcf`` (every robot of ``models/``;
``--check``: exit 1 if one is out of date).
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import mujoco
import numpy as np

from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.params.spec import RobotSpec, builtin_spec, spec_names
from humanoid_srf.robot.model import load_robot_model
from humanoid_srf.robot.paths import RobotDataNotFoundError, robot_file, robots_dir
from humanoid_srf.robot.srdf import read_group_state

MESHDIR_PLACEHOLDER = "EXAMPLE_ROBOT_DATA_ROBOTS"
"""Value of ``<compiler meshdir=...>`` in the committed XML, replaced by the robots folder at load time."""

PACKAGE_PREFIX = "package://example-robot-data/robots/"

SOLE_BOX_GEOMS = ("left_sole_box", "right_sole_box")
FLOOR_GEOM = "floor"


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


def build_spec(robot: RobotSpec) -> mujoco.MjSpec:
    """Build the walking model of ``robot`` as an (uncompiled) :class:`mujoco.MjSpec` with meshdir set
    to the installed robots folder."""
    spec = mujoco.MjSpec.from_string(_urdf_with_mujoco_options(robot_file(robot.model.urdf).read_text()))
    spec.modelname = robot.model.modelname
    spec.meshdir = str(robots_dir())
    spec.option.timestep = 0.002
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC

    # Collision meshes out, visuals stay (group 1, contype = conaffinity = 0).
    for geom in list(spec.geoms):
        if _is_collision_geom(geom):
            spec.delete(geom)
    used = {g.meshname for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)

    spec.body(robot.frames.pelvis).add_freejoint(name="root_joint")
    _add_sole_boxes(spec, robot)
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

    _add_actuators(spec, robot)
    return spec


def _add_sole_boxes(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    """One box per foot (:data:`SOLE_BOX_GEOMS`): bottom face in the sole plane, colliding with the floor
    only (contype 1 / conaffinity 0 against the floor's contype 0 / conaffinity 1)."""
    sole = robot.sole
    bodies = (robot.frames.left_foot, robot.frames.right_foot)
    for body_name, geom_name in zip(bodies, SOLE_BOX_GEOMS, strict=True):
        box = spec.body(body_name).add_geom()
        box.name = geom_name
        box.type = mujoco.mjtGeom.mjGEOM_BOX
        box.size = [sole.length / 2, sole.width / 2, sole.thickness / 2]
        box.pos = [sole.center_x, 0.0, robot.frames.sole_height + sole.thickness / 2]
        box.contype = 1
        box.conaffinity = 0
        box.condim = 3
        box.friction = [sole.friction, 0.005, 0.0001]
        box.density = 0.0
        box.group = 3
        box.rgba = [0.8, 0.3, 0.2, 0.5]


def _add_actuators(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    """A position servo on every hinge joint (``robot.actuators``), ctrl range = joint range, force
    range = the URDF's effort limit; armature and least damping on the joint."""
    gains = robot.actuators
    for joint in spec.joints:
        if joint.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        effort = float(joint.actfrcrange[1])
        scale = 1.0 if joint.name.startswith(robot.joints.legs) else gains.upper_body_scale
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


def _reference_qpos(robot: RobotSpec, model: mujoco.MjModel) -> np.ndarray:
    """MuJoCo ``qpos`` of the reference posture: the SRDF state as the file gives it, or the spec's
    joint angles on the base height of :func:`~humanoid_srf.robot.model.reference_configuration`
    (joints by name, quaternion reordered to wxyz)."""
    if robot.posture.srdf_state:
        ref = read_group_state(robot_file(robot.model.srdf), robot.posture.srdf_state)
        base_xyz, quat_xyzw, joints = ref.base_xyz, ref.base_quat_xyzw, ref.joints
    else:
        q = load_robot_model(robot).q_ref
        base_xyz, quat_xyzw = q[0:3], q[3:7]
        joints = dict(zip(robot.posture.joints, robot.posture.angles, strict=True))
    qpos = model.qpos0.copy()
    qpos[0:3] = base_xyz
    x, y, z, w = quat_xyzw
    qpos[3:7] = [w, x, y, z]
    for name, value in joints.items():
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid >= 0:
            qpos[model.jnt_qposadr[jid]] = value
    return qpos


def generate_xml(robot: RobotSpec) -> str:
    """Return the MJCF text to commit (meshdir replaced by :data:`MESHDIR_PLACEHOLDER`)."""
    spec = build_spec(robot)
    model = spec.compile()
    qpos = _reference_qpos(robot, model)
    key = spec.add_key()
    key.name = robot.posture.srdf_state or "reference"
    key.qpos = qpos
    key.ctrl = qpos[model.jnt_qposadr[model.actuator_trnid[:, 0]]]
    xml = spec.to_xml()
    xml, n = re.subn(r'meshdir="[^"]*"', f'meshdir="{MESHDIR_PLACEHOLDER}"', xml, count=1)
    if n != 1:
        raise RuntimeError("generated XML has no meshdir attribute")
    return xml


def write_xml(robot: RobotSpec, path: Path | None = None) -> Path:
    """Generate the MJCF of ``robot`` and write it to ``path`` (default: beside its spec), atomically."""
    path = robot.mjcf_path if path is None else path
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, generate_xml(robot))
    return path


def load_mujoco_spec(robot: RobotSpec) -> mujoco.MjSpec:
    """Parse the committed MJCF of ``robot`` and point its meshdir at the installed robots folder.

    Raises:
        FileNotFoundError: the MJCF file is missing.
        RobotDataNotFoundError: the robot's mesh folder is missing.
    """
    path = robot.mjcf_path
    if not path.is_file():
        raise FileNotFoundError(
            f"MJCF model not found: {path} (regenerate with `python -m humanoid_srf.robot.mjcf`)"
        )
    spec = mujoco.MjSpec.from_file(str(path))
    if spec.meshdir in ("", MESHDIR_PLACEHOLDER) or not Path(spec.meshdir).is_dir():
        meshdir = robots_dir()
        if not (meshdir / robot.model.meshes).is_dir():
            raise RobotDataNotFoundError(f"{robot.name} mesh folder", [meshdir / robot.model.meshes])
        spec.meshdir = str(meshdir)
    return spec


def load_mujoco_model(robot: RobotSpec) -> mujoco.MjModel:
    """Compile the committed MJCF of ``robot`` with meshes resolved from the installed robots folder."""
    return load_mujoco_spec(robot).compile()


def main(argv: list[str] | None = None) -> None:
    """Command line: regenerate the committed MJCF of each robot (or check them with ``--check``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--robot", action="append", choices=spec_names(), help="a robot of models/ (default: every one)"
    )
    parser.add_argument("--check", action="store_true", help="exit 1 if a file differs from a fresh build")
    args = parser.parse_args(argv)
    robots = [builtin_spec(name) for name in (args.robot or spec_names())]
    if args.check:
        stale = [
            r for r in robots if not (r.mjcf_path.is_file() and r.mjcf_path.read_text() == generate_xml(r))
        ]
        for robot in robots:
            print(f"{robot.mjcf_path}: {'OUT OF DATE' if robot in stale else 'up to date'}")
        raise SystemExit(1 if stale else 0)
    for robot in robots:
        print(f"wrote {write_xml(robot)}")


if __name__ == "__main__":
    main()
