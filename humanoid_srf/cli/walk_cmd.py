"""``humanoid-srf walk``: certify the MPC, then walk Talos in MuJoCo (headless), optionally recording
a Rerun ``.rrd`` file and a JSON summary.

MuJoCo, Pinocchio and Rerun are imported inside :func:`cmd_walk` only, so that the other commands
(``verify`` and ``sweep`` in particular) never load them.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.cli.common import (
    EXIT_FAIL,
    EXIT_OK,
    CommandError,
    add_config_arguments,
    check_output,
    config_from_arguments,
    progress,
)
from humanoid_srf.params import ConfigError

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers
    from humanoid_srf.params import WalkingConfig
    from humanoid_srf.walking.loop import WalkSummary


def print_summary(config: WalkingConfig, summary: WalkSummary) -> None:
    """The two lines ``walk`` prints on stdout: what the robot did, then how well it tracked."""
    print(
        f"{config.robot.name}: walked {summary.duration_s:.1f} s, {summary.steps} steps, "
        f"{summary.distance_m:.2f} m forward ({summary.mean_speed_mps:.3f} m/s), "
        f"{summary.lateral_m:.2f} m sideways; fell: {summary.fell}"
        + (f" ({summary.fall_reason})" if summary.fell else "")
    )
    print(
        f"  worst CoP excursion {summary.max_cop_margin_violation_m * 1000:.1f} mm, worst CoM error "
        f"{summary.max_com_error_m * 1000:.1f} mm, CoP tracking median "
        f"{summary.cop_tracking_median_m * 1000:.1f} mm (p95 {summary.cop_tracking_p95_m * 1000:.1f} mm), "
        f"{summary.projected_states} projected states, "
        f"final CoM speed {summary.final_com_speed_mps:.3f} m/s, "
        f"real-time factor {summary.realtime_factor:.1f}"
    )


def cmd_walk(args: argparse.Namespace) -> int:
    """Refuse (exit 1) unless the certificate holds, then walk; exit 1 if the robot fell, else 0."""
    from humanoid_srf.recording.mujoco_meshes import talos_recorder
    from humanoid_srf.robot.paths import RobotDataNotFoundError
    from humanoid_srf.walking.gate import CertificateRefusedError, default_cache_dir, require_certificate
    from humanoid_srf.walking.loop import WalkSettings, walk

    config = config_from_arguments(args)
    check_output(args.out, ".rrd", "--out")
    check_output(args.summary, ".json", "--summary")
    settings = WalkSettings(
        duration=args.duration, speed=args.speed, lateral=args.lateral, stop_at=args.stop_at
    ).validate(config)
    cache = None if args.no_cache else (args.cache_dir or default_cache_dir())
    try:
        verdict = require_certificate(config, cache, progress)
    except CertificateRefusedError as refused:
        raise CommandError(str(refused), EXIT_FAIL) from None
    recorder = None
    try:
        if args.out:
            recorder = talos_recorder(args.out, verdict.markdown())
        sink = None if recorder is None else recorder.add
        summary = walk(config, settings, sink=sink, progress=progress, certificate=verdict)
    except (RobotDataNotFoundError, FileNotFoundError) as error:
        raise ConfigError("model", str(error)) from None
    finally:
        if recorder is not None:
            recorder.close()
            print(f"wrote {args.out}", file=sys.stderr)
    print_summary(config, summary)
    if args.summary:
        args.summary.write_text(json.dumps(summary.to_dict(), indent=2))
        print(f"wrote {args.summary}", file=sys.stderr)
    return EXIT_FAIL if summary.fell else EXIT_OK


def register(subparsers: Subparsers) -> None:
    """Add the ``walk`` command."""
    p = subparsers.add_parser("walk", help="certify the MPC, then walk Talos in MuJoCo (headless)")
    add_config_arguments(p)
    p.add_argument("--duration", type=float, default=20.0, help="walking time [s] (default 20)")
    p.add_argument("--speed", type=float, default=0.3, help="forward velocity command [m/s] (default 0.3)")
    p.add_argument("--lateral", type=float, default=0.0, help="lateral velocity command [m/s] (default 0)")
    p.add_argument("--stop-at", type=float, help="time of a stop command [s] (default: never)")
    p.add_argument("--out", type=Path, help="write a Rerun recording (.rrd)")
    p.add_argument("--summary", type=Path, help="write the walk summary (.json)")
    p.add_argument("--cache-dir", type=Path, help="certificate cache (default ~/.cache/humanoid_srf)")
    p.add_argument("--no-cache", action="store_true", help="always re-certify")
    p.set_defaults(func=cmd_walk)
