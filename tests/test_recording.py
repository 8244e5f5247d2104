"""The Rerun recorder: synthetic records in, a verified ``.rrd`` with the expected entities and
blueprint out."""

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
from humanoid_srf.recording.blueprint import VIEW_3D, VIEW_TOP
from humanoid_srf.recording.columns import active_rows
from humanoid_srf.recording.geometry import footprints_xy, moving_average, topdown
from humanoid_srf.recording.readback import read_blueprint, read_recording, verify_recording
from humanoid_srf.recording.rerun_log import footprint, quat_wxyz_to_xyzw, rotation_matrix
from humanoid_srf.recording.scene3d import FOLLOW_ENTITY, FOLLOW_HALF_EXTENT
from humanoid_srf.recording.style import PUSH_ARROW_M_PER_N, PUSH_ARROW_STANDOFF_M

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
#: Frames in which a push acts (two pushes): arrows there, an empty row after each.
PUSH_FRAMES = [*range(40, 45), *range(70, 73)]
PUSH_FORCE = np.array([0.0, 150.0, 0.0])
#: The first frames have no plan yet, so no ZMP reference.
NO_PLAN_FRAMES = 5
TOP = "topdown/world"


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


def synthetic_frame(k: int, *, optional: bool = True, **overrides: object) -> FrameRecord:
    """Frame ``k`` of a robot sliding forward at 0.2 m/s; every 10th frame has no measured CoP.

    With ``optional``: a DCM reference in every frame, a ZMP reference from frame
    :data:`NO_PLAN_FRAMES` on, pushes in :data:`PUSH_FRAMES`, and no stabilizer (no desired ZMP).
    ``overrides`` replace optional fields.
    """
    t = k / RATE_HZ
    x = 0.2 * t
    positions = np.array([[x, 0.0, 1.0], [x, 0.0, 1.3], [x, 0.1, 0.0], [x, -0.1, 0.0]])
    quats = np.tile([1.0, 0.0, 0.0, 0.0], (len(BODIES), 1))
    support = np.array(
        [[x + 0.11, 0.17, 0.0], [x - 0.11, 0.17, 0.0], [x - 0.11, -0.17, 0.0], [x + 0.11, -0.17, 0.0]]
    )
    pushed = optional and k in PUSH_FRAMES
    extras = {
        "dcm_reference": [x + 0.055, 0.0] if optional else None,
        "zmp_reference": [x + 0.005, 0.01] if optional and k >= NO_PLAN_FRAMES else None,
        "push_force": PUSH_FORCE if pushed else None,
        "push_point": positions[0] if pushed else None,
    }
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
        right_foot_yaw=RIGHT_SOLE_YAW,
        com_velocity=[0.2, 0.0],
        velocity_command=[0.2, 0.0],
        cop_bounds=[[x - 0.11, x + 0.11], [-0.17, 0.17]],
        mpc_ms=1.5,
        ik_ms=0.2,
        **{**extras, **overrides},
    )


#: Measured yaw of the right sole in the synthetic frames [rad] (the left one stays 0).
RIGHT_SOLE_YAW = 0.3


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


# ------------------------------------------------------------------ what a walking engineer looks at


def _rows(path: Path, entity: str, component: str) -> list[object]:
    """The values of ``component`` of ``entity``, row by row in time order (for geometry checks)."""
    from rerun.chunk import RrdReader

    reader = RrdReader(path)
    rows: list[tuple[int, object]] = []
    for chunk in reader.stream(store=reader.recordings()[0]).to_chunks():
        if str(chunk.entity_path).lstrip("/") != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        if component in batch.schema.names:
            times = batch.column("sim_time").cast("int64").to_pylist()
            rows += list(zip(times, batch.column(component).to_pylist(), strict=True))
    return [value for _, value in sorted(rows, key=lambda row: row[0])]


def test_dcm_and_zmp_series(recording: Path) -> None:
    contents = read_recording(recording)
    n_cop = sum(1 for k in range(N_FRAMES) if k % 10 != 0)
    for axis in "xy":
        assert contents.times(f"plots/dcm/{axis}/measured") == N_FRAMES
        assert contents.times(f"plots/dcm/{axis}/reference") == N_FRAMES
        assert contents.times(f"plots/zmp/{axis}/reference") == N_FRAMES - NO_PLAN_FRAMES
        assert contents.times(f"plots/zmp/{axis}/measured") == n_cop
        assert f"plots/zmp/{axis}/desired" not in contents.entities  # no stabilizer: nothing logged
        assert "SeriesLines:names" in contents.entities[f"plots/dcm/{axis}/reference"].static_components


