"""Visual meshes of a compiled MuJoCo model as :class:`~humanoid_srf.records.MeshGeometry`, and the
recorder of a robot's walk built from them.

Taken from ``mesh_vert`` / ``mesh_face`` with each geom's pose in its body, so no package path is
needed (the meshes were resolved when the model was compiled).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from humanoid_srf.params.spec import RobotSpec
from humanoid_srf.recording.rerun_log import WalkRecorder
from humanoid_srf.records import MeshGeometry, SceneConfig
from humanoid_srf.robot.mjcf import load_mujoco_model

#: Geom group of the visual meshes in the walking model (collision boxes are in group 3).
VISUAL_GROUP = 1


def visual_meshes(model: mujoco.MjModel, group: int = VISUAL_GROUP) -> list[MeshGeometry]:
    """One :class:`MeshGeometry` per mesh geom of ``group``, attached to its body by name."""
    meshes: list[MeshGeometry] = []
    used: set[tuple[str, str]] = set()
    for g in range(model.ngeom):
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH or model.geom_group[g] != group:
            continue
        mesh = int(model.geom_dataid[g])
        v0, nv = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
        f0, nf = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
        body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.geom_bodyid[g]))
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_MESH, mesh) or f"mesh{mesh}"
        if (body, name) in used:  # names must be unique within a body
            name = f"{name}_{g}"
        used.add((body, name))
        meshes.append(
            MeshGeometry(
                name=name,
                body=body,
                vertices=model.mesh_vert[v0 : v0 + nv],
                faces=model.mesh_face[f0 : f0 + nf],
                local_position=model.geom_pos[g],
                local_quat_wxyz=model.geom_quat[g],
                rgba=np.clip(model.geom_rgba[g], 0.0, 1.0),
            )
        )
    return meshes


def robot_recorder(spec: RobotSpec, path: str | Path, certificate_text: str = "") -> WalkRecorder:
    """A :class:`WalkRecorder` for the walking model of ``spec``: its visual meshes, soles drawn at size."""
    scene = SceneConfig(spec.sole.length, spec.sole.width)
    return WalkRecorder(
        path, visual_meshes(load_mujoco_model(spec)), scene, certificate_text=certificate_text
    )
