"""``humanoid-srf``: a thin command line over the library, one module per command.

:mod:`.common` (exit codes, :class:`CommandError`, the configuration arguments, progress messages),
:mod:`.config_cmd`, :mod:`.simulate_cmd`, :mod:`.verify_cmd`, :mod:`.sweep_cmd` and :mod:`.walk_cmd`
(each with a ``register(subparsers)``).  Run it as ``humanoid-srf`` or ``python -m humanoid_srf.cli``.

Exit codes: 0 success (certificate holds), 1 failure (certificate fails, MPC infeasible, robot fell),
2 bad input (malformed configuration, impossible parameter, missing file), 130 interrupted.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from humanoid_srf.cli import config_cmd, simulate_cmd, sweep_cmd, verify_cmd, walk_cmd
from humanoid_srf.cli.common import EXIT_BAD_INPUT, EXIT_FAIL, EXIT_INTERRUPTED, EXIT_OK, CommandError
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.params import ConfigError

#: The commands, in the order ``humanoid-srf --help`` lists them.
_COMMANDS = (config_cmd, simulate_cmd, verify_cmd, sweep_cmd, walk_cmd)


def build_parser() -> argparse.ArgumentParser:
    """The ``humanoid-srf`` parser with every command registered."""
    parser = argparse.ArgumentParser(
        prog="humanoid-srf",
        description="Certified humanoid walking: LIPM MPC with a strong-recursive-feasibility certificate.",
    )
    subparsers = parser.add_subparsers(dest="command", required=True)
    for command in _COMMANDS:
        command.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` (default: ``sys.argv[1:]``), run the command and return its exit code.

    Errors raised on purpose become one line on stderr: a :class:`~humanoid_srf.params.ConfigError`
    exits 2, a :class:`CommandError` its own code, any other
    :class:`~humanoid_srf.errors.HumanoidSRFError` (an infeasible MPC, ...) 1; Ctrl-C exits 130.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ConfigError as error:
        print(f"humanoid-srf: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except CommandError as error:
        print(f"humanoid-srf: {error}", file=sys.stderr)
        return error.code
    except HumanoidSRFError as error:
        print(f"humanoid-srf: {error}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        print("humanoid-srf: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAIL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "CommandError",
    "build_parser",
    "main",
]