def test_top_view(recording: Path) -> None:
    contents = read_recording(recording)
    assert contents.times(TOP) == N_FRAMES
    assert "Transform3D:translation" in contents.entities[TOP].temporal_components
    assert "LineStrips2D:strips" in contents.entities[f"{TOP}/grid"].static_components
    for name in ("feet", "support_polygon", "com", "dcm", "dcm_reference", "cop", "zmp_reference"):
        assert contents.times(f"{TOP}/{name}") == N_FRAMES, name  # absent in a frame: an empty row
    for name in ("footsteps", "cop", "com"):
        assert contents.times(f"{TOP}/plan/{name}") == N_PLANS, name
    assert f"{TOP}/zmp_desired" not in contents.entities
    # The view follows the smoothed CoM: the frame's translation is minus it, y flipped.
    translation = np.array(_rows(recording, TOP, "Transform3D:translation"))[:, 0]
    x = 0.2 * np.arange(N_FRAMES) / RATE_HZ
    interior = slice(50, 60)  # away from the ends, the centred average of a line is the line
    assert np.allclose(translation[interior, 0], -x[interior])
    assert np.allclose(translation[interior, 1], 0.01)  # CoM y = 0.01 seen from above is -0.01
    # Both measured soles as sole-sized rectangles, in view coordinates (x, -y).
    soles = np.array(_rows(recording, f"{TOP}/feet", "LineStrips2D:strips")[10])
    assert soles.shape == (2, 5, 2)
    assert np.allclose(soles[0, :4].mean(axis=0), [0.2 * 10 / RATE_HZ, -0.1])  # left sole at y = +0.1
    assert np.allclose(np.ptp(soles[0], axis=0), [SCENE.sole_length, SCENE.sole_width])


def test_measured_soles_in_3d_are_turned_outlines(recording: Path) -> None:
    """The 3-D scene draws each measured sole as its outline at the sole's height, turned by its yaw."""
    soles = np.array(_rows(recording, "world/feet", "LineStrips3D:strips")[10])
    frame = synthetic_frame(10)
    assert soles.shape == (2, 5, 3)
    for sole, center, yaw in (
        (soles[0], frame.left_foot, frame.left_foot_yaw),
        (soles[1], frame.right_foot, frame.right_foot_yaw),
    ):
        assert np.allclose(sole[:4].mean(axis=0), center, atol=1e-6)
        edge = sole[0, :2] - sole[1, :2]  # first edge, reversed: along +x of the sole frame
        assert np.isclose(np.linalg.norm(edge), SCENE.sole_length, atol=1e-6)
        assert np.isclose(np.arctan2(edge[1], edge[0]), yaw, atol=1e-6)
    assert frame.right_foot_yaw == RIGHT_SOLE_YAW != 0.0


def test_pushes_drawn_while_they_act(recording: Path) -> None:
    contents = read_recording(recording)
    for entity in ("world/push", f"{TOP}/push"):
        assert contents.times(entity) == len(PUSH_FRAMES) + 2, entity  # + an empty row after each push
    vectors = _rows(recording, "world/push", "Arrows3D:vectors")
    origins = _rows(recording, "world/push", "Arrows3D:origins")
    assert [len(v) for v in vectors] == [1] * 5 + [0] + [1] * 3 + [0]
    tip = np.array(origins[0][0]) + np.array(vectors[0][0])
    pelvis = synthetic_frame(PUSH_FRAMES[0]).push_point
    direction = PUSH_FORCE / np.linalg.norm(PUSH_FORCE)
    assert np.allclose(tip, pelvis - PUSH_ARROW_STANDOFF_M * direction, atol=1e-6)  # points at the pelvis
    top = _rows(recording, f"{TOP}/push", "Arrows2D:origins")[0][0]
    top_vector = _rows(recording, f"{TOP}/push", "Arrows2D:vectors")[0][0]
    assert np.allclose(np.add(top, top_vector), topdown(pelvis), atol=1e-6)  # ends at it, seen from above
    assert np.allclose(vectors[0][0], PUSH_FORCE * PUSH_ARROW_M_PER_N)
    assert _rows(recording, "world/push", "Arrows3D:labels")[0] == ["150 N"]


def test_follow_target(recording: Path) -> None:
    contents = read_recording(recording)
    assert contents.times(FOLLOW_ENTITY) == N_FRAMES
    corners = np.array(_rows(recording, FOLLOW_ENTITY, "Points3D:positions")[55])
    assert np.allclose(corners[1] - corners[0], 2 * FOLLOW_HALF_EXTENT, atol=1e-5)
    assert np.allclose(corners.mean(axis=0), [0.2 * 55 / RATE_HZ, 0.01, 0.88], atol=1e-5)


