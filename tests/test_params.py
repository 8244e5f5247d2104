"""Parameters: presets, TOML round trip, and one clear error per impossible value."""

import dataclasses

import numpy as np
import pytest

from humanoid_srf.params import (
    TALOS_COM_HEIGHT,
    TALOS_SOLE_LENGTH,
    TALOS_SOLE_WIDTH,
    ConfigError,
    MPCParameters,
    Polygon,
    config_from_dict,
    hrp2,
    load_config,
    preset,
    save_config,
    talos,
    to_toml,
)


@pytest.mark.parametrize("make", [hrp2, talos])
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
    robot = talos().robot
    assert robot.sole == Polygon.centred_rectangle(0.2208, 0.1344)
    assert robot.sole == Polygon.centred_rectangle(TALOS_SOLE_LENGTH, TALOS_SOLE_WIDTH)
    assert robot.com_height == TALOS_COM_HEIGHT == 0.85
