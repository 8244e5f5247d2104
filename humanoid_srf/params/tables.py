"""TOML tables read into dataclasses, the schema derived from their fields.

The keys of a table are the fields of its dataclass (:func:`schema`), read by their type
(:func:`read_dataclass`): a number, an integer, a string, a boolean, a list of strings or of numbers,
a :class:`~humanoid_srf.params.types.Polygon` (``A``, ``b``), a
:class:`~humanoid_srf.disturbance.DisturbanceBox` or a nested dataclass (a sub-table).  A new field is
a new key, read, written and documented without restating it anywhere.  Every bad value is a
:class:`~humanoid_srf.params.types.ConfigError` naming its field.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import sys
import types
import typing
from pathlib import Path
from typing import Any, TypeGuard

from humanoid_srf.disturbance import DESIGN_FACTOR, DisturbanceBox, SampleBoxes, half_widths
from humanoid_srf.input_io import InputFileError, decode_text, read_bytes
from humanoid_srf.params.types import MAX_CONFIG_BYTES, ConfigError, Polygon

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: Sub-tables a table may leave out (their absence has a documented meaning).
OPTIONAL_SUBTABLES = {
    "disturbance.switch": "the box of [disturbance] at every transition",
    "disturbance.design": "1.01 on each axis",
    "disturbance.switch.design": "1.01 on each axis",
    "disturbance.by_sample": "no box per sample of the step ([disturbance] and its switch box)",
    "yaw": "Theta = 0, +-0.1, +-0.2, +-0.3 rad per step and the default limits (YawParameters())",
    "yaw.inward_limit": "0.349 rad (YAW_INWARD_LIMIT)",
    "yaw.outward_limit": "0.2 rad",
    "yaw.dither": "true",
}


# ------------------------------------------------------------------------------------------ the schema


def nested_dataclass(annotation: Any) -> type | None:
    """The dataclass ``annotation`` names (``X`` or ``X | None``), else None."""
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        found = [a for a in typing.get_args(annotation) if _is_dataclass_type(a)]
        return found[0] if found else None
    return annotation if _is_dataclass_type(annotation) else None


def _is_dataclass_type(annotation: Any) -> TypeGuard[type]:
    """Whether ``annotation`` is a dataclass (the class, not an instance)."""
    return isinstance(annotation, type) and dataclasses.is_dataclass(annotation)


@functools.cache
def field_types(cls: type) -> dict[str, Any]:
    """The resolved annotation of each field of the dataclass ``cls`` that a file gives (all but those
    whose metadata says ``toml: False``), in field order."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls) if f.metadata.get("toml", True)}


def table_fields(cls: type, outer: tuple[type, ...] = ()) -> list[tuple[str, Any, type | None]]:
    """``(name, annotation, nested dataclass or None)`` of each field a file gives in the table of
    ``cls`` inside tables of the types ``outer``.  A table of the same type as one it is inside (the
    switch box of a disturbance box) has no such table itself, nor a field whose metadata says
    ``outermost: True`` (the disturbance box's boxes per sample)."""
    nested_in_own_type = cls in outer
    fields = {f.name: f for f in dataclasses.fields(cls)}
    out = []
    for name, annotation in field_types(cls).items():
        nested = nested_dataclass(annotation)
        if nested is not None and nested in outer:
            continue
        if nested_in_own_type and fields[name].metadata.get("outermost", False):
            continue
        out.append((name, annotation, nested))
    return out


def schema(cls: type, outer: tuple[type, ...] = ()) -> dict[str, Any]:
    """The keys of the table of dataclass ``cls`` (:func:`table_fields`): ``None`` for a value, a
    dictionary for a sub-table."""
    return {
        name: None if nested is None else schema(nested, (*outer, cls))
        for name, _, nested in table_fields(cls, outer)
    }


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def check_table(
    data: Any, path: str, keys: dict[str, Any], base: str | None = None, partial: bool = False
) -> dict[str, Any]:
    """``data`` (the table at ``path``) has exactly the keys of ``keys``, recursively: an unknown key is
    a :class:`ConfigError` naming it, and so is a missing one unless ``partial``."""
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a table, got {type(data).__name__} {data!r:.60}")
    unknown = sorted(set(data) - set(keys))
    if unknown:
        raise ConfigError(_join(path, unknown[0]), f"unknown key (known keys: {', '.join(sorted(keys))})")
    for key, sub in keys.items():
        if key not in data and (partial or _join(path, key) in OPTIONAL_SUBTABLES):
            continue
        if key not in data:
            hint = (
                '; name a base preset (base = "talos" or "hrp2") to take the missing keys from it'
                if base is None
                else ""
            )
            what = "missing table" if isinstance(sub, dict) else "missing"
            raise ConfigError(_join(path, key), f"{what} (a configuration gives every field{hint})")
        if isinstance(sub, dict):
            check_table(data[key], _join(path, key), sub, base, partial)
    return data


