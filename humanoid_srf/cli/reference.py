"""The command-line and configuration references, generated from the code so that they cannot drift.

* :func:`cli_reference`: every command of :func:`humanoid_srf.cli.build_parser`, its usage and every
  flag with its argument, default and help, then the exit codes (:data:`EXIT_CODES`).
* :func:`config_reference`: every key of a configuration file, table by table, with its type, unit and
  meaning (from the ``Attributes:`` sections of the parameter dataclasses of :mod:`humanoid_srf.params`)
  and its value in each preset.
* :func:`spec_reference`: every key of a robot spec (``models/<robot>/robot.toml``), the same way, with
  its value in each robot of ``models/``.

The documentation site inserts them (``docs/hooks.py``); ``python -m humanoid_srf.cli.reference
cli|config|spec`` prints one as Markdown.  ``tests/test_reference.py`` fails when a flag has no help or a
key no meaning or unit.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import json
import re
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from humanoid_srf.cli import common
from humanoid_srf.cli.verify_cmd import EXIT_NO_VIOLATION_FOUND
from humanoid_srf.params import PRESETS, RobotSpec, WalkingConfig, builtin_spec, preset, spec_names
from humanoid_srf.params.tables import table_fields

#: Every exit code of ``humanoid-srf`` and what it means (the CLI reference lists them).
EXIT_CODES = (
    (common.EXIT_OK, "success: the certificate holds, the walk or the campaign ran (falls included)"),
    (
        common.EXIT_FAIL,
        "failure: the certificate fails or cannot be decided, the walk was refused or the robot fell, the "
        "MPC was infeasible, a case raised, an output could not be written after the work, an internal "
        "error (one line; HUMANOID_SRF_TRACEBACK=1 shows the traceback)",
    ),
    (common.EXIT_BAD_INPUT, "bad input: one line naming the field or flag; nothing was started"),
    (
        EXIT_NO_VIOLATION_FOUND,
        "`verify --method random` found no violation: sampled vertices are evidence, not a proof",
    ),
    (
        common.EXIT_INTERRUPTED,
        "interrupted (SIGINT, Ctrl-C): temporary files removed, a walk's outputs completed",
    ),
    (common.EXIT_BROKEN_PIPE, "standard output closed early (`| head`)"),
    (common.EXIT_TERMINATED, "terminated (SIGTERM), as for SIGINT"),
)

#: A bracketed unit in an attribute's description: ``[m]``, ``[m/s^2]``, ``[-]`` (not in a code span).
_UNIT = re.compile(r"\s*\[([^\[\]]+)\]")


def _cell(text: str) -> str:
    """``text`` for a Markdown table cell: one line, pipes escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _sentence(text: str) -> str:
    """A table cell (:func:`_cell`) starting with a capital letter (a command's or a table's summary)."""
    text = _cell(text)
    return text[:1].upper() + text[1:]


def _code(text: str) -> str:
    return f"`{text}`" if text else ""


# ----------------------------------------------------------------------------------------------- CLI


