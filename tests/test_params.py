"""Parameters: presets, TOML round trip, and one clear error per impossible value."""

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from humanoid_srf.params import (
    ConfigError,
    MPCParameters,
    Polygon,
    builtin_spec,
    config_from_dict,
    g1,
    hrp2,
    load_config,
    preset,
    read_config,
    read_config_dict,
    save_config,
    talos,
    talos_nominal,
    to_toml,
)


@pytest.mark.parametrize("make", [hrp2, talos, g1])
def test_presets_round_trip_through_toml(tmp_path, make):
    config = make()
    path = tmp_path / "config.toml"
    save_config(config, path)
    assert load_config(path) == config
    assert load_config(path).parameter_hash() == config.parameter_hash()


def test_table_one_values():
    c = hrp2()
    assert (c.robot.com_height, c.mpc.sampling_time, c.mpc.horizon, c.mpc.steps, c.mpc.step_duration) == (
        0.8,
        0.1,
        16,
        2,
        0.8,
    )
    assert c.robot.sole.bounds()[1].tolist() == pytest.approx([0.12, 0.07])
    assert c.robot.feet_separation == 0.2


def _with(section: str, key: str, value):
    data = hrp2().to_dict()
    data[section][key] = value
    return data


@pytest.mark.parametrize(
    ("section", "key", "value", "field", "reason"),
    [
        ("robot", "com_height", -0.8, "robot.com_height", "> 0"),
        ("robot", "com_height", 0.0, "robot.com_height", "> 0"),
        ("robot", "feet_separation", 0.0, "robot.feet_separation", "> 0"),
        ("mpc", "sampling_time", 0.0, "mpc.sampling_time", "> 0"),
        ("mpc", "step_duration", 0.75, "mpc.step_duration", "multiple"),
        ("mpc", "steps", 0, "mpc.steps", ">= 1"),
        ("mpc", "horizon", 1, "mpc.horizon", ">= 2"),
        ("mpc", "horizon", 8, "mpc.horizon", "never enter"),
        ("mpc", "horizon", 16.5, "mpc.horizon", "integer"),
        ("mpc", "constraint_samples", "2..N", "mpc.constraint_samples", "one of"),
        ("mpc", "terminal", "stop", "mpc.terminal", "one of"),
        ("mpc", "colour", "red", "mpc.colour", "unknown key"),
        (
            "robot",
            "com_region",
            {"A": [[1, 0], [-1, 0], [0, 1], [0, -1]], "b": [0.1, 0.1, 0.05, 0.05]},
            "robot.com_region",
            "does not fit",
        ),
        ("robot", "sole", {"A": [[1, 0], [-1, 0], [0, 1]], "b": [0.1, 0.1, 0.05]}, "robot.sole", "unbounded"),
        (
            "robot",
            "sole",
            {"A": [[1, 0], [-1, 0], [0, 1], [0, -1]], "b": [0.1, -0.2, 0.05, 0.05]},
            "robot.sole",
            "empty",
        ),
        (
            "robot",
            "step_region",
            {"A": [[1, 0], [-1, 0], [0, 1], [0, -1]], "b": [0.1, 0.1, 0.3, 0.05]},
            "robot.step_region",
            "cross",
        ),
    ],
)
def test_bad_parameters_get_a_clear_error(section, key, value, field, reason):
    with pytest.raises(ConfigError) as error:
        config_from_dict(_with(section, key, value))
    assert error.value.field == field
    assert reason in str(error.value)


def test_negative_weight_and_unknown_preset_and_missing_file(tmp_path):
    with pytest.raises(ConfigError, match=r"mpc\.weights\.velocity"):
        dataclasses.replace(
            hrp2().mpc, weights=dataclasses.replace(hrp2().mpc.weights, velocity=-1.0)
        ).validate()
    with pytest.raises(ConfigError, match="unknown preset"):
        preset("asimo")
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot\ncom_height = ")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(bad)


def test_missing_key_is_named():
    data = hrp2().to_dict()
    del data["mpc"]["horizon"]
    with pytest.raises(ConfigError, match=r"mpc\.horizon: missing"):
        config_from_dict(data)


def test_polygon_helpers():
    square = Polygon.centred_rectangle(0.2, 0.1)
    assert square.contains([0.09, -0.04]) and not square.contains([0.11, 0.0])
    assert square.mirrored().contains([0.0, 0.04])
    assert isinstance(MPCParameters(0.1, 16, 2, 0.8).samples_per_step, int)
    assert "[mpc.weights]" in to_toml(hrp2())


