"""``humanoid-srf``: a thin command line over the library.

Exit codes: 0 success (certificate holds), 1 failure (certificate fails, MPC infeasible, robot fell),
2 bad input (malformed configuration, impossible parameter, missing file).
"""

from __future__ import annotations

import argparse
import itertools
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from humanoid_srf.mpc import InfeasibleMPCError
from humanoid_srf.params import (
    PRESETS,
    TERMINAL_CONSTRAINTS,
    ConfigError,
    WalkingConfig,
    load_config,
    preset,
    to_toml,
)

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT = 0, 1, 2


class CommandError(Exception):
    """A failure the command reports with a message and an exit code (no traceback)."""

    def __init__(self, message: str, code: int = EXIT_FAIL) -> None:
        super().__init__(message)
        self.code = code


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
    config = (
        load_config(args.config) if getattr(args, "config", None) else preset(args.preset or default_preset)
    )
    changes = {
        field: getattr(args, name)
        for name, field in (
            ("horizon", "horizon"),
            ("steps", "steps"),
            ("step_duration", "step_duration"),
            ("sampling", "sampling_time"),
            ("terminal", "terminal"),
        )
        if getattr(args, name, None) is not None
    }
    return config.replace_mpc(**changes) if changes else config


# ------------------------------------------------------------------------------------------ commands


def cmd_config(args: argparse.Namespace) -> int:
    text = to_toml(config_from_arguments(args))
    if args.out:
        args.out.write_text(text)
        print(f"wrote {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def cmd_simulate(args: argparse.Namespace) -> int:
    """Walk the LIPM alone under the MPC (no robot): forward, optionally sideways, then stop."""
    from humanoid_srf.simulation import VelocityCommand, simulate_lipm

    config = config_from_arguments(args)
    commands = [
        VelocityCommand(0.0, vx=args.speed, vy=args.lateral),
        VelocityCommand(args.stop_at, stop=True),
    ]
    try:
        walk = simulate_lipm(config, commands, args.duration)
    except InfeasibleMPCError as error:
        raise CommandError(str(error)) from None
    x = np.array([s.x for s in walk])
    solve_ms = np.array([s.plan.solve_seconds for s in walk]) * 1e3
    switches = sum(1 for a, b in itertools.pairwise(walk) if a.gait.phase.support != b.gait.phase.support)
    moving = np.array([s.time for s in walk]) < args.stop_at
    print(f"{config.robot.name}: {args.duration:.1f} s on the LIPM, {switches} steps")
    print(f"  distance x {x[-1, 0] - x[0, 0]:.3f} m, y {x[-1, 3] - x[0, 3]:.3f} m")
    print(f"  mean CoM velocity while commanded: {x[moving, 1].mean():.3f} m/s (command {args.speed} m/s)")
    print(f"  final CoM speed {np.hypot(x[-1, 1], x[-1, 4]):.4f} m/s, standing: {walk[-1].gait.standing}")
    print(f"  MPC solve: median {np.median(solve_ms):.3f} ms, p95 {np.percentile(solve_ms, 95):.3f} ms")
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="humanoid-srf",
        description="Certified humanoid walking: LIPM MPC with a strong-recursive-feasibility certificate.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("config", help="print a parameter set as TOML (input for --config)")
    add_config_arguments(p)
    p.add_argument("--out", type=Path, help="write to this file instead of stdout")
    p.set_defaults(func=cmd_config)

    p = sub.add_parser("simulate", help="walk the LIPM alone under the MPC (no robot)")
    add_config_arguments(p)
    p.add_argument("--duration", type=float, default=20.0, help="seconds to simulate (default 20)")
    p.add_argument("--speed", type=float, default=0.3, help="forward velocity command [m/s] (default 0.3)")
    p.add_argument("--lateral", type=float, default=0.0, help="lateral velocity command [m/s] (default 0)")
    p.add_argument("--stop-at", type=float, default=15.0, help="time of the stop command [s] (default 15)")
    p.set_defaults(func=cmd_simulate)

    from humanoid_srf import verify_cli, walk_cli  # these commands live above the core CLI helpers

    verify_cli.register(sub)
    walk_cli.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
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
    except KeyboardInterrupt:
        print("humanoid-srf: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
