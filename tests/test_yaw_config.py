"""The configuration's Theta: the optional ``[yaw]`` table, a configuration carrying Theta = +-0.2, and
the walk and verify options whose ``default`` is the configuration's Theta."""

from __future__ import annotations

import dataclasses
import sys

import pytest

from humanoid_srf.cli import main
from humanoid_srf.cli.common import parse_levels
from humanoid_srf.cli.envelope_cmd import yaw_rate_lines
from humanoid_srf.params import (
    ConfigError,
    YawParameters,
    config_from_dict,
    load_config,
    read_config_dict,
    save_config,
    talos,
    talos_nominal,
    to_toml,
)
from humanoid_srf.walking.settings import WalkSettings

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: Theta = +-0.2 rad per step, the default limits.
NARROW = YawParameters(levels=(-0.2, -0.1, 0.0, 0.1, 0.2))
#: A Theta and limits other than the defaults on every field.
TURNED = YawParameters(levels=(-0.15, 0.0, 0.15), inward_limit=0.3, outward_limit=0.15, dither=False)


def test_a_configuration_without_yaw_has_the_default_theta_and_keeps_its_hashes():
    """No ``[yaw]``: ``YawParameters()``, left out of the dictionary, so that the parameter hash is the
    one the configuration had before Theta was part of it (its prefix pinned), and Theta changes the
    parameter hash but never the certificate's."""
    config = talos_nominal()
    assert config.yaw == YawParameters() and config.default_yaw and talos().default_yaw
    assert "yaw" not in config.to_dict() and "[yaw]" not in to_toml(config)
    assert config_from_dict(config.to_dict()).yaw == YawParameters()
    assert config.parameter_hash().startswith("dc00c4760cbf")
    turned = config.with_yaw(TURNED)
    assert turned.to_dict()["yaw"]["levels"] == [-0.15, 0.0, 0.15]
    assert turned.certificate_hash() == config.certificate_hash()
    assert turned.parameter_hash() != config.parameter_hash()
    assert talos().with_yaw(NARROW).certificate_hash().startswith("3577db9ae1c9")  # Theta is not in it


def test_the_yaw_table_round_trips_through_toml(tmp_path):
    config = talos().with_yaw(TURNED)
    path = tmp_path / "turned.toml"
    save_config(config, path)
    assert load_config(path) == config
    data = tomllib.loads(path.read_text())
    assert data["yaw"] == {
        "levels": [-0.15, 0.0, 0.15],
        "inward_limit": 0.3,
        "outward_limit": 0.15,
        "dither": False,
    }
    del data["yaw"]["inward_limit"], data["yaw"]["outward_limit"], data["yaw"]["dither"]
    assert config_from_dict(data).yaw == YawParameters(levels=(-0.15, 0.0, 0.15))  # the limits: defaults


@pytest.mark.parametrize(
    ("table", "field", "reason"),
    [
        ({"levels": [0.1, 0.2]}, "yaw.levels", "must contain 0"),
        ({"levels": [0.2, 0.0, -0.2]}, "yaw.levels", "sorted"),
        ({"levels": "0,0.1"}, "yaw.levels", "list of numbers"),
        ({"levels": [0.0, 2.0]}, "yaw.levels", "pi/2"),
        ({"levels": [0.0], "inward_limit": -0.1}, "yaw.inward_limit", ">= 0"),
        ({"levels": [0.0], "outward_limit": "wide"}, "yaw.outward_limit", "must be a number"),
        ({"levels": [0.0], "dither": 1}, "yaw.dither", "true or false"),
        ({"levels": [0.0], "rate": 0.3}, "yaw.rate", "unknown key"),
        ({"dither": True}, "yaw.levels", "missing"),
        ("0.1", "yaw", "must be a table"),
    ],
)
def test_a_bad_yaw_table_names_its_field(table, field, reason):
    data = {**talos().to_dict(), "yaw": table}
    with pytest.raises(ConfigError) as error:
        config_from_dict(data)
    assert error.value.field == field and reason in str(error.value)


