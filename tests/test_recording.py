"""The Rerun recorder: synthetic records in, a verified ``.rrd`` with the expected entities out."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from humanoid_srf.recording import (
    FrameRecord,
    MeshGeometry,
    PlanRecord,
    SceneConfig,
    WalkRecorder,
    record_walk,
)
from humanoid_srf.recording.readback import read_recording, verify_recording
from humanoid_srf.recording.rerun_log import footprint, quat_wxyz_to_xyzw, rotation_matrix

BODIES = ("base_link", "torso", "left_sole", "right_sole")
N_FRAMES = 100
RATE_HZ = 50.0
N_PLANS = 10
HORIZON = 16
SCENE = SceneConfig(sole_length=0.221, sole_width=0.134)
SERIES = [
    "plots/velocity/command_x",
    "plots/velocity/actual_x",
    "plots/velocity/command_y",
    "plots/velocity/actual_y",
    "plots/cop/x",
    "plots/cop/x_min",
    "plots/cop/x_max",
    "plots/cop/y",
    "plots/cop/y_min",
    "plots/cop/y_max",
    "plots/timing/mpc_ms",
    "plots/timing/ik_ms",
]


def box_mesh(name: str, body: str, half: float = 0.05) -> MeshGeometry:
    """A cube of half side ``half`` (8 vertices, 12 triangles)."""
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float) * half
    faces = [
        [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
        [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
    ]  # fmt: skip
    return MeshGeometry(
        name=name,
        body=body,
        vertices=corners,
        faces=faces,
        local_position=[0.0, 0.0, 0.01],
        local_quat_wxyz=[np.cos(0.1), 0.0, 0.0, np.sin(0.1)],
        rgba=[0.6, 0.6, 0.7, 1.0],
    )


def synthetic_frame(k: int) -> FrameRecord:
    """Frame ``k`` of a robot sliding forward at 0.2 m/s; every 10th frame has no measured CoP."""
    t = k / RATE_HZ
    x = 0.2 * t
    positions = np.array([[x, 0.0, 1.0], [x, 0.0, 1.3], [x, 0.1, 0.0], [x, -0.1, 0.0]])
    quats = np.tile([1.0, 0.0, 0.0, 0.0], (len(BODIES), 1))
    support = np.array(
        [[x + 0.11, 0.17, 0.0], [x - 0.11, 0.17, 0.0], [x - 0.11, -0.17, 0.0], [x + 0.11, -0.17, 0.0]]
    )
    return FrameRecord(
        time=t,
        body_names=BODIES,
        body_positions=positions,
        body_quats_wxyz=quats,
        com=[x, 0.01, 0.88],
        com_reference=[x, 0.0, 0.88],
        cop_measured=None if k % 10 == 0 else [x + 0.01, 0.02, 0.0],
        capture_point=[x + 0.06, 0.0, 0.0],
        support_polygon=support[: 3 + k % 2],  # the polygon size changes between frames
        left_foot=positions[2],
        right_foot=positions[3],
        com_velocity=[0.2, 0.0],
        velocity_command=[0.2, 0.0],
        cop_bounds=[[x - 0.11, x + 0.11], [-0.17, 0.17]],
        mpc_ms=1.5,
        ik_ms=0.2,
    )


def synthetic_plan(i: int) -> PlanRecord:
    """Plan ``i`` (every 10 frames) with a varying number of planned footsteps."""
    t = i * 10 / RATE_HZ
    m = 1 + i % 3
    steps = np.array([[0.2 * t + 0.15 * (j + 1), 0.1 * (-1) ** j] for j in range(m)])
    s = np.linspace(0.0, 1.6, HORIZON + 1)
    return PlanRecord(
        time=t,
        footsteps=steps,
        predicted_com=np.column_stack([0.2 * (t + s), 0.02 * np.sin(s)]),
        predicted_cop=np.column_stack([0.2 * (t + s), 0.05 * np.sign(np.sin(3 * s))]),
        support_foot=[0.2 * t, 0.1],
        com_height=0.88,
    )


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A recording of the synthetic walk, written once for the module."""
    meshes = [box_mesh("visual_0", body) for body in BODIES] + [box_mesh("visual_1", "torso", 0.03)]
    path = tmp_path_factory.mktemp("rrd") / "walk.rrd"
    frames = [synthetic_frame(k) for k in range(N_FRAMES)]
    plans = [synthetic_plan(i) for i in range(N_PLANS)]
    return record_walk(path, meshes, frames, plans, "**certified**: yes", scene=SCENE, app_id="test_walk")