@pytest.mark.parametrize(
    "polygon",
    [
        Polygon.rectangle(-0.1, 0.3, 0.05, 0.2),  # off-centre: y -> -y moves it to the other side
        Polygon(A=((1.0, 0.0), (-1.0, 2.0), (-1.0, -3.0)), b=(0.3, 0.4, 0.2)),  # triangle
        Polygon(  # pentagon with slanted edges
            A=((1.0, 0.0), (0.5, 1.0), (-1.0, 1.0), (-1.0, -0.5), (0.2, -1.0)),
            b=(0.2, 0.25, 0.3, 0.15, 0.1),
        ),
    ],
)
def test_mirror_maps_y_to_minus_y(polygon):
    mirrored = polygon.mirrored()
    vertices = polygon.vertices()
    flipped = vertices * np.array([1.0, -1.0])
    # Vertices map one to one (as sets: the order of a counter-clockwise list reverses under a flip).
    assert sorted(map(tuple, np.round(mirrored.vertices(), 12))) == sorted(map(tuple, np.round(flipped, 12)))
    rng = np.random.default_rng(0)
    lo, hi = polygon.bounds()
    points = rng.uniform(lo - 0.1, hi + 0.1, size=(400, 2))
    inside = np.array([polygon.contains(p) for p in points])
    assert 0 < inside.sum() < len(points)  # both cases are exercised
    for p, p_in in zip(points, inside, strict=True):
        assert mirrored.contains([p[0], -p[1]]) == p_in
    # The polygon is not symmetric about the x axis, so the identity would not pass for a mirror.
    assert any(polygon.contains([p[0], -p[1]]) != p_in for p, p_in in zip(points, inside, strict=True))


def test_talos_preset_uses_the_talos_constants():
    robot = talos_nominal().robot
    assert robot.sole == Polygon.centred_rectangle(0.2208, 0.1344)
    spec = builtin_spec("talos")
    assert robot.sole == Polygon.centred_rectangle(spec.sole.length, spec.sole.width)
    assert robot.com_height == spec.walking.com_height == 0.85


# ------------------------------------------------------------------ base presets, strict keys, names


def test_without_base_every_field_is_required():
    """No library default is chosen for the user: a missing table or key is named."""
    for path in (("mpc", "weights"), ("mpc", "terminal"), ("robot", "gravity"), ("robot", "name")):
        data = talos_nominal().to_dict()
        del data[path[0]][path[1]]
        with pytest.raises(ConfigError, match=rf"{path[0]}\.{path[1]}: missing.*base") as error:
            config_from_dict(data)
        assert error.value.field == ".".join(path)
    with pytest.raises(ConfigError, match=r"^mpc: missing table"):
        config_from_dict({"robot": talos_nominal().to_dict()["robot"]})


def test_a_base_preset_fills_the_missing_keys_and_says_which():
    data = talos_nominal().to_dict()
    del data["mpc"]["weights"]
    del data["mpc"]["terminal"]
    data["robot"]["sole"] = {"b": [0.1, 0.1, 0.06, 0.06]}
    data["mpc"]["horizon"] = 12
    loaded = read_config_dict({"base": "talos_nominal", **data})
    assert loaded.base == "talos_nominal"
    assert loaded.config.mpc.weights == talos_nominal().mpc.weights  # the preset's, not CostWeights()
    assert loaded.config.mpc.terminal == "rest"  # not the library default "capture_point"
    assert loaded.config.mpc.horizon == 12
    assert loaded.config.robot.sole.A == talos_nominal().robot.sole.A
    assert loaded.config.robot.sole.b == (0.1, 0.1, 0.06, 0.06)
    assert set(loaded.from_base) == {
        "robot.sole.A",
        "mpc.terminal",
        *(f"mpc.weights.{k}" for k in ("velocity", "cop", "jerk", "footstep")),
    }
    # An almost empty file is the base preset itself.
    assert read_config_dict({"base": "hrp2"}).config == hrp2()
    # 20 robot and mpc leaves, and disturbance.x, disturbance.y
    assert len(read_config_dict({"base": "hrp2"}).from_base) == 23  # robot.model too


@pytest.mark.parametrize("base", ["hrp2", "talos"])
def test_to_toml_names_its_base_and_loads_back(tmp_path, base):
    text = to_toml(preset(base), base=base)
    assert f'base = "{base}"' in text
    path = tmp_path / "c.toml"
    path.write_text(text)
    loaded = read_config(path)
    assert loaded.config == preset(base) and loaded.base == base and loaded.from_base == ()


