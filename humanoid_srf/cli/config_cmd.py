"""``humanoid-srf config``: print a parameter set as TOML (the input of ``--config``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.cli.common import EXIT_OK, add_config_arguments, config_from_arguments
from humanoid_srf.params import to_toml

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers


def cmd_config(args: argparse.Namespace) -> int:
    """Write the configuration as TOML to ``--out`` or stdout."""
    text = to_toml(config_from_arguments(args))
    if args.out:
        args.out.write_text(text)
        print(f"wrote {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def register(subparsers: Subparsers) -> None:
    """Add the ``config`` command."""
    p = subparsers.add_parser("config", help="print a parameter set as TOML (input for --config)")
    add_config_arguments(p)
    p.add_argument("--out", type=Path, help="write to this file instead of stdout")
    p.set_defaults(func=cmd_config)
