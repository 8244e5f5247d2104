"""``humanoid-srf sweep``: the parameter study, certifying a grid of horizons, step counts, step
durations (and samplings)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from humanoid_srf.atomic_io import atomic_directory
from humanoid_srf.cli.common import (
    EXIT_OK,
    add_engine_arguments,
    add_progress_arguments,
    check_output_dir,
    describe_engine,
    engine_from_arguments,
    locked_output_dir,
    progress_bar,
)
from humanoid_srf.params import TERMINAL_CONSTRAINTS, ConfigError, load_config, preset

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers

_Number = TypeVar("_Number", int, float)


def parse_list(kind: Callable[[str], _Number], text: str, name: str) -> list[_Number]:
    """``"8,12,16"`` as ``[8, 12, 16]`` (empty items skipped); ``ConfigError`` naming ``name`` otherwise."""
    try:
        return [kind(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(name, f"must be a comma-separated list of numbers, got {text!r}") from None


def cmd_sweep(args: argparse.Namespace) -> int:
    """Certify every valid combination of the grid and print which hold and by how much the others fail."""
    check_output_dir(args.out, "--out")
    with locked_output_dir(args.out, "--out"):  # two sweeps never write into one directory at once
        return _run_sweep(args)


def _run_sweep(args: argparse.Namespace) -> int:
    """The body of :func:`cmd_sweep`, with ``--out`` (when given) held by this run."""
    from humanoid_srf.feasibility.sweep import sweep, sweep_table, write_csv, write_json

    engine = engine_from_arguments(args)
    base = load_config(args.config) if args.config else preset(args.preset)
    if args.terminal:
        base = base.replace_mpc(terminal=args.terminal)
    horizons = parse_list(int, args.horizon, "--horizon")
    steps = parse_list(int, args.steps, "--steps")
    durations = parse_list(float, args.step_duration, "--step-duration")
    samplings = parse_list(float, args.sampling, "--sampling") if args.sampling else [base.mpc.sampling_time]
    total = len(horizons) * len(steps) * len(durations) * len(samplings)
    with progress_bar(args, total, "sweep", "combinations") as bar:
        bar.note(f"sweeping {total} combinations on {describe_engine(engine)}", indent=False)
        rows = sweep(
            base, horizons, steps, durations, samplings, workers=engine, progress=lambda row: bar.update()
        )
    print(sweep_table(rows))
    if args.out:
        with atomic_directory(args.out) as directory:  # each file appears complete
            write_csv(rows, directory / "sweep.csv")
            write_json(rows, directory / "sweep.json")
        print(f"wrote {args.out / 'sweep.csv'} and {args.out / 'sweep.json'}", file=sys.stderr)
    return EXIT_OK


def register(subparsers: Subparsers) -> None:
    """Add the ``sweep`` command."""
    p = subparsers.add_parser(
        "sweep", help="certify a grid of horizons, step counts, step durations (and samplings)"
    )
    source = p.add_mutually_exclusive_group()
    source.add_argument("--preset", default="hrp2", help="robot geometry and weights (default hrp2)")
    source.add_argument("--config", type=Path, help="TOML configuration instead of a preset")
    p.add_argument("--terminal", choices=TERMINAL_CONSTRAINTS, help="override mpc.terminal")
    p.add_argument("--horizon", default="8,12,16", help="comma-separated N values")
    p.add_argument("--steps", default="1,2,3", help="comma-separated m values")
    p.add_argument("--step-duration", default="0.4,0.8,1.2", help="comma-separated t_s values [s]")
    p.add_argument("--sampling", default="", help="comma-separated T values [s] (default: the preset's)")
    add_engine_arguments(p)
    p.add_argument("--out", type=Path, help="directory for sweep.csv and sweep.json")
    add_progress_arguments(p)
    p.set_defaults(func=cmd_sweep)
