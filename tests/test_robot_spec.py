"""Robot specs: read field by field from ``models/<robot>/robot.toml``, the configuration's robot checked
before a walk, the certificate hashes of the presets kept, and a robot built from a spec file alone."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import numpy as np
import pytest
import tomllib

from humanoid_srf.cli import main
from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.params import (
    COM_HEIGHT_TOLERANCE,
    ConfigError,
    Polygon,
    RobotGeometry,
    StabilizerGains,
    WalkingConfig,
    YawParameters,
    builtin_spec,
    check_walkable,
    g1,
    hrp2,
    load_config,
    preset,
    schema,
    spec_names,
    talos_hexagonal,
    talos_nominal,
    to_toml,
)
from humanoid_srf.params.presets import robust
from humanoid_srf.params.spec import MODELS_DIR, read_spec_dict

TALOS_SPEC = MODELS_DIR / "talos" / "robot.toml"


def _spec_data(path: Path = TALOS_SPEC) -> dict:
    return tomllib.loads(path.read_text())


# ------------------------------------------------------------------------------- hashes and schema


def test_the_certificate_hashes_of_the_presets_are_those_before_the_robot_spec() -> None:
    """``robot.model`` is not hashed (the split of the parameters and the spec changed no certificate),
    and a disturbance box at the default design hashes as before the design existed."""
    assert talos_nominal().certificate_hash().startswith("e09d51e1933e")
    assert hrp2().certificate_hash().startswith("d9243e80815e")
    earlier = DisturbanceBox(
        x=(0.004, 0.06, 0.0),
        y=(0.002, 0.026, 0.0),
        switch=DisturbanceBox(x=(0.012, 0.04, 0.0), y=(0.005, 0.018, 0.0)),
    )
    assert robust(talos_nominal(), "talos_robust", earlier).certificate_hash().startswith("f7fd0ac5a3e9")
    assert talos_hexagonal().certificate_hash().startswith("2f28b73e32e6")
    elsewhere = dataclasses.replace(
        talos_nominal(), robot=dataclasses.replace(talos_nominal().robot, model="g1")
    )
    assert elsewhere.certificate_hash() == talos_nominal().certificate_hash()
    assert elsewhere.parameter_hash() != talos_nominal().parameter_hash()


def test_the_configuration_schema_is_that_of_the_dataclasses() -> None:
    keys = schema(WalkingConfig)
    assert list(keys) == ["robot", "mpc", "disturbance", "yaw"]
    assert keys["yaw"] == {f.name: None for f in dataclasses.fields(YawParameters)}
    assert list(keys["robot"]) == [f.name for f in dataclasses.fields(RobotGeometry)]
    assert keys["robot"]["sole"] == {"A": None, "b": None}
    assert keys["disturbance"] == {
        "x": None,
        "y": None,
        "switch": {"x": None, "y": None, "design": None},  # no boxes per sample in a switch box
        "design": None,
        "by_sample": {"x": None, "y": None},
    }
    assert set(keys["mpc"]["weights"]) == {"velocity", "cop", "jerk", "footstep"}


def test_every_preset_names_its_robot() -> None:
    assert {name: preset(name).robot.model for name in ("hrp2", "talos", "talos_nominal", "g1")} == {
        "hrp2": "hrp2",
        "talos": "talos",
        "talos_nominal": "talos",
        "g1": "g1",
    }
    assert spec_names() == ("g1", "talos")


# -------------------------------------------------------------------------------------- the spec


def test_the_specs_give_their_robots_geometry() -> None:
    spec = builtin_spec("talos")
    assert (spec.sole.length, spec.sole.width, spec.sole.center_x) == (0.2208, 0.1344, -0.0059)
    assert talos_nominal().robot == dataclasses.replace(spec.geometry(), name="talos_nominal")
    assert spec.walk.stabilizer == StabilizerGains()  # Talos's are the defaults
    g1_spec = builtin_spec("g1")
    assert g1().robot.sole == Polygon.centred_rectangle(0.18, 0.06)
    assert g1_spec.walk.stabilizer.min_foot_force == 6.5
    assert g1_spec.actuators.kp_per_effort_legs == 50.0
    assert g1_spec.ik == spec.ik  # a table left out takes the defaults


@pytest.mark.parametrize(
    ("change", "field", "reason"),
    [
        (lambda d: d["walk"].update(stabilizer={"cop_leak": 0.0}), "walk.stabilizer.cop_leak", "> 0 s"),
        (lambda d: d["walk"].update(stabilizer={"dcm_gain": -1.0}), "walk.stabilizer.dcm_gain", ">= 0"),
        (lambda d: d["walk"].update(stabilizer={"enabled": 1}), "walk.stabilizer.enabled", "true or false"),
        (lambda d: d["walk"].update(stabilizer={"gain": 1.0}), "walk.stabilizer.gain", "unknown key"),
        (lambda d: d["walk"].update(velocity_observer_gain=1.5), "walk.velocity_observer_gain", "(0, 1]"),
        (lambda d: d["walk"].update(velocity_observer_gain=0.0), "walk.velocity_observer_gain", "> 0"),
        (lambda d: d["walk"].update(command_acceleration=0.0), "walk.command_acceleration", "inf: no bound"),
        (lambda d: d["sole"].update(width="wide"), "sole.width", "must be a number"),
        (lambda d: d["sole"].update(length=-0.2), "sole.length", "> 0"),
        (lambda d: d.pop("frames"), "frames", "missing"),
        (lambda d: d["frames"].pop("torso"), "frames.torso", "missing"),
        (lambda d: d["ik"].update(com=float("nan")), "ik.com", ">= 0"),
        (lambda d: d.update(name="Talos!"), "name", "lower-case"),
        (lambda d: d["posture"].update(joints=["a"]), "posture", "either"),
        (lambda d: d.update(extra=1), "extra", "unknown key"),
    ],
)
def test_a_bad_spec_field_is_named(change, field: str, reason: str) -> None:
    data = _spec_data()
    data.setdefault("walk", {})
    data.setdefault("ik", {})
    change(data)
    with pytest.raises(ConfigError) as raised:
        read_spec_dict(data, TALOS_SPEC)
    assert raised.value.field == field
    assert reason in raised.value.reason


# ------------------------------------------------------------------------------------- the gate


def test_walk_accepts_a_configuration_of_its_robot() -> None:
    assert check_walkable(talos_nominal()).name == "talos"
    assert check_walkable(talos_hexagonal()).name == "talos"  # chamfered corners, inside the box
    assert check_walkable(g1()).name == "g1"
    higher = dataclasses.replace(talos_nominal().robot, com_height=0.85 + COM_HEIGHT_TOLERANCE / 2)
    assert check_walkable(dataclasses.replace(talos_nominal(), robot=higher)).name == "talos"


@pytest.mark.parametrize(
    ("config", "field"),
    [
        (hrp2(), "robot.model"),
        (dataclasses.replace(hrp2(), robot=dataclasses.replace(hrp2().robot, model="")), "robot.model"),
        (
            dataclasses.replace(
                talos_nominal(), robot=dataclasses.replace(talos_nominal().robot, sole=hrp2().robot.sole)
            ),
            "robot.sole",
        ),
        (
            dataclasses.replace(
                talos_nominal(), robot=dataclasses.replace(talos_nominal().robot, com_height=0.8)
            ),
            "robot.com_height",
        ),
        (dataclasses.replace(g1(), robot=dataclasses.replace(g1().robot, model="talos")), "robot.sole"),
        (
            dataclasses.replace(
                talos_nominal(), robot=dataclasses.replace(talos_nominal().robot, gravity=9.8)
            ),
            "robot.gravity",
        ),
    ],
)
def test_walk_refuses_a_configuration_of_another_robot(config: WalkingConfig, field: str) -> None:
    with pytest.raises(ConfigError) as raised:
        check_walkable(config)
    assert raised.value.field == field


def _refused(args: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    out, summary = tmp_path / "walk.rrd", tmp_path / "walk.json"
    code = main([*args, "--duration", "1", "--out", str(out), "--summary", str(summary), "--no-cache"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == [] or all(p.suffix == ".toml" for p in tmp_path.iterdir())
    return err


def test_walk_of_hrp2_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys) -> None:
    err = _refused(["walk", "--preset", "hrp2"], tmp_path, capsys)
    assert "robot.model" in err and "'hrp2' has no simulated robot" in err


def test_walk_of_talos_with_another_sole_exits_2(tmp_path, capsys) -> None:
    data = tomllib.loads(to_toml(talos_nominal(), "talos"))
    data["robot"]["sole"]["b"] = [0.12, 0.12, 0.07, 0.07]
    path = tmp_path / "other_sole.toml"
    path.write_text(to_toml(load_config_dict(data)))
    err = _refused(["walk", "--config", str(path)], tmp_path, capsys)
    assert "robot.sole" in err and "0.2208 x 0.1344" in err


def load_config_dict(data: dict) -> WalkingConfig:
    from humanoid_srf.params import config_from_dict

    return config_from_dict(data)


# ------------------------------------------------------------------------ a robot from a spec alone


def test_a_robot_is_built_from_a_spec_file_alone_and_walks(tmp_path: Path) -> None:
    """A third robot is a folder with a spec and its MJCF: Talos's copied under another name walks
    from ``robot.model = <its spec file>``, its models found through the spec alone."""
    from humanoid_srf.walking.loop import WalkSettings, walk

    folder = tmp_path / "mybot"
    shutil.copytree(MODELS_DIR / "talos", folder)
    spec_file = folder / "robot.toml"
    spec_file.write_text(spec_file.read_text().replace('name = "talos"', 'name = "mybot"'))
    config_file = tmp_path / "mybot.toml"
    config_file.write_text(f'base = "talos"\n[robot]\nname = "mybot"\nmodel = "{spec_file}"\n')
    config = load_config(config_file)
    spec = check_walkable(config)
    assert (spec.name, spec.folder) == ("mybot", folder.resolve())
    summary = walk(config, WalkSettings(duration=2.0))
    assert not summary.fell and summary.steps >= 1 and summary.distance_m > 0.1


# ---------------------------------------------------------------------------------------- G1


def test_g1_stands_on_its_soles_in_its_reference_posture() -> None:
    """The G1 model: the URDF's mass, the sole frames added 35.4 mm under the ankle roll links, the
    reference posture with both soles flat on the floor and the CoM over the sole centres."""
    pytest.importorskip("pinocchio")
    from humanoid_srf.robot.model import load_robot_model

    spec = builtin_spec("g1")
    robot = load_robot_model(spec)
    assert robot.mass == pytest.approx(33.34, abs=0.01)
    assert (robot.nq, robot.nv, len(robot.joint_names)) == (36, 35, 29)
    for side in ("left", "right"):
        pose = robot.frame_pose(robot.q_ref, robot.sole_id(side))
        assert pose.translation[2] == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(pose.rotation, np.eye(3), atol=1e-12)
    com = robot.com(robot.q_ref)
    assert com[2] == pytest.approx(spec.walking.com_height, abs=0.01)
    box_x = robot.frame_pose(robot.q_ref, robot.left_sole_id).translation[0] + spec.sole.center_x
    assert com[0] == pytest.approx(box_x, abs=0.005)  # 3.3 cm ahead of the ankles, the box 3 cm


def test_g1_recordings_draw_its_meshes_and_soles(tmp_path: Path) -> None:
    """The recorder of a robot takes the meshes of its MJCF and its sole box: G1's 30-odd links, each
    on a body of its model, the soles drawn 0.18 x 0.06 m."""
    pytest.importorskip("mujoco")
    from humanoid_srf.recording.mujoco_meshes import robot_recorder, visual_meshes
    from humanoid_srf.robot.mjcf import load_mujoco_model

    spec = builtin_spec("g1")
    meshes = visual_meshes(load_mujoco_model(spec))
    bodies = {mesh.body for mesh in meshes}
    assert {"pelvis", "torso_link", "left_ankle_roll_link", "right_ankle_roll_link"} <= bodies
    assert len(meshes) >= 30 and all(len(mesh.faces) > 0 for mesh in meshes)
    recorder = robot_recorder(spec, tmp_path / "g1.rrd")
    recorder.close()
    assert (recorder.scene.sole_length, recorder.scene.sole_width) == (0.18, 0.06)


def test_the_gated_walk_refuses_another_robot_before_certifying(monkeypatch) -> None:
    """The library's gate checks the robot first: no certificate is computed for hrp2."""
    from humanoid_srf.walking import gate
    from humanoid_srf.walking.loop import WalkSettings

    def certify(*args, **kwargs):
        raise AssertionError("certified before checking the robot")

    monkeypatch.setattr(gate, "require_certificate", certify)
    with pytest.raises(ConfigError) as raised:
        gate.certified_walk(hrp2(), WalkSettings(duration=1.0))
    assert raised.value.field == "robot.model"
