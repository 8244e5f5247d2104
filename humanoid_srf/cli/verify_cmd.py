"""``humanoid-srf verify``: certify strong recursive feasibility (Definition 1) from the command line."""

from __future__ import annotations

import argparse
import functools
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.cli.common import (
    DEFAULT_THETA_HELP,
    EXIT_FAIL,
    EXIT_OK,
    add_cache_arguments,
    add_config_arguments,
    add_engine_arguments,
    add_progress_arguments,
    cache_from_arguments,
    check_output,
    check_output_dir,
    config_from_arguments,
    engine_from_arguments,
    messages,
    parse_levels,
    progress_bar,
    report_stream,
    write_output,
)
from humanoid_srf.feasibility.proofs import PROOFS
from humanoid_srf.params import ConfigError
from humanoid_srf.schedule import cycle_phases, stopping_phases
from humanoid_srf.tolerances import VERDICT_TOL

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers
    from humanoid_srf.feasibility import Certificate
    from humanoid_srf.feasibility.robust import DisturbanceBox
    from humanoid_srf.params import WalkingConfig
    from humanoid_srf.progress import Progress


#: Exit code of ``verify --method random`` when no violation was found: evidence, not a proof.
EXIT_NO_VIOLATION_FOUND = 3

DISTURBANCE_HELP = (
    "certify robust SRF for this disturbance box D (default: the configuration's [disturbance] box, "
    "which its MPC is tightened for; none when that is 0) and report per transition the certified radius "
    "(largest r with robust SRF for r*D): comma-separated KEY=VALUE half-widths in m, m/s, m/s^2, "
    "KEY one of c, v, a (both axes) or x.c, x.v, x.a, y.c, y.v, y.a (one axis, overrides); unnamed "
    "coordinates are 0; 'unit' is the reference box c=0.001,v=0.01,a=0.1; e.g. c=0.0005,v=0.005,a=0.05. "
    "With it, exit 0 only when robust SRF holds"
)


def parse_disturbance(spec: str | None) -> DisturbanceBox | None:
    """The box of ``--disturbance`` (``None`` when not given); a bad spec is a :class:`ConfigError`
    naming the flag (exit 2)."""
    from humanoid_srf.feasibility.robust import DisturbanceBox

    if spec is None:
        return None
    try:
        return DisturbanceBox.parse(spec)
    except ValueError as error:
        raise ConfigError("--disturbance", str(error)) from None


def exit_code(certificate: Certificate) -> int:
    """0: (6) holds, proven (and, with a disturbance box, robust SRF holds); 1: it fails or cannot be
    decided; 3: the random method found no violation (evidence, not a proof)."""
    holds = certificate.holds and certificate.robust_holds is not False
    if not holds:
        return EXIT_FAIL
    return EXIT_OK if certificate.complete else EXIT_NO_VIOLATION_FOUND


def cmd_verify(args: argparse.Namespace) -> int:
    """Certify every transition (of a stop too with ``--stopping``); exit 0 if (6) holds (robust SRF
    too with ``--disturbance``), 1 if not, 3 when the random method found no violation.

    The outputs (``--json``, ``--export``) are checked before certifying and written atomically;
    with ``--json -`` the JSON goes to stdout and the table to stderr.
    """
    from humanoid_srf.feasibility import certify, export_npz, summary_table

    config = config_from_arguments(args)
    if args.turning is not None:
        return verify_turning(config, args)
    if args.lps < 1:
        raise ConfigError("--lps", f"must be >= 1, got {args.lps}")
    if args.seed < 0:
        raise ConfigError("--seed", f"must be >= 0, got {args.seed}")
    if not (math.isfinite(args.tol) and args.tol >= 0.0):
        raise ConfigError("--tol", f"must be a finite number >= 0, got {args.tol}")
    disturbance = parse_disturbance(args.disturbance)
    if disturbance is None and not config.disturbance.is_zero:
        disturbance = config.disturbance  # the box the configuration's MPC is tightened for
    check_output(args.json, None, "--json", stdout=True)
    check_output_dir(args.export, "--export")
    if args.json and args.export and args.json.resolve() == args.export.resolve():
        raise ConfigError("--export", f"is the path of --json ({str(args.json)!r}): name another directory")
    name, digest = config.robot.name, config.certificate_hash()[:12]
    messages(args)(f"certifying {name} (certificate hash {digest}), method {args.method}")
    total = len(cycle_phases(config.mpc)) + (len(stopping_phases(config.mpc)) if args.stopping else 0)
    with progress_bar(args, total, "verify", "transitions") as bar:
        certificate = certify(
            config,
            method=args.method,
            lps=args.lps,
            seed=args.seed,
            tol=args.tol,
            progress=bar.note if args.verbose else None,
            stopping=args.stopping,
            disturbance=disturbance,
            proof=args.proof,
            tick=bar.update,
        )
    with report_stream(args.json):
        print(summary_table(certificate))
    sys.stdout.flush()
    write_output(args.json, json.dumps(certificate.to_json_dict(), indent=2) + "\n")
    if args.export:
        paths = export_npz(certificate, args.export)
        print(f"wrote {len(paths)} files to {args.export}", file=sys.stderr)
    return exit_code(certificate)