def commands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, str, argparse.ArgumentParser]]:
    """(name, help, parser) of each command, in the order ``--help`` lists them."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {choice.dest: choice.help or "" for choice in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, helps.get(name, ""), sub


def documented_actions(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    """The options and arguments of a command parser that the reference lists (all but ``--help``)."""
    return [a for a in parser._actions if not isinstance(a, argparse._HelpAction)]


def _argument(action: argparse.Action) -> str:
    if action.nargs == 0:
        return ""
    if action.choices is not None:
        return "{" + ",".join(map(str, action.choices)) + "}"
    return str(action.metavar or action.dest.upper())


def _default(action: argparse.Action) -> str:
    if action.required:
        return "required"
    if action.nargs == 0 or action.default in (None, argparse.SUPPRESS) or action.default == []:
        return ""
    return _code(str(action.default))


def _exclusive(parser: argparse.ArgumentParser) -> dict[argparse.Action, list[str]]:
    """For each action of a mutually exclusive group, the flags it excludes."""
    others: dict[argparse.Action, list[str]] = {}
    for group in parser._mutually_exclusive_groups:
        for action in group._group_actions:
            others[action] = [a.option_strings[0] for a in group._group_actions if a is not action]
    return others


def _flag_rows(parser: argparse.ArgumentParser, actions: list[argparse.Action]) -> list[str]:
    exclusive = _exclusive(parser)
    rows = ["| flag | argument | default | meaning |", "|---|---|---|---|"]
    for action in actions:
        flags = ", ".join(f"`{s}`" for s in action.option_strings) or f"`{action.dest}`"
        meaning = action.help or ""
        if action in exclusive:
            meaning += f" (exclusive with {', '.join(f'`{f}`' for f in exclusive[action])})"
        rows.append(f"| {flags} | {_cell(_argument(action))} | {_default(action)} | {_cell(meaning)} |")
    return rows


def _command_section(name: str, summary: str, parser: argparse.ArgumentParser) -> list[str]:
    usage = " ".join(parser.format_usage().removeprefix("usage: ").split())
    lines = [f"## `{name}`", "", f"{_sentence(summary)}." if summary else "", "", "```text", usage, "```", ""]
    listed = set(documented_actions(parser))
    for group in parser._action_groups:
        actions = [a for a in group._group_actions if a in listed]
        if not actions:
            continue
        if group.title not in ("options", "optional arguments", "positional arguments"):
            lines += [f"*{group.title}*", ""]
        lines += [*_flag_rows(parser, actions), ""]
    return lines


def undocumented_flags(parser: argparse.ArgumentParser) -> list[str]:
    """``"walk --speed"`` for each flag of each command of ``parser`` that has no help text."""
    return [
        f"{name} {(a.option_strings or [a.dest])[0]}"
        for name, _, sub in commands(parser)
        for a in documented_actions(sub)
        if not (a.help and a.help.strip() and a.help != argparse.SUPPRESS)
    ]


def cli_reference(parser: argparse.ArgumentParser | None = None) -> str:
    """The Markdown reference of every command (default: :func:`humanoid_srf.cli.build_parser`)."""
    if parser is None:
        from humanoid_srf.cli import build_parser

        parser = build_parser()
    lines: list[str] = []
    for name, summary, sub in commands(parser):
        lines += _command_section(name, summary, sub)
    lines += ["## Exit codes", "", "| code | meaning |", "|---|---|"]
    lines += [f"| {code} | {_cell(meaning)} |" for code, meaning in EXIT_CODES]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------------------- configuration


def attribute_docs(cls: type) -> dict[str, str]:
    """The entries ``name: description`` of the ``Attributes:`` section of ``cls``'s docstring."""
    lines = (inspect.getdoc(cls) or "").splitlines()
    if "Attributes:" not in lines:
        return {}
    entries: dict[str, str] = {}
    indent, current = None, ""
    for line in lines[lines.index("Attributes:") + 1 :]:
        width = len(line) - len(line.lstrip())
        if not line.strip() or (indent is not None and width < indent):
            break
        indent = width if indent is None else indent
        if width == indent:
            current, _, text = line.strip().partition(":")
            entries[current] = text.strip()
        else:
            entries[current] += " " + line.strip()
    return entries


def split_unit(description: str) -> tuple[str, str]:
    """(unit, description without it): the first bracketed unit outside code spans, else ``""``."""
    match = _UNIT.search(re.sub(r"`.*?`", lambda m: "_" * len(m.group()), description))
    if match is None:
        return "", description
    return match.group(1), description[: match.start()] + description[match.end() :]


@dataclass(frozen=True)
class ConfigKey:
    """One key of a configuration file: its dotted path, TOML type, unit and meaning."""

    path: str
    kind: str
    unit: str
    meaning: str


def _kind(annotation: Any) -> str:
    text = getattr(annotation, "__name__", str(annotation))
    if annotation is float:
        return "number"
    if annotation is int:
        return "integer"
    if annotation is str:
        return "string"
    if annotation is bool:
        return "boolean"
    if "tuple[tuple" in str(annotation):
        return "array of [number, number]"
    if annotation == tuple[str, ...]:
        return "array of strings"
    if str(annotation).startswith("tuple"):
        return "array of numbers"
    return text


def config_keys(cls: type = WalkingConfig, prefix: str = "", outer: tuple[type, ...] = ()) -> list[ConfigKey]:
    """Every key of a configuration file under the table ``prefix``, tables as keys too (kind
    ``table``), in the order :func:`~humanoid_srf.params.to_toml` writes them.  A table of the same
    type as one it is inside (the switch box of the disturbance box) has no such table itself."""
    docs = attribute_docs(cls)
    keys: list[ConfigKey] = []
    for name, annotation, nested in table_fields(cls, outer):  # the fields a file gives
        path = f"{prefix}.{name}" if prefix else name
        unit, meaning = split_unit(_plain(docs.get(name, "")))
        keys.append(ConfigKey(path, "table" if nested else _kind(annotation), unit, meaning.strip()))
        if nested is not None:
            keys += config_keys(nested, path, (*outer, cls))
    return keys


