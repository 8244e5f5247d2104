"""Parameter sweeps of the certificate: which (N, m, t_s, T) satisfy property (6) at every transition.

:func:`sweep` certifies every combination in a process pool (one process per combination, each with
its own HiGHS instances); a combination that :meth:`~humanoid_srf.params.WalkingConfig.replace_mpc`
rejects is reported as ``"invalid"`` with the :class:`~humanoid_srf.params.ConfigError` reason.
"""

from __future__ import annotations

import csv
import dataclasses
import itertools
import json
import math
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_srf.feasibility.certificate import Verdict
from humanoid_srf.feasibility.verify import TOL, certify
from humanoid_srf.params import ConfigError, WalkingConfig


@dataclass(frozen=True)
class SweepRow:
    """One combination: ``status`` is ``"holds"``, ``"fails"``, ``"invalid"`` or another verdict
    (``"unbounded"``, ``"empty"``, ``"refused"``, ``"error"``) of the first transition that does not hold.

    ``first_failure`` is the label of the first transition of the cycle that does not hold
    (``support:sample/steps``), ``first_kind`` its kind and ``first_margin`` its worst margin [m];
    ``failing`` counts the transitions that do not hold; ``worst_margin`` is the largest over the cycle.
    """

    horizon: int
    steps: int
    step_duration: float
    sampling_time: float
    status: str
    reason: str = ""
    transitions: int = 0
    failing: int = 0
    first_failure: str = ""
    first_kind: str = ""
    first_margin: float = math.nan
    worst_margin: float = math.nan
    lps: int = 0
    seconds: float = 0.0
    parameter_hash: str = ""


def _one(args: tuple[WalkingConfig, dict[str, Any], str, int, int, float]) -> SweepRow:
    base, changes, method, lps, seed, tol = args
    key = dict(
        horizon=changes["horizon"],
        steps=changes["steps"],
        step_duration=changes["step_duration"],
        sampling_time=changes["sampling_time"],
    )
    try:
        config = base.replace_mpc(**changes)
    except ConfigError as exc:
        return SweepRow(**key, status="invalid", reason=str(exc))
    try:
        cert = certify(config, method=method, lps=lps, seed=seed, tol=tol)
    except Exception as exc:  # pragma: no cover - reported, not raised, so that a sweep finishes
        return SweepRow(**key, status=Verdict.ERROR, reason=f"{type(exc).__name__}: {exc}")
    bad = [t for t in cert.transitions if not t.holds]
    first = bad[0] if bad else None
    margins = [t.worst_margin for t in cert.transitions if not math.isnan(t.worst_margin)]
    return SweepRow(
        **key,
        status=Verdict.HOLDS if first is None else first.verdict,
        reason="" if first is None else first.reason,
        transitions=len(cert.transitions),
        failing=len(bad),
        first_failure="" if first is None else first.label,
        first_kind="" if first is None else first.kind,
        first_margin=math.nan if first is None else first.worst_margin,
        worst_margin=max(margins) if margins else math.nan,
        lps=cert.lps,
        seconds=cert.seconds,
        parameter_hash=config.parameter_hash(),
    )


def sweep(
    base_config: WalkingConfig,
    horizons: Iterable[int],
    steps: Iterable[int],
    step_durations: Iterable[float],
    samplings: Iterable[float],
    workers: int | None = os.cpu_count(),
    method: str = "exact",
    lps: int = 10_000,
    seed: int = 0,
    tol: float = TOL,
    progress: Callable[[SweepRow], None] | None = None,
) -> list[SweepRow]:
    """Certify every combination of the MPC parameters (robot geometry from ``base_config``).

    Rows come back in the order of ``itertools.product(horizons, steps, step_durations, samplings)``.
    ``workers=1`` runs in-process (no pool).
    """
    combos = [
        dict(horizon=int(n), steps=int(m), step_duration=float(ts), sampling_time=float(t))
        for n, m, ts, t in itertools.product(horizons, steps, step_durations, samplings)
    ]
    jobs = [(base_config, c, method, lps, seed, tol) for c in combos]
    rows: list[SweepRow] = []
    if workers is None or workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for row in pool.map(_one, jobs):
                rows.append(row)
                if progress is not None:
                    progress(row)
    else:
        for job in jobs:
            rows.append(_one(job))
            if progress is not None:
                progress(rows[-1])
    return rows


FIELDS = tuple(f.name for f in dataclasses.fields(SweepRow))


def write_csv(rows: list[SweepRow], path: str | Path) -> None:
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow(dataclasses.asdict(row))


def rows_to_json(rows: list[SweepRow]) -> list[dict[str, Any]]:
    out = []
    for row in rows:
        d = dataclasses.asdict(row)
        for k, v in d.items():
            if isinstance(v, float) and math.isnan(v):
                d[k] = None
        out.append(d)
    return out


def write_json(rows: list[SweepRow], path: str | Path) -> None:
    Path(path).write_text(json.dumps(rows_to_json(rows), indent=2))


def sweep_table(rows: list[SweepRow]) -> str:
    """Readable table: one line per combination, with the first failing transition and its margin."""
    header = (
        f"{'N':>4}{'m':>3}{'t_s':>6}{'T':>6}  {'status':<10}{'failing':>8}  {'first failure':<26}"
        f"{'margin [m]':>12}{'worst [m]':>12}{'time [s]':>9}"
    )
    lines = [header, "-" * len(header)]
    for r in rows:
        if r.status == "invalid":
            lines.append(
                f"{r.horizon:>4}{r.steps:>3}{r.step_duration:>6g}{r.sampling_time:>6g}  invalid   {r.reason}"
            )
            continue
        first = f"{r.first_failure} ({r.first_kind})" if r.first_failure else "-"
        fm = "-" if math.isnan(r.first_margin) else f"{r.first_margin:.3e}"
        wm = "-" if math.isnan(r.worst_margin) else f"{r.worst_margin:.3e}"
        lines.append(
            f"{r.horizon:>4}{r.steps:>3}{r.step_duration:>6g}{r.sampling_time:>6g}  {r.status:<10}"
            f"{f'{r.failing}/{r.transitions}':>8}  {first:<26}{fm:>12}{wm:>12}{r.seconds:>9.2f}"
        )
    held = sum(r.status == Verdict.HOLDS for r in rows)
    invalid = sum(r.status == "invalid" for r in rows)
    lines.append(f"{held} of {len(rows) - invalid} valid combinations hold ({invalid} invalid)")
    return "\n".join(lines)