# ----------------------------------------------------------------------------------------- the values


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _float(value: Any, field: str, what: str = "a number") -> float:
    """``value`` as a float; booleans, strings and integers too large for a float are refused."""
    if not _is_number(value):
        raise ConfigError(field, f"must be {what}, got {value!r:.60}")
    try:
        return float(value)
    except OverflowError:
        raise ConfigError(field, f"must be {what}, got an integer too large for a float") from None


def _integer(value: Any, field: str) -> int:
    if not _is_number(value):
        raise ConfigError(field, f"must be a number, got {value!r:.60}")
    if not isinstance(value, int):
        raise ConfigError(field, f"must be an integer, got {value!r}")
    return value


def _string(value: Any, field: str) -> str:
    if not isinstance(value, str):
        raise ConfigError(field, f"must be a string, got {value!r:.60}")
    return value


def _boolean(value: Any, field: str) -> bool:
    if not isinstance(value, bool):
        raise ConfigError(field, f"must be true or false, got {value!r:.60}")
    return value


def _strings(value: Any, field: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ConfigError(field, f"must be a list of strings, got {value!r:.60}")
    return tuple(value)


def _numbers(value: Any, field: str) -> tuple[float, ...]:
    if not isinstance(value, list):
        raise ConfigError(field, f"must be a list of numbers, got {value!r:.60}")
    return tuple(_float(v, field) for v in value)


def _polygon(data: dict[str, Any], path: str) -> Polygon:
    rows, b = data["A"], data["b"]
    if not isinstance(rows, list) or not all(
        isinstance(r, list) and len(r) == 2 and all(map(_is_number, r)) for r in rows
    ):
        raise ConfigError(f"{path}.A", "must be a list of [a_x, a_y] number pairs")
    if not isinstance(b, list) or not all(map(_is_number, b)):
        raise ConfigError(f"{path}.b", "must be a list of numbers")
    A = tuple((_float(r[0], f"{path}.A"), _float(r[1], f"{path}.A")) for r in rows)
    polygon = Polygon(A=A, b=tuple(_float(v, f"{path}.b") for v in b))
    polygon.validate(path)
    return polygon


def _disturbance(data: dict[str, Any], path: str = "disturbance") -> DisturbanceBox:
    """``[disturbance]``: ``x`` and ``y``, three half-widths ``[c, v, a]`` each (m, m/s, m/s^2), and the
    optional ``[disturbance.switch]`` of the same form (the box at a foot switch)."""
    switch = _disturbance(data["switch"], f"{path}.switch") if "switch" in data else None
    widths = [_half_widths(data[axis], f"{path}.{axis}") for axis in ("x", "y")]
    by_sample = _sample_boxes(data["by_sample"], f"{path}.by_sample") if "by_sample" in data else None
    if by_sample is not None and switch is not None:  # (a switch box has no by_sample key: the schema)
        raise ConfigError(
            f"{path}.switch", "a box per sample holds the switch's (sample 0): give one or the other"
        )
    design = (DESIGN_FACTOR, DESIGN_FACTOR)
    if "design" in data:
        factors = data["design"]
        where = f"{path}.design"
        if not isinstance(factors, list | tuple) or len(factors) != 2:
            raise ConfigError(where, f"must be a list of 2 factors [x, y], got {factors!r:.60}")
        fx, fy = (_float(v, where, "a number") for v in factors)
        if not all(math.isfinite(f) and f >= 1.0 for f in (fx, fy)):
            raise ConfigError(where, f"factors must be finite numbers >= 1, got {[fx, fy]}")
        design = (fx, fy)
    return DisturbanceBox(widths[0], widths[1], switch, design, by_sample)


def _half_widths(value: Any, field_name: str) -> tuple[float, float, float]:
    """Three half-widths ``[c, v, a]`` (finite, >= 0) at ``field_name``."""
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ConfigError(field_name, f"must be a list of 3 half-widths [c, v, a], got {value!r:.60}")
    numbers = tuple(_float(v, field_name, "a number") for v in value)
    if not all(math.isfinite(v) and v >= 0.0 for v in numbers):
        raise ConfigError(field_name, f"half-widths must be finite numbers >= 0, got {list(numbers)}")
    return half_widths(numbers)


def _sample_boxes(data: Any, path: str) -> SampleBoxes:
    """``[disturbance.by_sample]``: ``x`` and ``y``, one row ``[c, v, a]`` per sample of the step each."""
    rows = []
    for axis in ("x", "y"):
        value = data[axis]
        where = f"{path}.{axis}"
        if not isinstance(value, list | tuple) or not value:
            raise ConfigError(where, f"must be a list of rows [c, v, a], one per sample, got {value!r:.60}")
        rows.append(tuple(_half_widths(row, f"{where}[{s}]") for s, row in enumerate(value)))
    if len(rows[0]) != len(rows[1]):
        raise ConfigError(path, f"x and y need as many rows, got {len(rows[0])} and {len(rows[1])}")
    return SampleBoxes(rows[0], rows[1])


#: How a value of each leaf type is read (the value, its dotted path).
_LEAF_READERS: dict[Any, Any] = {
    float: _float,
    int: _integer,
    str: _string,
    bool: _boolean,
    tuple[str, ...]: _strings,
    tuple[float, ...]: _numbers,
}
#: How a table of each special dataclass is read (its dictionary, its dotted path).
_TABLE_READERS: dict[type, Any] = {Polygon: _polygon, DisturbanceBox: _disturbance}


def read_dataclass(cls: type, data: dict[str, Any], path: str, partial: bool = False) -> Any:
    """An instance of the dataclass ``cls`` from its table ``data`` (keys checked by
    :func:`check_table` first), each field read by its type; with ``partial`` a missing key keeps the
    field's default."""
    if cls in _TABLE_READERS:
        return _TABLE_READERS[cls](data, path)
    values: dict[str, Any] = {}
    for name, annotation in field_types(cls).items():
        if name not in data:
            continue
        where = _join(path, name)
        nested = nested_dataclass(annotation)
        if nested is not None:
            values[name] = read_dataclass(nested, data[name], where, partial)
        elif annotation in _LEAF_READERS:
            values[name] = _LEAF_READERS[annotation](data[name], where)
        else:  # pragma: no cover - a field of a type no file can give
            raise TypeError(f"{cls.__name__}.{name}: no TOML reader for {annotation}")
    return cls(**values)


def read_table(cls: type, data: Any, path: str, partial: bool = False) -> Any:
    """:func:`read_dataclass` after :func:`check_table` of ``data`` against ``cls``'s schema."""
    check_table(data, path, schema(cls), partial=partial)
    return read_dataclass(cls, data, path, partial)


# -------------------------------------------------------------------------------------------- writing


def toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} to TOML")