@pytest.mark.parametrize(
    ("base", "message"), [("asimo", "must name a preset"), (42, "must name a preset"), ("", "must name")]
)
def test_an_unknown_base_is_refused(base, message):
    with pytest.raises(ConfigError, match=message):
        config_from_dict({"base": base})


@pytest.mark.parametrize(
    ("name", "message"),
    [
        (42, "must be a string"),
        ("", "must not be empty"),
        ("\x1b[31mred", "control character U+001B"),
        ("two\nlines", "control character U+000A"),
        ("\u202eevil", "control character U+202E"),
        ("x" * 101, "more than 100"),
    ],
)
def test_robot_names_are_printable_strings(name, message):
    data = talos_nominal().to_dict()
    data["robot"]["name"] = name
    with pytest.raises(ConfigError) as error:
        config_from_dict(data)
    assert error.value.field == "robot.name"
    assert message in str(error.value)


def test_unicode_names_are_accepted():
    data = talos_nominal().to_dict()
    data["robot"]["name"] = "タロス 🤖"
    assert config_from_dict(data).robot.name == "タロス 🤖"


@pytest.mark.parametrize(
    ("section", "key", "value", "field", "reason"),
    [
        ("robot", "com_height", 10**400, "robot.com_height", "too large for a float"),
        ("robot", "com_height", "0.85", "robot.com_height", "must be a number"),
        ("robot", "com_height", True, "robot.com_height", "must be a number"),
        (
            "robot",
            "sole",
            {"A": [["1", 0], [-1, 0], [0, 1], [0, -1]], "b": [1, 1, 1, 1]},
            "robot.sole.A",
            "pairs",
        ),
        ("robot", "sole", {"A": [[1, 0]] * 65, "b": [1] * 65}, "robot.sole", "more than 64"),
        ("robot", "sole", [1, 2], "robot.sole", "must be a table"),
        ("mpc", "horizon", 10**30, "mpc.horizon", "more than the 500"),
        ("mpc", "horizon", float("inf"), "mpc.horizon", "integer"),
        ("mpc", "step_duration", 1e300, "mpc.step_duration", "more than 500"),
        ("mpc", "sampling_time", float("nan"), "mpc.sampling_time", "finite"),
        ("mpc", "terminal", 1, "mpc.terminal", "must be a string"),
        ("mpc", "weights", {"velocity": 1.0}, "mpc.weights.cop", "missing"),
    ],
)
def test_wrong_types_and_sizes_are_named(section, key, value, field, reason):
    with pytest.raises(ConfigError) as error:
        config_from_dict(_with(section, key, value))
    assert error.value.field == field
    assert reason in str(error.value)


def test_reading_a_config_names_every_way_it_can_fail(tmp_path, monkeypatch):
    cases = {
        "binary.toml": (b"\xff\xfe\x00junk", "not UTF-8 text (byte 0xff at offset 0)"),
        "empty.toml": (b"", "is an empty file"),
        "blank.toml": (b"  \n\n", "is an empty file"),
        "big.toml": (b"#" * (2 << 20), "larger than"),
        "deep.toml": (b"x = " + b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    }
    for name, (raw, message) in cases.items():
        (tmp_path / name).write_bytes(raw)
        with pytest.raises(ConfigError, match=re.escape(message)):
            load_config(tmp_path / name)
    with pytest.raises(ConfigError, match="is a directory"):
        load_config(tmp_path)
    with pytest.raises(ConfigError, match="empty special file"):
        load_config("/dev/null")

    def unreadable(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    (tmp_path / "locked.toml").write_text(to_toml(talos_nominal()))
    monkeypatch.setattr("humanoid_srf.input_io.open", unreadable, raising=False)
    with pytest.raises(ConfigError, match=r"cannot read .*locked\.toml.*Permission denied"):
        load_config(tmp_path / "locked.toml")


def test_save_config_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "c.toml"
    save_config(hrp2(), path)
    before = path.read_text()

    def broken(config, base=None):
        raise RuntimeError("boom")

    monkeypatch.setattr("humanoid_srf.params.toml_io.to_toml", broken)
    with pytest.raises(RuntimeError):
        save_config(talos_nominal(), path)
    assert path.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.toml"]


@pytest.mark.parametrize(
    "path", sorted((Path(__file__).parent / "data").glob("*.toml")), ids=lambda p: p.stem
)
def test_the_configuration_files_the_docs_verify_load(path: Path) -> None:
    """The files of ``tests/data`` (``verify --config`` examples of the certificate page) are whole
    configurations of a robot with a spec."""
    config = load_config(path)
    assert config.robot.model == "talos"
    assert config.robot.name == path.stem
