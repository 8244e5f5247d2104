"""``humanoid-srf verify`` and ``humanoid-srf sweep``: the feasibility certificate from the command line."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from humanoid_srf.cli import EXIT_FAIL, EXIT_OK, add_config_arguments, config_from_arguments
from humanoid_srf.feasibility import certify, export_npz, summary_table
from humanoid_srf.feasibility.sweep import sweep, sweep_table, write_csv, write_json
from humanoid_srf.params import TERMINAL_CONSTRAINTS, ConfigError, load_config, preset


def _progress(message: str) -> None:
    print(f"  {message}", file=sys.stderr, flush=True)


def cmd_verify(args: argparse.Namespace) -> int:
    config = config_from_arguments(args)
    if args.lps < 1:
        raise ConfigError("--lps", f"must be >= 1, got {args.lps}")
    name, digest = config.robot.name, config.parameter_hash()[:12]
    print(f"certifying {name} (parameter hash {digest}), method {args.method}", file=sys.stderr)
    certificate = certify(
        config,
        method=args.method,
        lps=args.lps,
        seed=args.seed,
        tol=args.tol,
        progress=_progress if args.verbose else None,
        stopping=args.stopping,
    )
    print(summary_table(certificate))
    if args.json:
        args.json.write_text(json.dumps(certificate.to_json_dict(), indent=2))
        print(f"wrote {args.json}", file=sys.stderr)
    if args.export:
        paths = export_npz(certificate, args.export)
        print(f"wrote {len(paths)} files to {args.export}", file=sys.stderr)
    return EXIT_OK if certificate.holds else EXIT_FAIL


def _list(kind: type, text: str, name: str) -> list:
    try:
        return [kind(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(name, f"must be a comma-separated list of numbers, got {text!r}") from None


def cmd_sweep(args: argparse.Namespace) -> int:
    base = load_config(args.config) if args.config else preset(args.preset)
    if args.terminal:
        base = base.replace_mpc(terminal=args.terminal)
    horizons = _list(int, args.horizon, "--horizon")
    steps = _list(int, args.steps, "--steps")
    durations = _list(float, args.step_duration, "--step-duration")
    samplings = _list(float, args.sampling, "--sampling") if args.sampling else [base.mpc.sampling_time]
    total = len(horizons) * len(steps) * len(durations) * len(samplings)
    print(f"sweeping {total} combinations on {args.workers} worker(s)", file=sys.stderr)
    done = []

    def progress(row: object) -> None:
        done.append(row)
        print(f"  {len(done)}/{total}", file=sys.stderr, flush=True)

    rows = sweep(base, horizons, steps, durations, samplings, workers=args.workers, progress=progress)
    print(sweep_table(rows))
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        write_csv(rows, args.out / "sweep.csv")
        write_json(rows, args.out / "sweep.json")
        print(f"wrote {args.out / 'sweep.csv'} and {args.out / 'sweep.json'}", file=sys.stderr)
    return EXIT_OK


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("verify", help="certify strong recursive feasibility (Definition 1) of the MPC")
    add_config_arguments(p)
    p.add_argument(
        "--method",
        choices=("exact", "random"),
        default="exact",
        help="exact vertex enumeration with a completeness proof (default) or the paper's random LPs",
    )
    p.add_argument("--lps", type=int, default=10_000, help="random method: LPs per transition (default 1e4)")
    p.add_argument("--seed", type=int, default=0, help="random method: seed (default 0)")
    p.add_argument("--tol", type=float, default=1e-9, help="largest accepted margin [m] (default 1e-9)")
    p.add_argument(
        "--stopping",
        action="store_true",
        help="also certify every transition of a stop (no new step enters, then standing)",
    )
    p.add_argument("--json", type=Path, help="write the whole certificate as JSON")
    p.add_argument("--export", type=Path, help="write one .npz per transition for independent re-checks")
    p.add_argument("--verbose", action="store_true", help="progress messages on stderr")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser(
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
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes (default: all cores)")
    p.add_argument("--out", type=Path, help="directory for sweep.csv and sweep.json")
    p.set_defaults(func=cmd_sweep)
