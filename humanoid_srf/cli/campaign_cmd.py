"""``humanoid-srf campaign``: the Monte Carlo campaign (:mod:`humanoid_srf.campaigns.montecarlo`) --
certify once, then walk ``--cases`` random cases (commands, model errors, optional pushes) in a
process pool, one row per case appended to ``DIR/cases.jsonl`` as it finishes, then ``summary.json``.
``DIR`` is locked while the campaign runs (a second campaign into it is refused).

MuJoCo and Pinocchio are imported inside :func:`cmd_campaign` only (as in ``walk``).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.cli.common import (
    EXIT_FAIL,
    EXIT_OK,
    CommandError,
    add_cache_arguments,
    add_config_arguments,
    add_engine_arguments,
    add_progress_arguments,
    cache_from_arguments,
    check_output_dir,
    config_from_arguments,
    counting,
    describe_engine,
    engine_from_arguments,
    locked_output_dir,
    messages,
    progress,
    progress_bar,
)
from humanoid_srf.input_io import InputFileError
from humanoid_srf.params import ConfigError, to_toml

if TYPE_CHECKING:
    from humanoid_srf.campaigns.montecarlo import MonteCarloCase, Rows
    from humanoid_srf.cli.common import Subparsers
    from humanoid_srf.executor import Engine
    from humanoid_srf.params import WalkingConfig

#: Where the campaign goes without ``--out``.
DEFAULT_OUT = Path("campaign")


def check_arguments(args: argparse.Namespace) -> None:
    """Refuse (``ConfigError`` naming the flag: exit 2) a count below 1, a duration <= 0, a seed < 0."""
    if args.cases < 1:
        raise ConfigError("--cases", f"must be an integer >= 1, got {args.cases}")
    if args.seed < 0:
        raise ConfigError("--seed", f"must be an integer >= 0, got {args.seed}")
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise ConfigError("--duration", f"must be a finite time > 0 s, got {args.duration}")
    check_output_dir(args.out, "--out")


def _case_line(done: int, total: int, row: dict[str, Any]) -> str:
    """The progress line of a finished case: its outcome and model errors."""
    e = row["parameters"]["model_errors"]
    what = (
        f"payload {e['payload_mass']:.1f} kg, mass x{e['mass_scale']:.2f}, mu {e['friction']:.2f}, "
        f"gains x{e['gain_scale']:.2f}, noise {e['velocity_noise'] * 1000:.0f} mm/s, "
        f"latency {'on' if e['latency'] else 'off'}"
    )
    if row["error"]:
        outcome = f"FAILED: {row['error']}"
    elif row["fell"]:
        outcome = f"fell at {row['summary']['duration_s']:.2f} s ({row['fall_reason']})"
    else:
        outcome = f"walked {row['summary']['duration_s']:.1f} s"
    return f"[{done}/{total}] {row['case_id']}: {outcome}; {what}; {row['seconds']:.1f} s"


def cmd_campaign(args: argparse.Namespace) -> int:
    """Certify, run the cases not yet in ``--out``, write the summary; exit 0 when every case ran (falls
    included), 1 when the certificate is refused or a case failed (an error, not a fall).  ``--out`` is
    locked for the whole run: a second campaign into it is refused (exit 2)."""
    check_arguments(args)
    config = config_from_arguments(args)
    engine = engine_from_arguments(args)
    with locked_output_dir(args.out, "--out"):
        return _campaign(args, config, engine)


def _campaign(args: argparse.Namespace, config: WalkingConfig, engine: Engine) -> int:
    """:func:`cmd_campaign` once ``--out`` is locked."""
    from humanoid_srf.campaigns import montecarlo as mc
    from humanoid_srf.walking.gate import CertificateRefusedError, require_certificate

    out: Path = args.out
    settings = {
        "robot": config.robot.name,
        "parameter_hash": config.parameter_hash(),
        "seed": args.seed,
        "cases": args.cases,
        "duration_s": args.duration,
        "pushes": args.pushes,
    }
    mc.check_settings(out, settings, args.resume)
    cache = cache_from_arguments(args)
    try:
        require_certificate(config, cache, messages(args))
    except CertificateRefusedError as refused:
        raise CommandError(str(refused), EXIT_FAIL) from None
    config_path = (out / "config.toml").resolve()
    atomic_write_text(config_path, to_toml(config))
    atomic_write_text(out / mc.SETTINGS, json.dumps(settings, indent=2) + "\n")
    cases = mc.draw_cases(config, args.cases, args.seed, args.duration, args.pushes)
    existing = _existing_rows(out / mc.ROWS, cases)
    left = len(cases) - len(mc.finished(existing.by_id) & {c.case_id for c in cases})
    with progress_bar(args, left, "campaign", "cases") as bar:
        bar.note(
            f"campaign: {args.cases} cases of {args.duration:g} s (seed {args.seed}), {left} to run "
            f"on {describe_engine(engine)}; rows in {out / mc.ROWS}",
            indent=False,
        )
        rows = mc.run_campaign(cases, out.resolve(), config_path, engine, counting(bar, _case_line), existing)
    ids = {c.case_id for c in cases}
    summary = mc.summarize([r for cid, r in rows.items() if cid in ids], settings)
    atomic_write_text(out / mc.SUMMARY, json.dumps(summary, indent=2) + "\n")
    _print_summary(config.robot.name, summary)
    print(f"wrote {out / mc.ROWS}, {out / mc.SUMMARY}", file=sys.stderr)
    return EXIT_FAIL if summary["errors"] else EXIT_OK


#: Dropped lines of ``cases.jsonl`` said one by one, the rest counted.
_DROPPED_SHOWN = 10


def _existing_rows(path: Path, cases: list[MonteCarloCase]) -> Rows:
    """The valid rows of ``cases.jsonl`` for ``cases``, each dropped line said on stderr (the first
    :data:`_DROPPED_SHOWN`, then how many more); a file that cannot be read is exit 2 naming it."""
    from humanoid_srf.campaigns import montecarlo as mc

    try:
        rows = mc.read_rows(path, cases)
    except InputFileError as error:
        raise ConfigError("--out", error.reason) from None
    for line in rows.dropped[:_DROPPED_SHOWN]:
        progress(f"{path}: dropped {line}; its case runs again")
    if len(rows.dropped) > _DROPPED_SHOWN:
        progress(f"{path}: dropped {len(rows.dropped) - _DROPPED_SHOWN} more lines")
    return rows


def _print_summary(robot: str, summary: dict[str, Any]) -> None:
    """The fall rate and the worst cases with their replay commands, on stdout."""
    low, high = summary["wilson95"]
    rate = summary["fall_rate"]
    print(
        f"{robot}: {summary['falls']} falls in {summary['cases']} cases, fall rate "
        + ("-" if rate is None else f"{rate:.3f}")
        + f" (95 % Wilson interval {low:.3f}-{high:.3f}); {summary['errors']} errors"
    )
    coverage = summary["coverage"]
    if coverage["share_inside"] is not None:
        low, high = coverage["wilson95"]
        worst = f", most often {coverage['worst_coordinate']}" if coverage["worst_coordinate"] else ""
        print(
            f"  every one-step error inside D: {coverage['cases_inside']} of {summary['cases']} cases, "
            f"{coverage['share_inside']:.3f} (95 % Wilson interval {low:.3f}-{high:.3f}); "
            f"{coverage['samples_outside']} of {coverage['samples']} samples outside{worst}"
        )
    for worst in summary["worst"]:
        state = f"fell at {worst['duration_s']:.2f} s" if worst["fell"] else "walked"
        print(f"  {worst['case_id']} {state}: {worst['replay']}")


def register(subparsers: Subparsers) -> None:
    """Add the ``campaign`` command."""
    p = subparsers.add_parser(
        "campaign", help="Monte Carlo campaign: random commands, model errors and pushes; the fall rate"
    )
    add_config_arguments(p)
    p.add_argument("--cases", type=int, required=True, help="number of cases (walks)")
    p.add_argument("--seed", type=int, default=0, help="campaign seed (case i: SeedSequence(seed, (i,)))")
    p.add_argument("--duration", type=float, default=10.0, help="walking time of each case [s] (default 10)")
    p.add_argument("--pushes", action="store_true", help="one random push on the pelvis per case")
    add_engine_arguments(p)
    p.add_argument(
        "--out",
        type=Path,
        default=DEFAULT_OUT,
        help="directory of cases.jsonl and summary.json (default campaign); locked while the campaign runs: "
        "a second campaign into it is refused",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="skip the cases already finished in --out (valid rows kept, every other line dropped and said)",
    )
    add_cache_arguments(p)
    add_progress_arguments(p)
    p.set_defaults(func=cmd_campaign)
