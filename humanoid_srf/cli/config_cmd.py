"""``humanoid-srf config``: print a parameter set as TOML (the input of ``--config``), or with
``--explain`` where each of its values comes from."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from humanoid_srf.cli.common import (
    EXIT_OK,
    add_config_arguments,
    check_output,
    loaded_from_arguments,
    override_flag,
    overrides_from_arguments,
    write_output,
)
from humanoid_srf.params import LoadedConfig, to_toml, written_tables

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers


def cmd_config(args: argparse.Namespace) -> int:
    """Write the configuration as TOML (or its explanation) to ``--out`` or stdout (``-`` too)."""
    check_output(args.out, None, "--out", stdout=True)
    loaded = loaded_from_arguments(args)
    changes = overrides_from_arguments(args)
    config = loaded.config.replace_mpc(**changes) if changes else loaded.config
    text = explain(loaded, changes, args) if args.explain else to_toml(config, base=loaded.base)
    if args.out is None:
        args.out = Path("-")
    write_output(args.out, text)
    return EXIT_OK


def explain(loaded: LoadedConfig, changes: dict[str, Any], args: argparse.Namespace) -> str:
    """Every value of the configuration with where it comes from, as TOML dotted keys (the text loads
    back as a complete configuration): the file, its base preset, or a command-line override."""
    config = loaded.config.replace_mpc(**changes) if changes else loaded.config
    from_base = set(loaded.from_base)
    if args.config:
        source, header = str(args.config), f"# {args.config}"
        header += f' (base = "{loaded.base}")' if loaded.base else " (no base preset: every field given)"
    else:
        source, header = f"preset {loaded.base}", f"# preset {loaded.base}"
    rows = []
    for path, value in _leaves(written_tables(config, loaded.base)):
        field = path.removeprefix("mpc.")
        if path.startswith("mpc.") and field in changes:
            origin = override_flag(field)
        elif path in from_base:
            origin = f"base {loaded.base}" if args.config else source
        else:
            origin = source
        rows.append((f"{path} = {_toml(value)}", origin))
    taken = sum(origin.startswith("base ") for _, origin in rows) if args.config else len(rows) - len(changes)
    lines = [header, f"# {taken} value(s) from the base preset, {len(changes)} from options"]
    lines.append(f"base = {json.dumps(loaded.base)}" if loaded.base else "")
    width = max(len(text) for text, _ in rows)
    lines.extend(f"{text:<{width}}  # {origin}" for text, origin in rows)
    return "\n".join(line for line in lines if line) + "\n"


def _leaves(data: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    out = []
    for key, value in data.items():
        path = f"{prefix}.{key}" if prefix else key
        out.extend(_leaves(value, path) if isinstance(value, dict) else [(path, value)])
    return out


def _toml(value: Any) -> str:
    return json.dumps(value) if isinstance(value, str) else repr(value)


def register(subparsers: Subparsers) -> None:
    """Add the ``config`` command."""
    p = subparsers.add_parser("config", help="print a parameter set as TOML (input for --config)")
    add_config_arguments(p)
    p.add_argument("--out", type=Path, help="write to this file instead of stdout ('-': stdout)")
    p.add_argument(
        "--explain",
        action="store_true",
        help="list every value with where it comes from: the file, its base preset or an option",
    )
    p.set_defaults(func=cmd_config)
