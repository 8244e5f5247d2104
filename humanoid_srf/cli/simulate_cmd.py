"""``humanoid-srf simulate``: walk the LIPM alone under the MPC (no robot) and print what it did."""

from __future__ import annotations

import argparse
import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

from humanoid_srf.cli.common import EXIT_OK, CommandError, add_config_arguments, config_from_arguments
from humanoid_srf.params import ConfigError

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers


def cmd_simulate(args: argparse.Namespace) -> int:
    """Walk the LIPM alone under the MPC (no robot): forward, optionally sideways, then stop."""
    from humanoid_srf.mpc import InfeasibleMPCError
    from humanoid_srf.simulation import VelocityCommand, simulate_lipm

    config = config_from_arguments(args)
    check_arguments(args, config.mpc.sampling_time)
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


def check_arguments(args: argparse.Namespace, sampling_time: float) -> None:
    """Refuse (exit 2) a duration shorter than one sampling period, non-finite commands, a stop time
    that is not a time >= 0."""
    if not (math.isfinite(args.duration) and args.duration >= sampling_time):
        raise ConfigError("--duration", f"must be a time >= T = {sampling_time} s, got {args.duration}")
    for name in ("speed", "lateral"):
        if not math.isfinite(getattr(args, name)):
            raise ConfigError(f"--{name}", f"must be a finite velocity, got {getattr(args, name)}")
    if not (math.isfinite(args.stop_at) and args.stop_at >= 0.0):
        raise ConfigError("--stop-at", f"must be a time >= 0 s, got {args.stop_at}")


def register(subparsers: Subparsers) -> None:
    """Add the ``simulate`` command."""
    p = subparsers.add_parser("simulate", help="walk the LIPM alone under the MPC (no robot)")
    add_config_arguments(p)
    p.add_argument("--duration", type=float, default=20.0, help="seconds to simulate (default 20)")
    p.add_argument("--speed", type=float, default=0.3, help="forward velocity command [m/s] (default 0.3)")
    p.add_argument("--lateral", type=float, default=0.0, help="lateral velocity command [m/s] (default 0)")
    p.add_argument("--stop-at", type=float, default=15.0, help="time of the stop command [s] (default 15)")
    p.set_defaults(func=cmd_simulate)