def test_file_verifies(recording: Path) -> None:
    result = verify_recording(recording)
    assert result.returncode == 0, result.stdout + result.stderr


def test_static_scene(recording: Path) -> None:
    contents = read_recording(recording)
    assert contents.application_ids == ("test_walk",)
    assert contents.num_blueprints == 1
    meshes = [p for p in contents.under("world/robot") if "Mesh3D" in contents.entities[p].archetypes()]
    assert sorted(meshes) == sorted(
        [f"world/robot/{b}/visual_0" for b in BODIES] + ["world/robot/torso/visual_1"]
    )
    for path in meshes:
        assert "Mesh3D:vertex_positions" in contents.entities[path].static_components
    assert "Boxes3D:half_sizes" in contents.entities["world/floor"].static_components
    assert "TextDocument:text" in contents.entities["certificate"].static_components


def test_time_series(recording: Path) -> None:
    contents = read_recording(recording)
    n_cop = sum(1 for k in range(N_FRAMES) if k % 10 != 0)
    for body in BODIES:
        entity = contents.entities[f"world/robot/{body}"]
        assert {"Transform3D:translation", "Transform3D:quaternion"} <= entity.temporal_components
        assert contents.times(f"world/robot/{body}") == N_FRAMES
    for name in ("com", "com_reference", "capture_point", "feet", "support_polygon"):
        assert contents.times(f"world/{name}") == N_FRAMES, name
    assert contents.times("world/cop") == n_cop
    for path in SERIES:
        expected = n_cop if path in ("plots/cop/x", "plots/cop/y") else N_FRAMES
        assert contents.times(path) == expected, path
        assert "Scalars:scalars" in contents.entities[path].temporal_components
    for path in ("world/plan/footsteps", "world/plan/com", "world/plan/cop"):
        assert contents.times(path) == N_PLANS, path
        assert "LineStrips3D:strips" in contents.entities[path].temporal_components


def test_incremental_recorder_matches(tmp_path: Path) -> None:
    path = tmp_path / "inc.rrd"
    with WalkRecorder(path, [box_mesh("m", "torso")], SCENE) as recorder:
        for k in range(20):
            recorder.add_frame(synthetic_frame(k))
        recorder.add_plan(synthetic_plan(0))
        recorder.set_certificate("certificate text")
    with pytest.raises(RuntimeError):
        recorder.add_frame(synthetic_frame(21))
    assert verify_recording(path).returncode == 0
    contents = read_recording(path)
    assert contents.times("world/robot/torso") == 20
    assert contents.times("world/plan/footsteps") == 1


def test_records_validate_and_copy() -> None:
    buffer = np.zeros((len(BODIES), 3))
    frame = synthetic_frame(1)
    kwargs = {name: getattr(frame, name) for name in frame.__dataclass_fields__}
    copy = FrameRecord(**{**kwargs, "body_positions": buffer})
    buffer[:] = 1.0
    assert np.all(copy.body_positions == 0.0)
    with pytest.raises(ValueError, match="body_positions"):
        FrameRecord(**{**kwargs, "body_positions": np.zeros((2, 3))})
    with pytest.raises(ValueError, match="face index"):
        MeshGeometry(name="bad", body="b", vertices=np.zeros((3, 3)), faces=[[0, 1, 3]])
    with pytest.raises(ValueError):
        SceneConfig(sole_length=0.0, sole_width=0.1)


def test_body_names_must_not_change(tmp_path: Path) -> None:
    recorder = WalkRecorder(tmp_path / "names.rrd", [], SCENE)
    recorder.add_frame(synthetic_frame(0))
    frame = synthetic_frame(1)
    kwargs = {name: getattr(frame, name) for name in frame.__dataclass_fields__}
    with pytest.raises(ValueError, match="body_names"):
        recorder.add_frame(FrameRecord(**{**kwargs, "body_names": ("a", "b", "c", "d")}))
    recorder.close()


def test_mesh_pose_and_footprint_geometry() -> None:
    quarter_turn_z = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]
    assert np.allclose(rotation_matrix(quarter_turn_z) @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    rect = footprint(np.array([1.0, 2.0]), np.pi / 2, 0.2, 0.1, 0.0)
    assert rect.shape == (5, 3) and np.allclose(rect[0], rect[-1])
    assert np.allclose(np.ptp(rect[:, :2], axis=0), [0.1, 0.2])  # turned by 90°: length along y
    assert np.allclose(rect[:4, :2].mean(axis=0), [1.0, 2.0])
    assert np.allclose(quat_wxyz_to_xyzw(np.array([1.0, 2.0, 3.0, 4.0])), [2.0, 3.0, 4.0, 1.0])
