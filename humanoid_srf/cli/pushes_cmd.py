"""``humanoid-srf pushes``: the push campaign (:mod:`humanoid_srf.campaigns.pushes`) -- certify, then
bisect the largest survived impulse per direction and phase of the step cycle, in a process pool.

MuJoCo and Pinocchio are imported inside :func:`cmd_pushes` only (as in ``walk``).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.atomic_io import atomic_directory
from humanoid_srf.cli.common import (
    EXIT_FAIL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    NO_MATPLOTLIB,
    CommandError,
    add_cache_arguments,
    add_config_arguments,
    add_engine_arguments,
    add_progress_arguments,
    cache_from_arguments,
    config_from_arguments,
    counting,
    describe_engine,
    engine_from_arguments,
    locked_output_dir,
    messages,
    progress_bar,
    signals,
)
from humanoid_srf.params import ConfigError

if TYPE_CHECKING:
    from humanoid_srf.campaigns.pushes import PushCampaignResult, PushResult
    from humanoid_srf.cli.common import Subparsers

#: (flag, argparse destination, integer?) of the numbers that must be > 0 (integers: >= 1).
_POSITIVE = (
    ("--directions", "directions", True),
    ("--phases", "phases", True),
    ("--steady-cycles", "steady_cycles", True),
    ("--push-duration", "push_duration", False),
    ("--resolution", "resolution", False),
    ("--survive", "survive", False),
    ("--start-impulse", "start_impulse", False),
    ("--max-impulse", "max_impulse", False),
)


def check_arguments(args: argparse.Namespace) -> None:
    """Refuse (``ConfigError`` naming the flag: exit 2) a count below 1, a time or impulse <= 0, a
    non-finite speed, a maximum impulse below the first one, an ``--out`` that is a file."""
    for flag, name, integer in _POSITIVE:
        value = getattr(args, name)
        if integer and value < 1:
            raise ConfigError(flag, f"must be an integer >= 1, got {value}")
        if not integer and not (math.isfinite(value) and value > 0):
            raise ConfigError(flag, f"must be a finite number > 0, got {value}")
    if not math.isfinite(args.speed):
        raise ConfigError("--speed", f"must be finite, got {args.speed}")
    if args.max_impulse < args.start_impulse:
        raise ConfigError("--max-impulse", f"must be >= --start-impulse = {args.start_impulse}")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise ConfigError("--out", f"{str(args.out)!r} exists and is not a directory")


def _case_line(done: int, total: int, result: PushResult) -> str:
    """The progress line of a finished case: its direction and phase, what it survived."""
    from humanoid_srf.campaigns.pushes import direction_label

    what = f"{direction_label(result.direction_deg)}, {result.phase.label}, t = {result.push_time_s:.2f} s"
    if result.error:
        return f"[{done}/{total}] {what}: FAILED: {result.error}"
    falls = (
        "never fell"
        if result.fell_at_Ns is None
        else f"falls at {result.fell_at_Ns:.4g} N s ({result.fall_reason})"
    )
    return (
        f"[{done}/{total}] {what}: survives {result.max_impulse_Ns:.4g} N s, {falls}; "
        f"{result.walks} walks, {result.seconds:.1f} s"
    )


def _write(result: PushCampaignResult, out: Path) -> None:
    from humanoid_srf.campaigns.pushes import write_csv, write_json, write_png

    names = ["pushes.json", "pushes.csv"]
    with atomic_directory(out) as directory:  # a new directory appears complete
        write_json(result, directory / "pushes.json")
        write_csv(result, directory / "pushes.csv")
        try:
            if write_png(result, directory / "pushes.png"):
                names.append("pushes.png")
            else:
                print(f"no pushes.png: {NO_MATPLOTLIB}", file=sys.stderr)
        except Exception as error:  # the plot is a convenience: never fail the campaign for it
            print(f"no pushes.png: {type(error).__name__}: {error}", file=sys.stderr)
    print(f"wrote {', '.join(str(out / name) for name in names)}", file=sys.stderr)


def cmd_pushes(args: argparse.Namespace) -> int:
    """Certify, run the campaign, print the table, write the outputs; exit 0 when every case ran, 1
    when the certificate is refused or a case failed (an error, not a fall).  ``--out`` is locked for
    the whole run (a second campaign into it is refused, exit 2).  Interrupted (SIGINT, SIGTERM) while
    the cases run: the running cases are stopped, the finished ones printed and written
    (``"interrupted": true``), exit 130 / 143."""
    from humanoid_srf.campaigns.pushes import CampaignError, PushCampaign, run_campaign, table
    from humanoid_srf.walking.gate import CertificateRefusedError, require_certificate

    check_arguments(args)
    config = config_from_arguments(args)
    engine = engine_from_arguments(args)
    campaign = PushCampaign(
        speed=args.speed,
        directions=args.directions,
        phases=args.phases,
        push_duration=args.push_duration,
        resolution=args.resolution,
        survive=args.survive,
        steady_cycles=args.steady_cycles,
        start_impulse=args.start_impulse,
        max_impulse=args.max_impulse,
    ).validate(config)
    with locked_output_dir(args.out, "--out"):
        cache = cache_from_arguments(args)
        try:
            require_certificate(config, cache, messages(args))
        except CertificateRefusedError as refused:
            raise CommandError(str(refused), EXIT_FAIL) from None
        total = campaign.directions * campaign.phases
        with progress_bar(args, total, "pushes", "cases") as bar:
            bar.note(
                f"push campaign: {campaign.directions} directions x {campaign.phases} phases = {total} "
                f"cases on {describe_engine(engine)}",
                indent=False,
            )
            try:
                result = run_campaign(config, campaign, workers=engine, progress=counting(bar, _case_line))
            except CampaignError as error:
                raise CommandError(str(error), EXIT_FAIL) from None
        if result.interrupted:  # the finished cases are written; a second signal waits for them
            signals.defer()
        print(table(result))
        if args.out is not None:
            _write(result, args.out)
    if result.interrupted:  # main reports the signal: 130 SIGINT, 143 SIGTERM
        return EXIT_INTERRUPTED
    return EXIT_FAIL if result.failures else EXIT_OK


def register(subparsers: Subparsers) -> None:
    """Add the ``pushes`` command."""
    p = subparsers.add_parser(
        "pushes", help="push campaign: largest survived impulse per direction and phase of the step cycle"
    )
    add_config_arguments(p)
    p.add_argument("--speed", type=float, default=0.3, help="forward velocity command [m/s] (default 0.3)")
    p.add_argument("--directions", type=int, default=8, help="evenly spaced push directions (default 8)")
    p.add_argument(
        "--phases", type=int, default=4, help="evenly spaced instants over the two-step cycle (default 4)"
    )
    p.add_argument("--push-duration", type=float, default=0.1, help="duration of each push [s] (default 0.1)")
    p.add_argument("--resolution", type=float, default=1.0, help="bisection resolution [N s] (default 1)")
    p.add_argument("--survive", type=float, default=3.0, help="walking time after the push [s] (default 3)")
    p.add_argument(
        "--steady-cycles",
        type=int,
        default=2,
        help="whole two-step cycles walked before the measured one (default 2)",
    )
    p.add_argument("--start-impulse", type=float, default=16.0, help="first impulse tried [N s] (default 16)")
    p.add_argument(
        "--max-impulse", type=float, default=256.0, help="largest impulse tried [N s] (default 256)"
    )
    add_engine_arguments(p)
    p.add_argument(
        "--out",
        type=Path,
        help="directory for pushes.json, pushes.csv and pushes.png; locked while the campaign runs",
    )
    add_cache_arguments(p)
    add_progress_arguments(p)
    p.set_defaults(func=cmd_pushes)