def test_blueprint_views(recording: Path) -> None:
    views = {view.name: view for view in read_blueprint(recording)}
    walk = views[VIEW_3D]
    assert walk.kind == "3D" and walk.origin == "world"
    eye = walk.properties["EyeControls3D"]
    assert eye["EyeControls3D:tracking_entity"] == FOLLOW_ENTITY
    assert views[VIEW_TOP].kind == "2D" and views[VIEW_TOP].origin == "topdown"
    assert "VisualBounds2D:range" in views[VIEW_TOP].properties["VisualBounds2D"]
    for axis in "xy":
        assert views[f"DCM {axis} [m]"].origin == f"plots/dcm/{axis}"
        zmp = views[f"ZMP {axis} [m]"]
        assert zmp.kind == "TimeSeries"
        assert set(zmp.contents) == {f"plots/zmp/{axis}/**", f"plots/cop/{axis}_min", f"plots/cop/{axis}_max"}
    for name in ("Velocity [m/s]", "CoP and bounds [m]", "Computation [ms]", "Certificate"):
        assert name in views, name


def test_frames_without_optional_fields_log_none_of_them(tmp_path: Path) -> None:
    path = record_walk(
        tmp_path / "legacy.rrd",
        [],
        [synthetic_frame(k, optional=False) for k in range(20)],
        [synthetic_plan(0)],
        "",
        scene=SCENE,
    )
    assert verify_recording(path).returncode == 0
    contents = read_recording(path)
    assert contents.times("plots/dcm/x/measured") == 20  # the measured DCM is the capture point
    for entity in (
        "plots/dcm/x/reference",
        "plots/zmp/y/reference",
        "plots/zmp/x/desired",
        "world/push",
        f"{TOP}/dcm_reference",
        f"{TOP}/zmp_reference",
        f"{TOP}/zmp_desired",
        f"{TOP}/push",
    ):
        assert entity not in contents.entities, entity


def test_desired_zmp_in_some_frames(tmp_path: Path) -> None:
    frames = [synthetic_frame(k, zmp_desired=[0.01 * k, 0.0] if k % 2 else None) for k in range(20)]
    path = record_walk(tmp_path / "stabilized.rrd", [], frames, [], "", scene=SCENE)
    contents = read_recording(path)
    assert contents.times("plots/zmp/x/desired") == 10  # only the frames that have it
    assert contents.times(f"{TOP}/zmp_desired") == 20  # an empty row where it is absent
    points = _rows(path, f"{TOP}/zmp_desired", "Points2D:positions")
    assert [len(p) for p in points] == [0, 1] * 10


def test_optional_fields_validate() -> None:
    frame = synthetic_frame(1)
    assert frame.dcm_reference.shape == (2,) and frame.zmp_desired is None
    kwargs = {name: getattr(frame, name) for name in frame.__dataclass_fields__}
    for name, bad in (("dcm_reference", [0.0, 0.0, 0.0]), ("zmp_desired", [0.0]), ("push_force", [1.0, 2.0])):
        with pytest.raises(ValueError, match=name):
            FrameRecord(**{**kwargs, name: bad, "push_point": [0.0, 0.0, 1.0]})
    with pytest.raises(ValueError, match="push_point"):
        FrameRecord(**{**kwargs, "push_force": [10.0, 0.0, 0.0], "push_point": None})


def test_view_geometry_helpers() -> None:
    t = np.linspace(0.0, 4.0, 201)
    line = np.column_stack([0.3 * t, np.sin(2 * np.pi * t / 1.6)])
    smooth = moving_average(t, line, 1.6)
    interior = (t > 1.0) & (t < 3.0)
    assert np.allclose(smooth[interior, 0], line[interior, 0])  # a line is kept
    assert np.abs(smooth[interior, 1]).max() < 0.03  # the sway over one period is averaged out
    mask = np.array([0, 1, 1, 0, 0, 1, 0, 1], dtype=bool)
    assert active_rows(mask).tolist() == [1, 2, 3, 5, 6, 7]
    assert np.allclose(topdown(np.array([[1.0, 2.0, 3.0]])), [[1.0, -2.0]])
    rects = footprints_xy(np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([0.0, np.pi / 2]), 0.2, 0.1)
    assert rects.shape == (2, 5, 2) and np.allclose(np.ptp(rects[1], axis=0), [0.1, 0.2])