def _plain(text: str) -> str:
    """Docstring markup as Markdown: ``:class:`~a.B``` and ````x```` as ```B```, ```x```."""
    text = re.sub(r":\w+:`~[\w.]*?(\w+)`", r"`\1`", text)
    text = re.sub(r":\w+:`([^`]+)`", r"`\1`", text)
    return text.replace("``", "`")


#: The TOML kinds whose keys carry a physical quantity: their description must give a unit.
_QUANTITIES = ("number", "integer", "array of numbers", "array of [number, number]")


def undocumented_keys(keys: list[ConfigKey] | None = None) -> list[str]:
    """``"mpc.horizon: no unit"`` for each key of :func:`config_keys` (default: every key of a
    configuration file) without a meaning, or a quantity without a unit (``[-]`` when it has none)."""
    problems = []
    for key in config_keys() if keys is None else keys:
        if not key.meaning:
            problems.append(f"{key.path}: no meaning (an entry of its dataclass's Attributes section)")
        elif key.kind in _QUANTITIES and not key.unit:
            problems.append(f"{key.path}: no unit (a bracketed unit in its description, [-] for none)")
    return problems


def _toml(value: Any) -> str:
    """``value`` as TOML, numbers to 12 significant digits (``0.1476``, not ``0.14759999999999998``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.12g}"
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return json.dumps(value)


def _preset_value(data: dict[str, Any], path: str) -> str:
    for part in path.split("."):
        if not isinstance(data, dict) or part not in data:
            return "(absent)"
        data = data[part]
    return _code(_toml(data))


def _table_section(
    table: ConfigKey, keys: list[ConfigKey], presets: dict[str, dict[str, Any]], what: str = "presets"
) -> list[str]:
    """One TOML table: its keys with type, unit and meaning, then each key's value in each of the
    ``presets`` (the robots of ``models/`` for a spec)."""
    title = f"`[{table.path}]`" if table.path else "The top-level keys"
    lines = [f"## {title}", "", _sentence(table.meaning), "", "| key | type | unit | meaning |"]
    lines.append("|---|---|---|---|")
    for key in keys:
        name = key.path.rpartition(".")[2]
        lines.append(f"| `{name}` | {key.kind} | {_code(key.unit) or '-'} | {_cell(key.meaning)} |")
    lines += ["", f"Its values in the {what}:", ""]
    lines += ["| key | " + " | ".join(f"`{n}`" for n in presets) + " |", "|---|" + "---|" * len(presets)]
    for key in keys:
        values = " | ".join(_preset_value(data, key.path) for data in presets.values())
        lines.append(f"| `{key.path.rpartition('.')[2]}` | {values} |")
    return [*lines, ""]


def config_reference() -> str:
    """The Markdown reference of every key of a configuration file, table by table."""
    presets = {name: preset(name).to_dict() for name in PRESETS}
    every = config_keys()
    lines: list[str] = []
    for table in (k for k in every if k.kind == "table"):
        keys = [k for k in every if k.kind != "table" and k.path.rpartition(".")[0] == table.path]
        lines += _table_section(table, keys, presets)
    return "\n".join(lines)


def spec_reference() -> str:
    """The Markdown reference of every key of a robot spec, table by table (the top-level keys first),
    with its value in each robot of ``models/`` (``(absent)``: the default of its dataclass)."""
    robots = {name: dataclasses.asdict(builtin_spec(name)) for name in spec_names()}
    every = config_keys(RobotSpec)
    top = ConfigKey("", "table", "", "the robot's name and mass")
    lines: list[str] = []
    for table in [top, *(k for k in every if k.kind == "table")]:
        keys = [k for k in every if k.kind != "table" and k.path.rpartition(".")[0] == table.path]
        if keys:
            lines += _table_section(table, keys, robots, "robots of `models/`")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """``python -m humanoid_srf.cli.reference cli|config|spec``: print that reference."""
    parser = argparse.ArgumentParser(prog="python -m humanoid_srf.cli.reference")
    parser.add_argument("which", choices=("cli", "config", "spec"))
    args = parser.parse_args(argv)
    references = {"cli": cli_reference, "config": config_reference, "spec": spec_reference}
    sys.stdout.write(references[args.which]())
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


__all__ = [
    "EXIT_CODES",
    "ConfigKey",
    "attribute_docs",
    "cli_reference",
    "commands",
    "config_keys",
    "config_reference",
    "documented_actions",
    "spec_reference",
    "split_unit",
    "undocumented_flags",
    "undocumented_keys",
]
