"""``humanoid-srf``: a thin command line over the library, one module per command.

:mod:`.common` (exit codes, :class:`CommandError`, the configuration arguments, progress messages),
:mod:`.config_cmd`, :mod:`.simulate_cmd`, :mod:`.verify_cmd`, :mod:`.sweep_cmd` and :mod:`.walk_cmd`
(each with a ``register(subparsers)``).  Run it as ``humanoid-srf`` or ``python -m humanoid_srf.cli``.

Exit codes: 0 success (certificate holds), 1 failure (certificate fails or cannot be decided, MPC
infeasible, robot fell, an output could not be written after the work), 2 bad input (malformed or
unreadable configuration, impossible parameter, missing file, an output path that cannot be written),
130 interrupted (SIGINT), 143 terminated (SIGTERM), 141 standard output closed early.  No error
prints a traceback: an unexpected one prints one line ``internal error`` (exit 1); set
``HUMANOID_SRF_TRACEBACK=1`` to see its traceback.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence

from humanoid_srf.cli import (
    campaign_cmd,
    config_cmd,
    envelope_cmd,
    pushes_cmd,
    simulate_cmd,
    sweep_cmd,
    verify_cmd,
    walk_cmd,
)
from humanoid_srf.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_BROKEN_PIPE,
    EXIT_FAIL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_TERMINATED,
    CommandError,
    signals,
)
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.params import ConfigError

#: What the last line says when a signal stopped the command.
_SIGNAL_WORD: dict[int, str] = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated"}

#: The commands, in the order ``humanoid-srf --help`` lists them.
_COMMANDS = (
    config_cmd,
    simulate_cmd,
    verify_cmd,
    sweep_cmd,
    envelope_cmd,
    walk_cmd,
    pushes_cmd,
    campaign_cmd,
)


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
    :class:`~humanoid_srf.errors.HumanoidSRFError` (an infeasible MPC, ...) 1; Ctrl-C (SIGINT) exits
    130, SIGTERM 143 (both raised as a ``KeyboardInterrupt`` while the command runs, so that its
    temporary files are removed); an ``OSError`` (a disk full while writing) 1; anything else is an
    internal error, one line, exit 1.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    with signals.installed():
        code = _run(args)
    return code


def _run(args: argparse.Namespace) -> int:
    """The command of ``args`` with its errors mapped to one line on stderr and an exit code."""
    try:
        code = int(args.func(args))
        if signals.received is not None:  # the command stopped on it, its outputs completed (walk)
            return _stopped(signals.received)
        return code
    except ConfigError as error:
        print(f"humanoid-srf: error: {_printable(error)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except CommandError as error:
        print(f"humanoid-srf: {error}", file=sys.stderr)
        return error.code
    except HumanoidSRFError as error:
        print(f"humanoid-srf: {error}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt as error:
        # The signal the handler received, whichever exception carried it up (a case re-raises a bare
        # KeyboardInterrupt): SIGTERM is 143, never SIGINT's 130.
        received = signals.received
        return _stopped(received if received is not None else getattr(error, "signum", signal.SIGINT))
    except BrokenPipeError:
        # The reader of stdout went away (``| head``): stop quietly; Python would complain at exit
        # when flushing stdout, so point it at /dev/null.
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except OSError as error:
        print(f"humanoid-srf: {error}", file=sys.stderr)
        return EXIT_FAIL
    except Exception as error:
        if os.environ.get("HUMANOID_SRF_TRACEBACK"):
            raise
        print(
            f"humanoid-srf: internal error: {type(error).__name__}: {_printable(error)} "
            "(please report it; HUMANOID_SRF_TRACEBACK=1 shows the traceback)",
            file=sys.stderr,
        )
        return EXIT_FAIL


def _stopped(signum: int) -> int:
    """Say which signal stopped the command (one line on stderr); its exit code, 128 + the signal
    (130 SIGINT, 143 SIGTERM), as a shell reports it."""
    print(f"humanoid-srf: {_SIGNAL_WORD.get(signum, 'interrupted')}", file=sys.stderr)
    return 128 + signum  # EXIT_INTERRUPTED, EXIT_TERMINATED


def _printable(error: BaseException) -> str:
    """The message of ``error`` on one line, control characters escaped (it may quote user input)."""
    text = str(error)
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_BROKEN_PIPE",
    "EXIT_FAIL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_TERMINATED",
    "CommandError",
    "build_parser",
    "main",
]
