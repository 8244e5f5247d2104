"""``humanoid-srf envelope``: the steady (vx, vy) commands the MPC can sustain, and the walk's margin."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from humanoid_srf.cli.common import (
    EXIT_OK,
    NO_MATPLOTLIB,
    add_config_arguments,
    check_output,
    config_from_arguments,
    report_stream,
    write_output,
)
from humanoid_srf.params import ConfigError

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers
    from humanoid_srf.envelope import CommandEnvelope
    from humanoid_srf.params import WalkingConfig

_TIMELINE_SUFFIXES = (".toml", ".csv")


def envelope_report(config: WalkingConfig, envelope: CommandEnvelope) -> str:
    """The printed envelope: vertices, the 8 directional limits (with the bounds that cap them) and
    the walk fraction."""
    from humanoid_srf.envelope import (
        DIRECTIONS,
        CommandEnvelope,
        com_region_bound,
        nominal_step_bound,
        step_region_bound,
    )

    step = CommandEnvelope(step_region_bound(config))
    com = CommandEnvelope(com_region_bound(config))
    try:
        nominal: CommandEnvelope | None = CommandEnvelope(nominal_step_bound(config))
    except ValueError:  # degenerate: no command has both nominal steps in S
        nominal = None
    f = envelope.walk_fraction
    lines = [
        f"command envelope of {config.robot.name} (t_s = {config.mpc.step_duration:g} s, "
        f"T = {config.mpc.sampling_time:g} s): steady CoM velocities the MPC can sustain [m/s]",
        "  vertices (vx, vy), counter-clockwise:",
        *(f"    {vx:+.4f} {vy:+.4f}" for vx, vy in envelope.vertices),
        "",
        f"  {'direction':<15} {'border':>7} {f'walk {f:g}':>9} {'S (1)':>7} {'C cont. (2)':>11} "
        f"{'nominal (4)':>11}  capped by",
    ]
    for name, u in DIRECTIONS.items():
        border = envelope.radius(np.array(u))
        by_step = step.radius(np.array(u))
        cap = "step region S" if border >= by_step - 1e-6 else "CoM region C / sole / horizon (3)"
        by_nominal = f"{nominal.radius(np.array(u)):11.4f}" if nominal is not None else f"{'-':>11}"
        lines.append(
            f"  {name:<15} {border:7.4f} {f * border:9.4f} {by_step:7.4f} "
            f"{com.radius(np.array(u)):11.4f} {by_nominal}  {cap}"
        )
    lines += [
        "",
        f"  walk fraction {f:g}: the walk saturates a command to {f:g} x the border along its own "
        f"direction (it keeps a {100 * (1 - f):.0f} % margin inside the envelope)",
        "  (1) the step region bound (S + M S) / (2 t_s); (2) the continuous-time CoM region bound, rough;",
        "  (4) where the cost's nominal steps lie in S (beyond it the MPC walks below its command);",
        "  the border is (3), the sampled steady gait (see humanoid_srf.envelope)",
        "",
        *yaw_rate_lines(config),
    ]
    return "\n".join(lines)


def yaw_rate_lines(config: WalkingConfig) -> list[str]:
    """The turning limits the walk applies: the yaw schedule (:mod:`humanoid_srf.yaw`) of the
    configuration's Theta and limits (``config.yaw``, its ``[yaw]`` table)."""
    yaw = config.yaw
    t_s = config.mpc.step_duration
    levels = ", ".join(f"{v:+g}" for v in yaw.levels)
    return [
        f"  yaw rate: at most {yaw.max_rate(t_s):.4f} rad/s sustained (the feet alternate outward and "
        f"inward steps: {yaw.max_rate(t_s) * t_s:g} rad per step of {t_s:g} s on average); a larger "
        "command is limited to it (reported by walk)",
        f"  yaw increments per step Theta = {{{levels}}} rad, inward <= {yaw.inward_limit:.3f} rad "
        f"(the tightest hip yaw of the robots), outward <= {yaw.outward_limit:.3f} rad (what the "
        "certificate of turning covers), one level of Theta per step at most;",
        "  the (vx, vy) envelope above is that of straight walking",
    ]