def toml_tables(lines: list[str], table: str, data: dict[str, Any]) -> None:
    """Append the TOML of ``data`` as table ``table`` (its sub-dictionaries as sub-tables) to ``lines``."""
    scalars = {k: v for k, v in data.items() if not isinstance(v, dict)}
    lines.extend(["", f"[{table}]"])
    lines.extend(f"{k} = {toml_value(v)}" for k, v in scalars.items())
    for k, v in data.items():
        if isinstance(v, dict):
            toml_tables(lines, f"{table}.{k}", v)


# -------------------------------------------------------------------------------------------- reading


def fill(data: dict[str, Any], base: dict[str, Any], path: str, filled: list[str]) -> dict[str, Any]:
    """``data`` with every key it lacks taken from ``base`` (recursively into tables given in both);
    the dotted paths of the values taken are appended to ``filled``."""
    out = dict(data)
    for key, value in base.items():
        where = _join(path, key)
        if key not in data:
            out[key] = value
            filled.extend(_leaves(value, where))
        elif isinstance(value, dict) and isinstance(data[key], dict):
            out[key] = fill(data[key], value, where, filled)
    return out


def _leaves(value: Any, path: str) -> list[str]:
    if isinstance(value, dict):
        return [leaf for k, v in value.items() for leaf in _leaves(v, _join(path, k))]
    return [path]


def read_text(path: Path, what: str = "config") -> str:
    """The text of the file ``path`` (:mod:`humanoid_srf.input_io`, at most :data:`MAX_CONFIG_BYTES`);
    every way it cannot be read is a one-line :class:`ConfigError` naming ``what`` and the file
    (missing, a directory, a device, unreadable, too large, empty, not UTF-8)."""
    try:
        raw = read_bytes(path, MAX_CONFIG_BYTES)  # a pipe (--config <(...)) or a device is read like a file
        if not raw.strip():
            kind = "file" if path.is_file() else "special file"
            raise ConfigError(what, f"{str(path)!r} is an empty {kind}, not a configuration")
        return decode_text(raw, path)
    except InputFileError as error:
        raise ConfigError(what, error.reason) from None


def read_toml(path: str | Path, what: str = "config") -> dict[str, Any]:
    """The TOML document of the file ``path`` (:func:`read_text`; invalid TOML is a
    :class:`ConfigError` naming ``what``)."""
    path = Path(path)
    text = read_text(path, what)
    try:
        return tomllib.loads(text)
    except ValueError as exc:  # TOMLDecodeError, or an integer of more digits than Python converts
        raise ConfigError(what, f"{path} is not valid TOML: {exc}") from None
    except RecursionError:
        raise ConfigError(what, f"{path} is not valid TOML: nested too deeply") from None


__all__ = [
    "OPTIONAL_SUBTABLES",
    "check_table",
    "field_types",
    "fill",
    "nested_dataclass",
    "read_dataclass",
    "read_table",
    "read_text",
    "read_toml",
    "schema",
    "toml_tables",
    "toml_value",
]
