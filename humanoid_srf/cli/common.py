"""What every ``humanoid-srf`` command shares: exit codes, errors, the configuration arguments and
progress messages.

Imported by each command module; imports nothing of :mod:`humanoid_srf.cli` itself (no cycle).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.params import PRESETS, TERMINAL_CONSTRAINTS, ConfigError, WalkingConfig, load_config, preset

if TYPE_CHECKING:
    #: The object ``ArgumentParser.add_subparsers`` returns, which each command's ``register`` fills.
    Subparsers = argparse._SubParsersAction[argparse.ArgumentParser]

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT = 0, 1, 2
#: Exit code on Ctrl-C (128 + SIGINT, as a shell reports it).
EXIT_INTERRUPTED = 130

#: ``--horizon`` etc. of :func:`add_config_arguments`: (argparse destination, ``mpc`` field).
_MPC_OVERRIDES = (
    ("horizon", "horizon"),
    ("steps", "steps"),
    ("step_duration", "step_duration"),
    ("sampling", "sampling_time"),
    ("terminal", "terminal"),
)


class CommandError(HumanoidSRFError):
    """A failure the command reports with a message and an exit code (no traceback)."""

    def __init__(self, message: str, code: int = EXIT_FAIL) -> None:
        super().__init__(message)
        self.code = code


def progress(message: str) -> None:
    """Print one indented progress line on stderr (flushed: it is interleaved with long runs)."""
    print(f"  {message}", file=sys.stderr, flush=True)


def add_config_arguments(parser: argparse.ArgumentParser, overrides: bool = True) -> None:
    """``--preset NAME | --config FILE`` and the MPC overrides applied on top of it."""
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--preset", choices=sorted(PRESETS), help="built-in parameter set (default: talos)")
    source.add_argument("--config", type=Path, help="TOML configuration (see `humanoid-srf config`)")
    if overrides:
        parser.add_argument("--horizon", type=int, help="override mpc.horizon N [samples]")
        parser.add_argument("--steps", type=int, help="override mpc.steps m")
        parser.add_argument("--step-duration", type=float, help="override mpc.step_duration t_s [s]")
        parser.add_argument("--sampling", type=float, help="override mpc.sampling_time T [s]")
        parser.add_argument(
            "--terminal",
            choices=TERMINAL_CONSTRAINTS,
            help="override mpc.terminal: the paper's (13) 'capture_point' or the invariant 'rest'",
        )


def config_from_arguments(args: argparse.Namespace, default_preset: str = "talos") -> WalkingConfig:
    """The configuration named by ``--config`` or ``--preset`` (else ``default_preset``), with the
    MPC overrides of :func:`add_config_arguments` applied (and validated) on top of it."""
    config = (
        load_config(args.config) if getattr(args, "config", None) else preset(args.preset or default_preset)
    )
    changes = {
        field: getattr(args, name) for name, field in _MPC_OVERRIDES if getattr(args, name, None) is not None
    }
    return config.replace_mpc(**changes) if changes else config


def check_output(path: Path | None, suffix: str, name: str) -> None:
    """Refuse (``ConfigError`` naming the option ``name``) an output ``path`` that does not end in
    ``suffix`` or whose directory does not exist; ``None`` (no output asked) passes."""
    if path is None:
        return
    if path.suffix != suffix:
        raise ConfigError(name, f"must name a {suffix} file, got {str(path)!r}")
    if path.parent != Path() and not path.parent.is_dir():
        raise ConfigError(name, f"directory {str(path.parent)!r} does not exist")


__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAIL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "CommandError",
    "add_config_arguments",
    "check_output",
    "config_from_arguments",
    "progress",
]