def cmd_envelope(args: argparse.Namespace) -> int:
    """Print the envelope; ``--json`` writes it, ``--random-timeline`` writes a seeded random timeline
    inside the walk polygon."""
    from humanoid_srf.envelope import WALK_FRACTION, command_envelope
    from humanoid_srf.walking.commands import random_timeline

    config = config_from_arguments(args)
    fraction = WALK_FRACTION if args.walk_fraction is None else args.walk_fraction
    if not (0.0 < fraction <= 1.0):
        raise ConfigError("--walk-fraction", f"must be in (0, 1], got {fraction}")
    check_output(args.json, None, "--json", stdout=True)
    check_output(args.plot, ".png", "--plot")
    if args.random_timeline is not None:
        if args.random_timeline.suffix not in _TIMELINE_SUFFIXES:
            raise ConfigError(
                "--random-timeline", f"must name a .toml or .csv file, got {args.random_timeline}"
            )
        check_output(args.random_timeline, args.random_timeline.suffix, "--random-timeline")
        if not (math.isfinite(args.duration) and args.duration > 0.0):
            raise ConfigError("--duration", f"must be a finite time > 0 s, got {args.duration}")
        if args.seed < 0:
            raise ConfigError("--seed", f"must be >= 0, got {args.seed}")
        if not (math.isfinite(args.yaw_rate_max) and args.yaw_rate_max >= 0.0):
            raise ConfigError("--yaw-rate-max", f"must be a finite rate >= 0 rad/s, got {args.yaw_rate_max}")
    envelope = command_envelope(config, fraction)
    with report_stream(args.json):
        print(envelope_report(config, envelope))
    sys.stdout.flush()
    write_output(args.json, json.dumps(envelope.to_json_dict(), indent=2) + "\n")
    if args.plot is not None:
        if plot_envelope(config, envelope, args.plot):
            print(f"wrote {args.plot}", file=sys.stderr)
        else:
            print(f"no plot: {NO_MATPLOTLIB}", file=sys.stderr)
    if args.random_timeline is not None:
        rng = np.random.default_rng(args.seed)
        timeline = random_timeline(envelope, args.duration, rng, yaw_rate=args.yaw_rate_max)
        text = timeline.to_toml() if args.random_timeline.suffix == ".toml" else timeline.to_csv()
        write_output(args.random_timeline, text)
    return EXIT_OK


def plot_envelope(config: WalkingConfig, envelope: CommandEnvelope, path: Path) -> bool:
    """Draw the border, the walk polygon and the step region bound (1) to ``path`` (PNG); ``False``,
    drawing nothing, when matplotlib is not installed (optional extra ``plot``)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        return False
    from humanoid_srf.atomic_io import atomic_open
    from humanoid_srf.envelope import step_region_bound

    figure = Figure(figsize=(7, 3.5), layout="constrained")
    FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    for vertices, style, label in (
        (step_region_bound(config), ":", "step region bound (1)"),
        (envelope.vertices, "-", "border (3)"),
        (envelope.walk_vertices(), "--", f"walk ({envelope.walk_fraction:g} x border)"),
    ):
        closed = np.vstack([vertices, vertices[:1]])
        ax.plot(closed[:, 0], closed[:, 1], style, label=label)
    ax.plot([0.0], [0.0], "k+")
    ax.set_xlabel("vx [m/s]")
    ax.set_ylabel("vy [m/s]")
    ax.set_aspect("equal")
    ax.grid(True)
    figure.legend(loc="outside lower center", ncol=3, fontsize="small")
    ax.set_title(f"command envelope of {config.robot.name}")
    with atomic_open(path, "wb") as stream:
        figure.savefig(stream, format="png", dpi=120)
    return True


def register(subparsers: Subparsers) -> None:
    """Add the ``envelope`` command."""
    p = subparsers.add_parser(
        "envelope", help="the steady (vx, vy) commands the MPC can sustain, and the margin the walk keeps"
    )
    add_config_arguments(p)
    p.add_argument(
        "--walk-fraction",
        type=float,
        help="fraction of the border the walk saturates commands to (default: WALK_FRACTION, 0.9)",
    )
    p.add_argument("--json", type=Path, help="write the envelope as JSON ('-': stdout), key 'vertices'")
    p.add_argument("--plot", type=Path, help="draw the envelope to a PNG (needs matplotlib: extra 'plot')")
    p.add_argument(
        "--random-timeline",
        type=Path,
        help="write a seeded random command timeline inside the walk polygon (.toml or .csv)",
    )
    p.add_argument("--duration", type=float, default=60.0, help="random timeline: length [s] (default 60)")
    p.add_argument("--seed", type=int, default=0, help="random timeline: seed (default 0)")
    p.add_argument(
        "--yaw-rate-max",
        type=float,
        default=0.0,
        metavar="RATE",
        help="random timeline: each command also turns at a rate drawn uniformly between -RATE and "
        "RATE [rad/s] (default 0: no turning)",
    )
    p.set_defaults(func=cmd_envelope)