def test_a_bad_yaw_table_exits_2_with_one_line_naming_it(tmp_path, capsys):
    path = tmp_path / "bad_yaw.toml"
    path.write_text(to_toml(talos()) + "\n[yaw]\nlevels = [0.1, 0.2]\n")
    assert main(["verify", "--config", str(path)]) == 2
    err = capsys.readouterr().err
    assert "yaw.levels: must contain 0" in err and len(err.strip().splitlines()) == 1


def test_a_configuration_carrying_theta_0_2_keeps_it_in_its_files():
    config = talos().with_yaw(NARROW)
    assert config.yaw.max_rate(config.mpc.step_duration) == pytest.approx(0.25)
    data = tomllib.loads(to_toml(config, base="talos"))
    assert data["yaw"]["levels"] == [-0.2, -0.1, 0.0, 0.1, 0.2]
    assert config_from_dict(data) == config
    # A file on talos without [yaw] takes its (default) Theta.
    loaded = read_config_dict({"base": "talos"})
    assert loaded.config.yaw == YawParameters()
    assert "Theta = {-0.3, -0.2, -0.1, +0, +0.1, +0.2, +0.3} rad" in "\n".join(yaw_rate_lines(talos()))
    assert "Theta = {-0.2, -0.1, +0, +0.1, +0.2} rad" in "\n".join(yaw_rate_lines(config))


def test_walk_settings_resolve_to_the_configuration_s_theta():
    config = talos().with_yaw(NARROW)
    settings = WalkSettings(yaw_rate=0.2).validate(config)
    assert settings.yaw is None and settings.yaw_parameters(config) == NARROW
    assert settings.yaw_parameters(talos()) == YawParameters()
    own = WalkSettings(yaw=TURNED).validate(config)
    assert own.yaw_parameters(config) == TURNED
    with pytest.raises(ConfigError, match=r"yaw\.levels"):
        WalkSettings(yaw=YawParameters(levels=(0.1,))).validate(config)


def test_parse_levels_defaults_to_the_configuration_and_keeps_its_limits():
    config = talos().with_yaw(TURNED)
    assert parse_levels("default", "--yaw-levels", talos().with_yaw(NARROW)) == NARROW
    assert parse_levels(" default ", "--turning", config) == TURNED
    levels = parse_levels("-0.1,0,0.1", "--yaw-levels", config)
    assert levels == dataclasses.replace(TURNED, levels=(-0.1, 0.0, 0.1))
    for spec, reason in (("0.1,0.2", "must contain 0"), ("a,b", "expected 'default'")):
        with pytest.raises(ConfigError) as error:
            parse_levels(spec, "--yaw-levels", config)
        assert error.value.field == "--yaw-levels" and reason in str(error.value)


def test_a_configuration_certifies_its_own_theta_without_a_flag(
    certificate_cache, monkeypatch, capsys, tmp_path
):
    """The gate and ``verify --turning default`` ask the certificate of turning for the configuration's
    Theta (here a stand-in verdict: the real one is 694 transitions, ``docs/robust.md``); explicit
    levels replace the levels only."""
    from humanoid_srf.feasibility.turning import TurningCertificate
    from humanoid_srf.walking import gate

    asked: list[YawParameters] = []

    def stand_in(config, yaw_parameters, **_):
        asked.append(yaw_parameters)
        monkeypatch.setattr(TurningCertificate, "holds", property(lambda self: True))
        return TurningCertificate(yaw_parameters.levels, [], [], 1.0)

    monkeypatch.setattr(gate, "certify_turning", stand_in)
    config = talos().with_yaw(NARROW)
    path = tmp_path / "narrow.toml"
    save_config(config, path)
    settings = WalkSettings(speed=0.0, yaw_rate=0.25).validate(config)
    theta = gate.certified_turning(config, settings, certificate_cache)
    assert theta == NARROW.levels and asked == [NARROW]
    assert gate.cached_turning_certificate(config, NARROW, certificate_cache) is not None
    args = ["verify", "--config", str(path), "--cache-dir", str(certificate_cache), "--workers", "1"]
    assert main([*args, "--turning", "default"]) == 0 and len(asked) == 1  # the cached verdict
    assert main([*args, "--turning=-0.1,0,0.1"]) == 0
    assert asked[1] == dataclasses.replace(NARROW, levels=(-0.1, 0.0, 0.1))
    capsys.readouterr()