def verify_turning(config: WalkingConfig, args: argparse.Namespace) -> int:
    """``verify --turning``: the certificate of turning for Theta, through the walk gate's cache (so a
    later ``walk`` with a yaw command starts at once); with ``--json`` or ``--export`` it is computed
    afresh (the files need every transition's proof) and cached too.  Exit 0 when it holds, 1 when not."""
    from humanoid_srf.feasibility.export import export_transitions
    from humanoid_srf.feasibility.turning import certify_turning, turning_schedule
    from humanoid_srf.walking.gate import store_turning_certificate, turning_walk_certificate

    yaw_parameters = parse_levels(args.turning, "--turning", config)
    check_output(args.json, None, "--json", stdout=True)
    check_output_dir(args.export, "--export")
    cache_dir, say = cache_from_arguments(args), messages(args)
    engine = engine_from_arguments(args)
    if args.json is None and args.export is None:
        meter = functools.partial(_meter, args)
        verdict = turning_walk_certificate(config, yaw_parameters, cache_dir, say, engine, meter)
        print(verdict.summary)
        return EXIT_OK if verdict.holds else EXIT_FAIL
    box = None if config.disturbance.is_zero else config.disturbance
    with _meter(args, len(turning_schedule(config, yaw_parameters)), "turning") as bar:
        certificate = certify_turning(
            config,
            yaw_parameters,
            progress=bar.note,
            workers=engine,
            disturbance=box,
            proof=args.proof,
            tick=bar.update,
        )
    verdict = store_turning_certificate(config, yaw_parameters, certificate, cache_dir, say)
    with report_stream(args.json):
        print(verdict.summary)
    sys.stdout.flush()
    write_output(args.json, json.dumps(certificate.to_json_dict(), indent=2) + "\n")
    if args.export:
        paths = export_transitions(certificate.certificates, certificate.names(), args.export, box)
        print(f"wrote {len(paths)} files to {args.export}", file=sys.stderr)
    return EXIT_OK if verdict.holds else EXIT_FAIL


def _meter(args: argparse.Namespace, total: int, what: str) -> Progress:
    """The bar of a certificate (transitions)."""
    return progress_bar(args, total, what, "transitions")


def register(subparsers: Subparsers) -> None:
    """Add the ``verify`` command."""
    p = subparsers.add_parser(
        "verify",
        help="certify strong recursive feasibility (Definition 1) of the MPC",
        description=(
            "Certify strong recursive feasibility (6) at every transition. Exit codes: 0 holds (proven "
            "by the exact method; with --disturbance: robust SRF holds too), 1 fails or cannot be decided, "
            "2 bad input, 3 --method random found no violation (evidence, never a proof)."
        ),
    )
    add_config_arguments(p)
    p.add_argument(
        "--method",
        choices=("exact", "random"),
        default="exact",
        help="an exact proof per transition (default) or the paper's random LPs "
        "('no violation found' exits 3, never 0)",
    )
    p.add_argument(
        "--proof",
        choices=PROOFS,
        default="auto",
        help="exact method: 'auto' (the shifted plan as a witness, else the containment in X_(t+1), else "
        "the vertices of W_kappa: the cheapest that decides; default), 'facets' (containment, else "
        "vertices) or 'vertices' (the complete vertex set alone)",
    )
    p.add_argument("--lps", type=int, default=10_000, help="random method: LPs per transition (default 1e4)")
    p.add_argument("--seed", type=int, default=0, help="random method: seed (default 0)")
    p.add_argument(
        "--tol",
        type=float,
        default=VERDICT_TOL,
        help=f"largest accepted margin [m] (default {VERDICT_TOL:.0e})",
    )
    p.add_argument(
        "--stopping",
        action="store_true",
        help="also certify every transition of a stop (no new step enters, then standing)",
    )
    p.add_argument("--disturbance", metavar="SPEC", help=DISTURBANCE_HELP)
    p.add_argument(
        "--turning",
        metavar="LEVELS",
        help="certify turning instead: every transition (walking and stopping) the yaw schedule can produce "
        "with Theta = LEVELS (comma-separated yaw increments per step [rad], keeping the configuration's "
        f"inward and outward limits, or 'default': {DEFAULT_THETA_HELP}); the verdict goes to the walk "
        "gate's certificate cache",
    )
    add_cache_arguments(p, "--turning: ")
    add_engine_arguments(p)  # --turning only: its transitions run through the one executor
    p.add_argument("--json", type=Path, help="write the whole certificate as JSON ('-': stdout)")
    p.add_argument(
        "--export",
        type=Path,
        help="write one .npz per transition (with --turning: per transition of Theta) for independent "
        "re-checks: the rows, and each block's proof (the witness, X_(t+1)'s polytope, or the vertices); "
        "examples/recheck_export.py re-checks a directory with scipy",
    )
    p.add_argument("--verbose", action="store_true", help="a line per transition above the progress bar")
    add_progress_arguments(p)
    p.set_defaults(func=cmd_verify)
