"""Paired Monte Carlo of two walking-loop settings on the same drawn cases.

A study, not a timing: the cases of ``humanoid-srf campaign`` (``campaigns.montecarlo.draw_cases``:
command timeline, model errors, optionally a push; the same for the same seed) walked twice, once
with each arm's :class:`~humanoid_srf.walking.settings.WalkSettings` overrides, through the project's
executor.  Prints the falls of each arm, the cases that fell in one arm only (the pairs a sign test
counts), the CoP-tracking median over the cases, and the projected samples.  The comparison behind
the default ``project_every_sample = False`` (``docs/walking.md``, The closed loop)::

    python3 benchmarks/paired_loop_settings.py --seed 0 --cases 120 --workers 2 \\
        --a project_every_sample=true --b project_every_sample=false
    python3 benchmarks/paired_loop_settings.py --seed 1 --cases 60 --pushes --workers 2 \\
        --a project_every_sample=true --b project_every_sample=false

An override is ``FIELD=VALUE`` with a ``WalkSettings`` field and a number or ``true``/``false``.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
from dataclasses import dataclass
from typing import Any

from humanoid_srf.campaigns.montecarlo import MonteCarloCase, draw_cases
from humanoid_srf.executor import CaseFailure, run_cases
from humanoid_srf.params import preset
from humanoid_srf.walking.settings import WalkSettings


@dataclass(frozen=True)
class ArmCase:
    """One drawn case walked with one arm's overrides."""

    case_id: str
    arm: str
    case: MonteCarloCase
    overrides: tuple[tuple[str, Any], ...]


def walk_arm_case(job: ArmCase) -> dict[str, Any]:
    """Walk ``job`` (module-level, so that the process pool can import it)."""
    from humanoid_srf.walking.loop import walk

    summary = walk(job.case.config, job.case.settings(**dict(job.overrides)))
    return {"fell": summary.fell, "cop": summary.cop_tracking_median_m, "projections": summary.projections}


def parse_override(text: str) -> tuple[str, Any]:
    """``FIELD=VALUE`` -> ``(field, value)`` (an argparse type: a bad one exits 2 naming it)."""
    names = {f.name for f in dataclasses.fields(WalkSettings)}
    field, _, raw = text.partition("=")
    if field not in names or not raw:
        raise argparse.ArgumentTypeError(f"{text!r}: want FIELD=VALUE with a WalkSettings field")
    if raw.lower() in ("true", "false"):
        return field, raw.lower() == "true"
    try:
        return field, float(raw)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: VALUE must be a number or true/false") from None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="talos")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cases", type=int, default=60)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--pushes", action="store_true")
    parser.add_argument("--workers", type=int, default=1)
    for arm in ("a", "b"):
        parser.add_argument(
            f"--{arm}", action="append", type=parse_override, default=[], help=f"override of arm {arm}"
        )
    args = parser.parse_args()
    arms = {"a": tuple(args.a), "b": tuple(args.b)}
    drawn = draw_cases(preset(args.preset), args.cases, args.seed, args.duration, args.pushes)
    jobs = [ArmCase(f"{arm}/{c.case_id}", arm, c, arms[arm]) for c in drawn for arm in arms]
    results: dict[str, dict[str, dict[str, Any]]] = {"a": {}, "b": {}}
    for job, outcome in run_cases(walk_arm_case, jobs, args.workers):
        if isinstance(outcome, CaseFailure):
            sys.exit(f"error: {job.case_id} raised: {outcome.error}")
        results[job.arm][job.case.case_id] = outcome
        print(f"{job.case_id}: fell {outcome['fell']}", file=sys.stderr)
    for arm, rows in results.items():
        falls = sorted(k for k, r in rows.items() if r["fell"])
        cop = statistics.median(r["cop"] for r in rows.values()) * 1e3
        projections = sum(r["projections"] for r in rows.values())
        print(
            f"arm {arm} {dict(arms[arm])}: {len(falls)}/{len(rows)} fell {falls}, CoP median {cop:.1f} mm, "
            f"{projections} projected samples"
        )
    only_a = sorted(k for k in results["a"] if results["a"][k]["fell"] and not results["b"][k]["fell"])
    only_b = sorted(k for k in results["b"] if results["b"][k]["fell"] and not results["a"][k]["fell"])
    print(f"fell in a only: {only_a}; in b only: {only_b}")


if __name__ == "__main__":
    main()
