"""``humanoid-srf verify``: certify strong recursive feasibility (Definition 1) from the command line."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.cli.common import (
    EXIT_FAIL,
    EXIT_OK,
    add_config_arguments,
    check_output,
    check_output_dir,
    config_from_arguments,
    progress,
    report_stream,
    write_output,
)
from humanoid_srf.params import ConfigError

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers


def cmd_verify(args: argparse.Namespace) -> int:
    """Certify every transition (of a stop too with ``--stopping``); exit 0 if (6) holds, else 1.

    The outputs (``--json``, ``--export``) are checked before certifying and written atomically;
    with ``--json -`` the JSON goes to stdout and the table to stderr.
    """
    from humanoid_srf.feasibility import certify, export_npz, summary_table

    config = config_from_arguments(args)
    if args.lps < 1:
        raise ConfigError("--lps", f"must be >= 1, got {args.lps}")
    if args.seed < 0:
        raise ConfigError("--seed", f"must be >= 0, got {args.seed}")
    if not (math.isfinite(args.tol) and args.tol >= 0.0):
        raise ConfigError("--tol", f"must be a finite number >= 0, got {args.tol}")
    check_output(args.json, None, "--json", stdout=True)
    check_output_dir(args.export, "--export")
    if args.json and args.export and args.json.resolve() == args.export.resolve():
        raise ConfigError("--export", f"is the path of --json ({str(args.json)!r}): name another directory")
    name, digest = config.robot.name, config.parameter_hash()[:12]
    print(f"certifying {name} (parameter hash {digest}), method {args.method}", file=sys.stderr)
    certificate = certify(
        config,
        method=args.method,
        lps=args.lps,
        seed=args.seed,
        tol=args.tol,
        progress=progress if args.verbose else None,
        stopping=args.stopping,
    )
    with report_stream(args.json):
        print(summary_table(certificate))
    sys.stdout.flush()
    write_output(args.json, json.dumps(certificate.to_json_dict(), indent=2) + "\n")
    if args.export:
        paths = export_npz(certificate, args.export)
        print(f"wrote {len(paths)} files to {args.export}", file=sys.stderr)
    return EXIT_OK if certificate.holds else EXIT_FAIL


def register(subparsers: Subparsers) -> None:
    """Add the ``verify`` command."""
    p = subparsers.add_parser("verify", help="certify strong recursive feasibility (Definition 1) of the MPC")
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
    p.add_argument("--json", type=Path, help="write the whole certificate as JSON ('-': stdout)")
    p.add_argument("--export", type=Path, help="write one .npz per transition for independent re-checks")
    p.add_argument("--verbose", action="store_true", help="progress messages on stderr")
    p.set_defaults(func=cmd_verify)
