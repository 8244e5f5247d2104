"""The configuration file: TOML input and output of a :class:`~humanoid_srf.params.types.WalkingConfig`.

Its tables are those of the dataclasses (:func:`~humanoid_srf.params.tables.schema`): a file gives
every field (:func:`read_config_dict`), or names a ``base`` preset that fills the ones it leaves out;
every bad value is a :class:`~humanoid_srf.params.types.ConfigError` naming its field.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.params.presets import PRESETS, preset
from humanoid_srf.params.tables import (
    check_table,
    fill,
    read_dataclass,
    read_toml,
    schema,
    toml_tables,
    toml_value,
)
from humanoid_srf.params.types import ConfigError, WalkingConfig

#: Tables a configuration may leave out without naming a base (their absence has a documented meaning).
_OPTIONAL_TABLES = {"disturbance": "the nominal formulation, D = 0"}
#: The value of each optional table when a file leaves it out.
_ZERO_TABLES: dict[str, Any] = {"disturbance": {"x": [0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0]}}


def to_toml(config: WalkingConfig, base: str | None = None) -> str:
    """The configuration as a TOML document that :func:`load_config` reads back unchanged.

    Every field is written (the optional ``[yaw]`` only when it is not the default, or when ``base``
    has one of its own); ``base`` (a preset name) is written too, as ``base = "..."``, so that the file
    says which preset it started from (and a field deleted from it is filled from that preset).
    """
    lines = [
        "# humanoid_srf walking configuration (regions in H-form A p <= b, for support on the right foot)"
    ]
    if base is not None:
        if base not in PRESETS:
            raise ConfigError("base", f"unknown preset {base!r}; known: {', '.join(sorted(PRESETS))}")
        lines.append("# a key missing from this file is taken from the preset named by base")
        lines.append(f"base = {toml_value(base)}")
    plain = written_tables(config, base)
    for table in schema(WalkingConfig):
        if table in plain:
            toml_tables(lines, table, plain[table])
    return "\n".join(lines) + "\n"


def written_tables(config: WalkingConfig, base: str | None = None) -> dict[str, Any]:
    """The tables a file of ``config`` gives: :meth:`~humanoid_srf.params.types.WalkingConfig.to_dict`,
    with each optional value it leaves out at its default (``[yaw]``, ``disturbance.design``,
    ``disturbance.switch.design``) written out when the preset ``base`` has one of its own (left out,
    reading the file back would take the base's)."""
    plain = config.to_dict()
    if base is None:
        return plain
    based = preset(base).to_dict()
    box = config.disturbance
    defaults: list[tuple[tuple[str, ...], Any]] = [
        (("yaw",), asdict(config.yaw)),
        (("disturbance", "design"), list(box.design)),
    ]
    if box.switch is not None:
        defaults.append((("disturbance", "switch", "design"), list(box.switch.design)))
    for path, value in defaults:
        table, based_table = plain, based
        for key in path[:-1]:
            table, based_table = table.get(key, {}), based_table.get(key, {})
        if path[-1] in based_table and path[-1] not in table:
            table[path[-1]] = value
    return plain


@dataclass(frozen=True)
class LoadedConfig:
    """A configuration read from a file (or its dictionary), with where its values came from.

    Attributes:
        config: the validated configuration.
        base: the preset the file names with ``base = "..."`` (``None`` when it gives every field).
        from_base: dotted paths (``mpc.weights.cop``, ``robot.sole.A``) of the values taken from ``base``.
    """

    config: WalkingConfig
    base: str | None = None
    from_base: tuple[str, ...] = ()


def read_config_dict(data: dict[str, Any]) -> LoadedConfig:
    """Build and validate a configuration from its dictionary form (as written by :func:`to_toml`).

    A dictionary naming a base preset (``base = "talos"``) takes every key it lacks from that preset;
    without ``base`` every key of :func:`to_toml` must be given (a missing one is a
    :class:`ConfigError` naming it: no library default is ever chosen for the user).
    """
    if not isinstance(data, dict):
        raise ConfigError("config", f"must be a table, got {type(data).__name__}")
    base = data.get("base")
    filled: list[str] = []
    body = {k: v for k, v in data.items() if k != "base"}
    if base is not None:
        if not isinstance(base, str) or base not in PRESETS:
            raise ConfigError("base", f"must name a preset ({', '.join(sorted(PRESETS))}), got {base!r:.60}")
        body = fill(body, preset(base).to_dict(), "", filled)
    body = {**{k: _ZERO_TABLES[k] for k in _OPTIONAL_TABLES if k not in body}, **body}
    check_table(body, "", schema(WalkingConfig), base)
    config: WalkingConfig = read_dataclass(WalkingConfig, body, "")
    return LoadedConfig(config.validate(), base, tuple(filled))


def config_from_dict(data: dict[str, Any]) -> WalkingConfig:
    """The configuration of :func:`read_config_dict` (without where its values came from)."""
    return read_config_dict(data).config


def read_config(path: str | Path) -> LoadedConfig:
    """Read a TOML configuration file, with where its values came from (see :func:`read_config_dict`)."""
    return read_config_dict(read_toml(path))


def load_config(path: str | Path) -> WalkingConfig:
    """Read a TOML configuration file (see ``humanoid-srf config --preset NAME`` for the format)."""
    return read_config(path).config


def save_config(config: WalkingConfig, path: str | Path, base: str | None = None) -> None:
    """Write :func:`to_toml` to ``path`` (atomically: a temporary file renamed over it)."""
    atomic_write_text(path, to_toml(config, base))


__all__ = [
    "LoadedConfig",
    "config_from_dict",
    "load_config",
    "read_config",
    "read_config_dict",
    "save_config",
    "to_toml",
    "written_tables",
]
